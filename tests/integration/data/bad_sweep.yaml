name: bad
base: ../../../configs/thesis.yaml
axes:
  scorer.sigma: [0.1, -2]
