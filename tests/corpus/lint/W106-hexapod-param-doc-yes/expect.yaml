# hexapod with: param-doc-yes
intent: W106
exit: 1
diagnostics:
  - {code: W106, line: 52, col: 69}
