# Beyond the thesis: the same validation scene with other gains, an NLopt optimizer and robust
# scoring; unknown cells and coverage against views.
name: ablation
base: ../thesis.yaml
set:
  termination.max_views: 5
  output.save_clouds: false
  output.save_views: false
  output.save_map: false
  modeler.mesh: none  # no table reads the surface mesh
seeds: {count: 5, start: 1}
variants:
  - {name: thesis_gaussian_hill_climb, set: {}}
  - {name: entropy, set: {scorer: "{type: entropy}"}}
  - {name: occlusion_aware, set: {scorer: "{type: occlusion_aware}"}}
  - {name: rear_side_voxel, set: {scorer: "{type: rear_side_voxel}"}}
  - {name: nlopt_cobyla, set: {optimizer: "{type: nlopt, algorithm: cobyla, max_evaluations: 80}"}}
  - {name: robust_q20, set: {scorer: "{type: robust, inner: {type: gaussian}, samples: 6, statistic: quantile, quantile: 0.2}"}}
