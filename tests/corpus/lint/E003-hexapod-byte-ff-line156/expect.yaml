# hexapod with: byte-ff-line156
intent: E003
exit: 2
diagnostics:
  - {code: E003, line: 156, col: 1}
