# hexapod with: wave-doubled
intent: W304
exit: 1
diagnostics:
  - {code: E303, line: 131, col: 3}
  - {code: W304, line: 131, col: 16}
