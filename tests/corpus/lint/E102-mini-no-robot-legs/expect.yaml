# mini with: no-robot-legs
intent: E102
exit: 1
diagnostics:
  - {code: E102, line: 4, col: 3}
