scene:
  name: thesis_validation
scorer:
  type: gaussian
  sigma: [0.1
