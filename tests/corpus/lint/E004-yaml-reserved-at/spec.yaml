version: 1
name: @home
