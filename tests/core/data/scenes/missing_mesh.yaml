objects:
  - {name: ghost, shape: mesh, mesh: ../meshes/no_such.ply, target: true}
