robot: [1, 2
behaviors: {}
