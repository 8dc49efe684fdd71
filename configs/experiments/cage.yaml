# Thesis Tables 5.4-5.5: the five objects in the cage, n = 12, three main clouds, GPS-like
# positioning: help and main clouds, flight time, coverage and Chamfer distance of the model.
name: cage
base: ../cage_cereal.yaml
set:
  output.save_clouds: false
  output.save_views: false
  output.save_map: false
seeds: {count: 5, start: 1}
variants:
  - {name: cereal, set: {scene.object: cereal}}
  - {name: extinguisher, set: {scene.object: extinguisher}}
  - {name: head, set: {scene.object: head}}
  - {name: dinos, set: {scene.object: dinos}}
  - {name: router, set: {scene.object: router}}
