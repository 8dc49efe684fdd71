# The thesis method on a house facade at 5 cm (issue 13: a 3-view mission at scale, its memory
# and time per stage in docs/performance.md, "A mission on the facade"):
#   build/bin/vantage run experiments/facade/facade.yaml
# Not in configs/: Missions.EveryShippedConfigCompletesWithAModel runs every config there, and
# this one takes minutes and gigabytes.
name: facade
seed: 1
scene:
  name: file
  file: scene.yaml            # relative to this config
camera:
  far_m: 30                   # the circle is 12.8 m out and 12.8 m up
map:
  resolution_m: 0.05
termination:
  max_views: 3
initializer:                  # Eq. 4.1-4.2 with a 41 deg band (beta 2 deg) frames the 10 m block
  type: circular
  n: 24
  alpha_deg: 45
  beta_deg: 2
  tau_deg: 20
optimizer:
  type: hill_climb
  step_m: 1.0
executor:
  type: sim_uav
  positioning: gps
modeler:
  type: pose_icp
  registration_voxel_m: 0.05  # the map's resolution: the 5 mm default would keep millions of points a cloud
  point_sigma_m: 0.3           # about sim_uav's depth noise at these depths (0.25 m at the clouds' median 11.8 m,
                               # 0.13-0.59 m over 9-18 m); 0.015, a 5 cm voxel's spread, overstated the matches'
                               # evidence and moved the cameras away (docs/performance.md, "A mission on the facade")
  model_voxel_m: 0.02
  mesh: none                  # at this size the mesh's voxel grows to 5.2 cm and it had 15.4 M triangles (428 MB written)
