# A sea scene whose waves name a sea state world/sea.yaml does not have.
ground: {style: sea}
waves: {sea_state: SS12}
