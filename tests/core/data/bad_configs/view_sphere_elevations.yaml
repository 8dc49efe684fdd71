initializer:
  type: view_sphere
  min_elevation_deg: 50
  max_elevation_deg: 40
