version: 1
robot: hexapod
behaviors: {}
