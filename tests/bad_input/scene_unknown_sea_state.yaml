# file: scenes/unknown_sea_state.yaml
# expect: waves.sea_state: 'SS12' is not a sea state of world/sea.yaml (SS2, SS3, SS4, SS5, SS6)
seed: 1
duration_s: 1
scene: scenes/unknown_sea_state.yaml
initial: {altitude_m: 20}
