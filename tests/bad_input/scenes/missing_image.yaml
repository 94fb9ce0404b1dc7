# A scene defect: its image is not there.
ground:
  style: image
  image: {image_path: no_such_image.png, metres_per_pixel: 0.05}
