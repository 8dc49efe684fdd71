map:
  clamp_min: 0.3
  clamp_max: 0.52
  prob_hit: 1.5
