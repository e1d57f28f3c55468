# mini with: pairs
intent: E301
exit: 1
diagnostics:
  - {code: E301, line: 24, col: 11}
  - {code: E302, line: 24, col: 11}
  - {code: E301, line: 24, col: 27}
  - {code: E302, line: 24, col: 27}
