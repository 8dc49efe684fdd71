# Thesis Table 5.2: hill climbing (n = 24) on the validation scene, same stopping rule, 5 seeds.
name: validation_hill_climb
base: ../thesis.yaml
set:
  termination.max_views: 8
  termination.min_unknown_change: 1
  output.save_clouds: false
  output.save_views: false
  output.save_map: false
  modeler.mesh: none  # no table reads the surface mesh
seeds: {count: 5, start: 1}
