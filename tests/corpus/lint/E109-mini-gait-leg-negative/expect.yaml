# mini with: gait-leg-negative
intent: E109
exit: 1
diagnostics:
  - {code: E303, line: 24, col: 3}
  - {code: E109, line: 24, col: 30}
