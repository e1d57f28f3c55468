robot: {legs: 6
behaviors: {}
