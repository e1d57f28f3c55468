# YAML-level trap: dup-nested
intent: E105
exit: 2
diagnostics:
  - {code: E102, line: 1, col: 1}
  - {code: E102, line: 3, col: 3}
  - {code: E105, line: 4, col: 3}
