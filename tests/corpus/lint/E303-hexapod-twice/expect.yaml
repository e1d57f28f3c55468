# hexapod with: twice
intent: E303
exit: 1
diagnostics:
  - {code: E303, line: 137, col: 3}
  - {code: W304, line: 138, col: 14}
