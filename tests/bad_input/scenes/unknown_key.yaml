# A scene defect: a key with a typo.
ground:
  style: grass
  extent: 600
