# hexapod with: name-octal
intent: W106
exit: 1
diagnostics:
  - {code: E101, line: 7, col: 7}
  - {code: W106, line: 7, col: 7}
