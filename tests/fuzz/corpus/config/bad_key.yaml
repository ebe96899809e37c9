filter:
  particles: 10
  partcles: 3
