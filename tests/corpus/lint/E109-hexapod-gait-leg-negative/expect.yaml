# hexapod with: gait-leg-negative
intent: E109
exit: 1
diagnostics:
  - {code: E303, line: 137, col: 3}
  - {code: E109, line: 138, col: 32}
