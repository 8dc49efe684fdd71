name: grid
base: ../../../configs/thesis.yaml
seeds: {count: 3, start: 10}
axes:
  initializer.n: [24, 12, 6]
  scorer.sigma: [0.1, 0.2]
exclude:
  - {initializer.n: 6, scorer.sigma: 0.2}
variants:
  - {name: near, set: {camera.far_m: 2.0}}
  - {name: far, set: {camera.far_m: 3.0}}
