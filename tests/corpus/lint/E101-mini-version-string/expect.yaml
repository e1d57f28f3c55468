# mini with: version-string
intent: E101
exit: 1
diagnostics:
  - {code: E101, line: 1, col: 10}
