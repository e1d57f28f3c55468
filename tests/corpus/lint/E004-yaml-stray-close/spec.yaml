version: 1
name: x]
robot: }
