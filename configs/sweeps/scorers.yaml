# The scorer comparison: the thesis' Gaussian against the information-gain family on the
# validation scene, 5 seeds each (the seed drives the positioning and depth noise).
name: scorers
base: ../thesis.yaml
set:
  termination.max_views: 4
  output.save_clouds: false
  output.save_views: false
seeds: {count: 5, start: 1}
mode: grid
axes:
  scorer.type: [gaussian, entropy, occlusion_aware, unobserved_voxel, rear_side_voxel]
