# A scene defect: a section of another style than its own.
ground:
  style: grass
  airfield: {length_m: 2000}
