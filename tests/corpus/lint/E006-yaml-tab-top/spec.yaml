version: 1
robot:
	legs: 6
