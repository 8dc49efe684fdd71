# Ablation: random views in a shell around the target
# Everything else as configs/thesis.yaml (the validation scene, n = 24, the thesis' parameters).
name: ablation_random_shell
seed: 1
scene: {name: thesis_validation}
termination: {max_views: 4}
initializer: {type: random_shell, n: 24, min_radius_m: 0.5, max_radius_m: 0.8, min_elevation_deg: 10, max_elevation_deg: 60}
path_planner: {type: ompl, planner: rrt_connect}
