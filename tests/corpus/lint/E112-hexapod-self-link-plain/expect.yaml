# hexapod with: self-link-plain
intent: E112
exit: 1
diagnostics:
  - {code: E112, line: 97, col: 5}
