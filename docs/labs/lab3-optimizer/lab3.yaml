# Lab 3: the thesis mission with your lab_compass_search as the optimizer.
#   vantage --plugin-path build/plugins run lab3.yaml --out results/lab3
#   vantage view results/lab3        (then open results/lab3/view.html)
# Compare: --set optimizer.type=hill_climb, and --set optimizer.type=exhaustive_grid
name: lab3
seed: 1
scene: {name: thesis_validation}
target: {scale: 1.5, shape: cube}
termination: {max_views: 5}
optimizer: {type: lab_compass_search, step_m: 0.2, min_step_m: 0.0125}
executor: {type: sim_uav, positioning: gps}
