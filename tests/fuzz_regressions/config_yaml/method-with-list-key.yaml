method:
  ? [x]
  : 1
