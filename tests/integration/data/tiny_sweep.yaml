# A small sweep for the tests: 2 scorers x 2 seeds, one view each, quick modelling.
name: tiny
base: ../../../configs/thesis.yaml
set:
  termination.max_views: 1
  output.save_clouds: false
  output.save_views: false
  output.save_map: false
  modeler.use_help_clouds: false
seeds: [1, 2]
axes:
  scorer.type: [gaussian, unobserved_voxel]
