version: 1
- item
