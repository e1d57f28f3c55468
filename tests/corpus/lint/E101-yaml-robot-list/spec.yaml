version: 1
robot: [1]
behaviors: {}
