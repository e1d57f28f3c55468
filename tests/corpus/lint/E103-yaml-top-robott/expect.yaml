# YAML-level trap: top-robott
intent: E103
exit: 1
diagnostics:
  - {code: E102, line: 1, col: 1}
  - {code: E103, line: 3, col: 1}
