# A sea scene with a boat riding its waves that world/boats.yaml does not have.
ground: {style: sea}
waves: {sea_state: SS3}
boxes:
  - {name: hull, length_m: 7.5, width_m: 2.6, height_m: 0.9, trajectory: {kind: drift, boat: frigate}}
