# mini with: name-octal
intent: W106
exit: 1
diagnostics:
  - {code: E101, line: 2, col: 7}
  - {code: W106, line: 2, col: 7}
