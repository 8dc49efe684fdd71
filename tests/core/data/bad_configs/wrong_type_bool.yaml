output:
  save_map: perhaps
