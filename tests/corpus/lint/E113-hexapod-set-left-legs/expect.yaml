# hexapod with: set-left-legs
intent: E113
exit: 1
diagnostics:
  - {code: E113, line: 19, col: 5}
