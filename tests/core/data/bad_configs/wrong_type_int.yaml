initializer:
  type: circular
  n: 2.5
