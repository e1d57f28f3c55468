# mini with: gait-leg-6
intent: E109
exit: 1
diagnostics:
  - {code: E109, line: 24, col: 33}
