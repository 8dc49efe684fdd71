name: zip
base: ../../../configs/thesis.yaml
mode: zip
axes:
  initializer.n: [24, 12]
  termination.max_views: [2, 4]
