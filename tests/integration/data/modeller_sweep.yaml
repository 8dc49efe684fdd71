# A modeller ablation for the tests: 2 modellers x 2 seeds, one view each. The runs of one seed
# differ only in their modeller, so they share one flight.
name: modellers
base: ../../../configs/thesis.yaml
set:
  termination.max_views: 1
  output.save_clouds: false
  output.save_views: false
  output.save_map: false
  modeler.use_help_clouds: false
  modeler.mesh: none
seeds: [1, 2]
axes:
  modeler.method: [gicp, none]
