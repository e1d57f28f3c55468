# hexapod with: inv-flying
intent: E108
exit: 1
diagnostics:
  - {code: E108, line: 143, col: 13}
