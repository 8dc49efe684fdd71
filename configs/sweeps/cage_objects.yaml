# The cage experiment (Tables 5.4-5.5) as a sweep over the five objects (variants), GPS-like
# against motion-capture positioning, 3 seeds.
name: cage_objects
base: ../cage_cereal.yaml
set:
  output.save_clouds: false
  output.save_views: false
seeds: [1, 2, 3]
axes:
  executor.positioning: [gps, mocap]
variants:
  - {name: cereal, set: {scene.object: cereal}}
  - {name: extinguisher, set: {scene.object: extinguisher}}
  - {name: head, set: {scene.object: head}}
  - {name: dinos, set: {scene.object: dinos}}
  - {name: router, set: {scene.object: router}}
