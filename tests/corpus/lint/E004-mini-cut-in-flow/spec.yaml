version: 1
name: mini
robot:
  legs: 6
  adjacency: [[0, 