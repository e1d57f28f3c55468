# hexapod with: inv-import
intent: E107
exit: 1
diagnostics:
  - {code: E107, line: 143, col: 13}
