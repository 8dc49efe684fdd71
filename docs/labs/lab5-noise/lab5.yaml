# Lab 5: the thesis mission modelled by your lab_fuse, with GPS-like positioning noise.
#   vantage --plugin-path build/plugins run lab5.yaml --out results/lab5
#   vantage view results/lab5        (then open results/lab5/view.html)
# Compare: --set executor.positioning=none (or mocap), --set modeler.type=pose_icp
name: lab5
seed: 1
scene: {name: thesis_validation}
target: {scale: 1.5, shape: cube}
termination: {max_views: 5}
executor: {type: sim_uav, positioning: gps}
modeler: {type: lab_fuse}     # its parameters: voxel_m (0.003), crop_margin_m (0.05), use_help_clouds
