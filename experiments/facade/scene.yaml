# Issue 13's large scene: a house (10 x 5 x 10 m block) on the ground of a 40 x 40 x 20 m site.
workspace_min: [-20, -20, 0.5]
workspace_max: [20, 20, 20]
floor: true
objects:
  - {name: house, shape: box, size: [10, 5, 10], position: [0, 0, 0], target: true}
