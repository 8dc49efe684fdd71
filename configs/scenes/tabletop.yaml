# A scene file: a table with a box (the target) and a vase beside it, in a 3 x 3 m room.
workspace_min: [-1.5, -1.5, 0.1]
workspace_max: [1.5, 1.5, 2.5]
floor: true
objects:
  - {name: table, shape: box, size: [0.8, 0.6, 0.75], position: [0, 0, 0]}
  - {name: parcel, shape: box, size: [0.2, 0.15, 0.12], position: [0.1, 0, 0.75], yaw_deg: 20, target: true}
  - {name: vase, shape: cylinder, size: [0.12, 0.12, 0.3], position: [-0.25, 0.15, 0.75]}
