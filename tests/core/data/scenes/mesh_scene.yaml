workspace_min: [-1, -1, 0.1]
workspace_max: [1, 1, 2]
objects:
  - {name: plinth, shape: box, size: [0.4, 0.4, 0.5], position: [0, 0, 0]}
  - {name: tetra, shape: mesh, mesh: ../meshes/tetra.obj, scale: 0.2, position: [0, 0, 0.5], yaw_deg: 90, target: true}
