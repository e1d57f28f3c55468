# hexapod with: byte-ff-line53
intent: E003
exit: 2
diagnostics:
  - {code: E003, line: 53, col: 1}
