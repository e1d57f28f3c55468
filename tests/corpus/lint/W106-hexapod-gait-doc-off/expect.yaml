# hexapod with: gait-doc-off
intent: W106
exit: 1
diagnostics:
  - {code: W106, line: 139, col: 10}
