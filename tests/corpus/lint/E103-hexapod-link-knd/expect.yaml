# hexapod with: link-knd
intent: E103
exit: 1
diagnostics:
  - {code: E103, line: 98, col: 82}
