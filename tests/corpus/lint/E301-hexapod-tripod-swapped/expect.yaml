# hexapod with: tripod-swapped
intent: E301
exit: 1
diagnostics:
  - {code: E301, line: 138, col: 14}
  - {code: E302, line: 138, col: 14}
  - {code: E301, line: 138, col: 25}
  - {code: E302, line: 138, col: 25}
