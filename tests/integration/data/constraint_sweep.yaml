# A sweep whose second variant breaks a plugin's cross-field constraint: refused before any run.
name: constraint
base: ../../../configs/thesis.yaml
seeds: [1]
set:
  termination.max_views: 1
variants:
  - name: dome
    set:
      initializer: {type: view_sphere, min_elevation_deg: 10, max_elevation_deg: 60}
  - name: inverted
    set:
      initializer: {type: view_sphere, min_elevation_deg: 50, max_elevation_deg: 40}
