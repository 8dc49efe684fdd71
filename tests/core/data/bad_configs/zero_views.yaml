termination:
  max_views: 0
