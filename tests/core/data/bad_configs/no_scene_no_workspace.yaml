scene:
  name: none
