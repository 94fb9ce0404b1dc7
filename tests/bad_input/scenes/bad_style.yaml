# A scene defect: a ground style that does not exist.
ground:
  style: gravel
