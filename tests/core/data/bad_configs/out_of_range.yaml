scorer:
  type: gaussian
  sigma: -0.1
