# Lab 1 in Python: the thesis mission (configs/thesis.yaml) scored by your unknown_count in
# lab1_gains.py (this folder).
#   vantage run lab1.yaml --out results/lab1
#   vantage view results/lab1        (then open results/lab1/view.html)
name: lab1_python
seed: 1
scene: {name: thesis_validation}
target: {scale: 1.5, shape: cube}
termination: {max_views: 5}
initializer: {type: circular, n: 24}
scorer: {type: python, module: lab1_gains, function: unknown_count, path: .}
optimizer: {type: hill_climb, step_m: 0.1}
executor: {type: sim_uav, positioning: gps}
modeler: {type: pose_icp, method: gicp}
