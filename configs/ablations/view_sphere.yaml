# Ablation: views spread on a dome instead of the thesis' circle
# Everything else as configs/thesis.yaml (the validation scene, n = 24, the thesis' parameters).
name: ablation_view_sphere
seed: 1
scene: {name: thesis_validation}
termination: {max_views: 4}
initializer: {type: view_sphere, n: 24, radius_m: 0.6, min_elevation_deg: 5, max_elevation_deg: 70}
path_planner: {type: straight_line}
