# file: scenes/other_style_section.yaml
# expect: ground.airfield: unknown key
seed: 1
duration_s: 1
scene: scenes/other_style_section.yaml
initial: {altitude_m: 20}
