# The thesis' Table 5.3: the number of initial views n = 24, 18, 12, 6, 3, 1 with hill climbing,
# five views each, 5 seeds.
name: n_views
base: ../thesis.yaml
set:
  termination.max_views: 5
  output.save_clouds: false
  output.save_views: false
seeds: {count: 5, start: 1}
axes:
  initializer.n: [24, 18, 12, 6, 3, 1]
