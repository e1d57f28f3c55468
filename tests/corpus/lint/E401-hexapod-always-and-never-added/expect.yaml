# hexapod with: always-and-never-added
intent: E401
exit: 1
diagnostics:
  - {code: E401, line: 142, col: 5}
