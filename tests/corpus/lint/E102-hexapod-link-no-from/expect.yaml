# hexapod with: link-no-from
intent: E102
exit: 1
diagnostics:
  - {code: E102, line: 98, col: 5}
