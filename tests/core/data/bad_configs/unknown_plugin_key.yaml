scene:
  name: thesis_validation
scorer:
  type: gaussian
  sigmaa: 0.2
