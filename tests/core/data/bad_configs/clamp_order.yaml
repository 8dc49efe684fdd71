map:
  clamp_min: 0.5
  clamp_max: 0.5
