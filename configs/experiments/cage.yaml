# Thesis Tables 5.4-5.5: the five objects in the cage, n = 12, three main clouds, under motion
# capture as the thesis flew (appendix B) and under the GPS-like model, each with the modeller's
# clouds matched to the known cage (the default) and to each other only: help and main clouds,
# flight time, F-scores, the model's Chamfer distance and the pose errors before and after
# registration.
name: cage
base: ../cage_cereal.yaml
set:
  output.save_clouds: false
  output.save_views: false
  output.save_map: false
  modeler.mesh: none  # no table reads the surface mesh
seeds: {count: 5, start: 1}
axes:
  executor.positioning: [mocap, gps]
  modeler.environment_anchor: [true, false]
variants:
  - {name: cereal, set: {scene.object: cereal}}
  - {name: extinguisher, set: {scene.object: extinguisher}}
  - {name: head, set: {scene.object: head}}
  - {name: dinos, set: {scene.object: dinos}}
  - {name: router, set: {scene.object: router}}
