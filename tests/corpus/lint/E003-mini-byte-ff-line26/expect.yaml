# mini with: byte-ff-line26
intent: E003
exit: 2
diagnostics:
  - {code: E003, line: 26, col: 1}
