# Lab 4: the thesis mission flown along the paths of your lab_astar.
#   vantage --plugin-path build/plugins run lab4.yaml --out results/lab4
#   vantage view results/lab4        (then open results/lab4/view.html)
name: lab4
seed: 1
scene: {name: thesis_validation}
target: {scale: 1.5, shape: cube}
termination: {max_views: 5}
path_planner: {type: lab_astar, grid_step_m: 0.1}
collision_checker: {type: octomap_clearance}
executor: {type: sim_uav, positioning: gps}
