# hexapod with: set-left-8
intent: E109
exit: 1
diagnostics:
  - {code: E109, line: 19, col: 18}
