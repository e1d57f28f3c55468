# hexapod with: gait-free
intent: E113
exit: 1
diagnostics:
  - {code: E113, line: 131, col: 3}
