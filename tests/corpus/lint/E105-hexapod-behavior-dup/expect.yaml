# hexapod with: behavior-dup
intent: E105
exit: 2
diagnostics:
  - {code: E105, line: 40, col: 3}
  - {code: E105, line: 89, col: 3}
