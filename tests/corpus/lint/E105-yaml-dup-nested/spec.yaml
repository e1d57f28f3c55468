version: 1
robot:
  legs: 6
  legs: 4
