# mini with: big-margin
intent: E302
exit: 1
diagnostics:
  - {code: E302, line: 24, col: 12}
  - {code: E302, line: 24, col: 23}
