# Lab 5's experiment: positioning noise (none, motion capture, GPS-like) x modeller (your
# lab_fuse at the estimated poses, pose_icp's GICP registration) x scorer (the thesis' Gaussian,
# and robust: the Gaussian's mean over 8 arrival poses), 3 seeds. 36 missions, a few minutes:
#   vantage --plugin-path build/plugins sweep lab5_sweep.yaml --out results/lab5 --jobs 2
#   vantage report results/lab5 --html
name: lab5
base: lab5.yaml
set:
  output.save_clouds: false
seeds: {count: 3, start: 1}
mode: grid
axes:
  executor.positioning: [none, mocap, gps]
  modeler.type: [lab_fuse, pose_icp]
  scorer.type: [gaussian, robust]
