# A grass field: the default scene (every key of scenes/scene_params.h may be set here).
ground:
  style: grass
brightness: 1.0
