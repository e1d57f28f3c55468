# hexapod with: when-chosen
intent: E108
exit: 1
diagnostics:
  - {code: E108, line: 98, col: 89}
