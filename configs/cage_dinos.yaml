# The thesis' real-UAV experiment (§5.3, Table 5.4) in simulation: the 3 x 3 x 3 m cage with its
# podium and the dinos at its listed position; n = 12, three main clouds, GPS-like positioning.
name: cage_dinos
seed: 1
scene:
  name: cage
  object: dinos
map:
  resolution_m: 0.025
  prior: environment   # the cage and the podium are known; the object is not
termination:
  max_views: 3
initializer:
  type: circular
  n: 12
  alpha_deg: 45
  beta_deg: 10
  tau_deg: 30.5
scorer:
  type: gaussian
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
