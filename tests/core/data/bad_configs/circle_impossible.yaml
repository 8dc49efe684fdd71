initializer:
  alpha_deg: 20
  beta_deg: 15
