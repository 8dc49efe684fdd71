# The thesis method on a scene loaded from a file (configs/scenes/tabletop.yaml): a parcel on a
# table next to a vase that occludes part of it.
name: tabletop
seed: 1
scene:
  name: file
  file: scenes/tabletop.yaml   # relative to this config
termination:
  max_views: 4
initializer:
  type: circular
  n: 16
