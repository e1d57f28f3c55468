version: 1
name: "mini
robot: {}
