version: 1
name: a: b
