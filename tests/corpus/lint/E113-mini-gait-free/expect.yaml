# mini with: gait-free
intent: E113
exit: 1
diagnostics:
  - {code: E113, line: 24, col: 3}
