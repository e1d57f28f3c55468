# mini with: capacity-word-added
intent: E101
exit: 1
diagnostics:
  - {code: E101, line: 3, col: 22}
