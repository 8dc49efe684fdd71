seed: 1
scorr:
  type: gaussian
