# mini with: set-legs
intent: E113
exit: 1
diagnostics:
  - {code: E113, line: 6, col: 5}
