# mini with: robot-adjacncy
intent: E103
exit: 1
diagnostics:
  - {code: E103, line: 5, col: 3}
