# Waves on a grass field.
ground: {style: grass}
waves: {sea_state: SS3}
