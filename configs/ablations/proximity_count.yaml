# Ablation: the proximity-count gain
# Everything else as configs/thesis.yaml (the validation scene, n = 24, the thesis' parameters).
name: ablation_proximity_count
seed: 1
scene: {name: thesis_validation}
termination: {max_views: 4}
initializer: {type: circular, n: 24, alpha_deg: 45, beta_deg: 10, tau_deg: 30.5}
scorer: {type: proximity_count, max_distance_m: 0.1}
