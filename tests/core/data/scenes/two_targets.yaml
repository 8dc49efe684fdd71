objects:
  - {name: a, shape: box, target: true}
  - {name: b, shape: sphere, target: true}
