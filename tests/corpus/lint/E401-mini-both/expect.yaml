# mini with: both
intent: E401
exit: 1
diagnostics:
  - {code: E401, line: 26, col: 5}
