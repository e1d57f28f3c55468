# hexapod with: byte-ff-line1
intent: E003
exit: 2
diagnostics:
  - {code: E003, line: 1, col: 1}
