optimizer:
  type: hill_climb
  step_m: fast
