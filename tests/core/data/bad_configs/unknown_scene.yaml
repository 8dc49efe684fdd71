scene:
  name: moon
