workspace:
  min: [1, 1, 1]
  max: [0, 2, 2]
