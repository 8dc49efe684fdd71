# Thesis Table 5.3: hill climbing with n = 24, 18, 12, 6, 3, 1 initial views, five views each.
name: n_views
base: ../thesis.yaml
set:
  termination.max_views: 5
  output.save_clouds: false
  output.save_views: false
  output.save_map: false
  modeler.mesh: none  # no table reads the surface mesh
  # Nor the model: these tables are the flight's (iterations.csv), so no registration, and the
  # main clouds only. (The help clouds are still captured: they draw from the noise stream.)
  modeler.method: none
  modeler.use_help_clouds: false
seeds: {count: 5, start: 1}
axes:
  initializer.n: [24, 18, 12, 6, 3, 1]
