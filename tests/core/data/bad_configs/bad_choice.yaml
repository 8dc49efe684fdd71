executor:
  type: sim_uav
  positioning: laser
