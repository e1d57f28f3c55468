# mini with: wave-doubled
intent: W304
exit: 1
diagnostics:
  - {code: E303, line: 24, col: 3}
  - {code: W304, line: 24, col: 16}
