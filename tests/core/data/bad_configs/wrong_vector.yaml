target:
  center: [0, 0]
