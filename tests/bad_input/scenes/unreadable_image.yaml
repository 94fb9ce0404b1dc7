# A scene defect: its image is a text file.
ground:
  style: image
  image: {image_path: not_an_image.png, metres_per_pixel: 0.05}
