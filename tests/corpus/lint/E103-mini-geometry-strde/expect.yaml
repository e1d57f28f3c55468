# mini with: geometry-strde
intent: E103
exit: 1
diagnostics:
  - {code: E102, line: 7, col: 5}
  - {code: E103, line: 9, col: 5}
