# hexapod with: link-no-kind
intent: E102
exit: 1
diagnostics:
  - {code: E102, line: 98, col: 5}
