scorer:
  type: gaussain
