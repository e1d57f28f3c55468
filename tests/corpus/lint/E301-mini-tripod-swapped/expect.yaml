# mini with: tripod-swapped
intent: E301
exit: 1
diagnostics:
  - {code: E301, line: 24, col: 12}
  - {code: E302, line: 24, col: 12}
  - {code: E301, line: 24, col: 23}
  - {code: E302, line: 24, col: 23}
