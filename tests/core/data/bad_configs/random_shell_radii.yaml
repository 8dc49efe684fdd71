initializer:
  type: random_shell
  min_radius_m: 2.0
  max_radius_m: 1.0
