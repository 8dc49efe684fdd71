camera:
  width: 8
  height: 8
  ray_step_px: 10
