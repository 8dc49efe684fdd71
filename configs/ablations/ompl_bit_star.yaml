# Ablation: OMPL BIT* paths
# Everything else as configs/thesis.yaml (the validation scene, n = 24, the thesis' parameters).
name: ablation_ompl_bit_star
seed: 1
scene: {name: thesis_validation}
termination: {max_views: 4}
initializer: {type: circular, n: 24, alpha_deg: 45, beta_deg: 10, tau_deg: 30.5}
path_planner: {type: ompl, planner: bit_star, time_limit_s: 1.0}
