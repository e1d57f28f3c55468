version: 1
name: *nowhere
