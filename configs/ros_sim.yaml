# The thesis method flown through ROS (docs/real-uav.md): configs/thesis.yaml with the `ros`
# executor, against `vantage ros-sim configs/ros_sim.yaml` (or a MAVROS drone: change the topics).
#   roscore &
#   vantage ros-sim configs/ros_sim.yaml &
#   vantage run configs/ros_sim.yaml
# The UAV is faster than the thesis' 0.5 m/s, so that a dry run takes half a minute.
name: ros_sim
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
  max_speed_mps: 2.0
  max_yaw_rate_dps: 120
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
  type: ros
  positioning: mocap      # the thesis' OptiTrack; ros-sim --positioning mocap draws the same
  setpoint_rate_hz: 30
  extrinsics: tf
modeler:
  type: pose_icp
