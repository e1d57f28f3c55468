# mini with: empty-gait
intent: E303
exit: 1
diagnostics:
  - {code: E303, line: 24, col: 3}
