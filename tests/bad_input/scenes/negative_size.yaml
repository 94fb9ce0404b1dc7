# A scene defect: a box of negative length.
boxes:
  - {name: shed, length_m: -4, width_m: 3, height_m: 2.5, albedo: 0.5}
