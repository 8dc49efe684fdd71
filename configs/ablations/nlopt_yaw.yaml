# Ablation: NLopt Sbplx over position and yaw
# Everything else as configs/thesis.yaml (the validation scene, n = 24, the thesis' parameters).
name: ablation_nlopt_yaw
seed: 1
scene: {name: thesis_validation}
termination: {max_views: 4}
initializer: {type: circular, n: 24, alpha_deg: 45, beta_deg: 10, tau_deg: 30.5}
optimizer: {type: nlopt, algorithm: sbplx, optimize_yaw: true, max_evaluations: 150}
