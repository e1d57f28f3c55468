# hexapod with: tripod-doubled
intent: W304
exit: 1
diagnostics:
  - {code: E303, line: 137, col: 3}
  - {code: W304, line: 138, col: 25}
