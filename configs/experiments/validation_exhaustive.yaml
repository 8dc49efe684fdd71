# Thesis Table 5.1: the exhaustive validation set (24 x 14^3 views per step) on the validation
# scene, until the unknown cells stop changing (at most 8 views), 5 seeds.
name: validation_exhaustive
base: ../thesis_exhaustive.yaml
set:
  termination.max_views: 8
  termination.min_unknown_change: 1
  output.save_clouds: false
  output.save_views: false
  output.save_map: false
  modeler.mesh: none  # no table reads the surface mesh
seeds: {count: 5, start: 1}
