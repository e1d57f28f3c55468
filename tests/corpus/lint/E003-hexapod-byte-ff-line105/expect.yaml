# hexapod with: byte-ff-line105
intent: E003
exit: 2
diagnostics:
  - {code: E003, line: 105, col: 1}
