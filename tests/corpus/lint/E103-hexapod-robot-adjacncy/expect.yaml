# hexapod with: robot-adjacncy
intent: E103
exit: 1
diagnostics:
  - {code: E103, line: 17, col: 3}
