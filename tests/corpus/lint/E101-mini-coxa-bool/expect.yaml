# mini with: coxa-bool
intent: E101
exit: 1
diagnostics:
  - {code: E101, line: 13, col: 17}
