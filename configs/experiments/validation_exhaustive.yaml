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
  # Nor the model: these tables are the flight's (iterations.csv), so no registration, and the
  # main clouds only. (The help clouds are still captured: they draw from the noise stream.)
  modeler.method: none
  modeler.use_help_clouds: false
seeds: {count: 5, start: 1}
