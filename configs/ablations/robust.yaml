# Ablation: robust scoring: the 20 % quantile of the Gaussian score over 8 GPS-like arrivals
# Everything else as configs/thesis.yaml (the validation scene, n = 24, the thesis' parameters).
name: ablation_robust
seed: 1
scene: {name: thesis_validation}
termination: {max_views: 4}
initializer: {type: circular, n: 24, alpha_deg: 45, beta_deg: 10, tau_deg: 30.5}
scorer:
  type: robust
  inner: {type: gaussian, sigma: 0.1}
  samples: 8
  statistic: quantile
  quantile: 0.2
