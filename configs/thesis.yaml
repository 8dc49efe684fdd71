# The thesis method (Welle 2017) on its validation scene (§5.2.1): a cylinder r = 0.1 m,
# h = 0.2 m on a stand at (0, 0, 1.0), n = 24 circular views, hill climbing, 2.5 cm map.
name: thesis
seed: 1
scene:
  name: thesis_validation
target:
  scale: 1.5          # 0.3 m target cube
  shape: cube
camera:               # Primesense / Xtion
  hfov_deg: 54
  vfov_deg: 45
  width: 640
  height: 480
  near_m: 0.35
  far_m: 3.0
  ray_step_px: 10     # 64 x 48 rays per view
map:
  resolution_m: 0.025
uav:
  max_speed_mps: 0.5
  max_yaw_rate_dps: 30
termination:
  max_views: 5
  min_gain: 0.0
initializer:
  type: circular
  n: 24
  alpha_deg: 45
  beta_deg: 10
  tau_deg: 30.5
scorer:
  type: gaussian
  mu: 0.5
  sigma: 0.1
  occupied_threshold: 0.8
optimizer:
  type: hill_climb
  step_m: 0.1
path_planner:
  type: circular_waypoints
collision_checker:
  type: octomap_clearance
executor:
  type: sim_uav
  positioning: gps
modeler:
  type: pose_icp
