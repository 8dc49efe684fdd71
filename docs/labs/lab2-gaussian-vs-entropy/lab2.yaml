# Lab 2: the thesis mission (configs/thesis.yaml), the base of the sweep lab2_sweep.yaml.
name: lab2
seed: 1
scene: {name: thesis_validation}
target: {scale: 1.5, shape: cube}
termination: {max_views: 4}
initializer: {type: circular, n: 24}
scorer: {type: gaussian, mu: 0.5, sigma: 0.1}
optimizer: {type: hill_climb, step_m: 0.1}
executor: {type: sim_uav, positioning: gps}
modeler: {type: pose_icp, method: none}   # the model is not this lab's question: skip registration
output: {save_clouds: false}
