# The thesis' validation set (§5.2.1) flown online: every step scores the 24 x 14^3 = 65,856-view
# exhaustive grid (about 3 s on two cores), then flies to the best view. Compare with
# configs/thesis.yaml (hill climbing, a few dozen views per step).
name: thesis_exhaustive
seed: 1
scene:
  name: thesis_validation
termination:
  max_views: 5
initializer:
  type: circular
  n: 24
  alpha_deg: 45
  beta_deg: 10
  tau_deg: 30.5
scorer:
  type: gaussian
  sigma: 0.1
  occupied_threshold: 0.8
optimizer:
  type: exhaustive_grid
  n: 14
  step_m: 0.1
output:
  save_views: false   # 65,856 rows per step; set true to plot the evaluated views
