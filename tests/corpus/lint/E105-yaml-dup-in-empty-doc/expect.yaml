# YAML-level trap: dup-in-empty-doc
intent: E105
exit: 2
diagnostics:
  - {code: E102, line: 1, col: 1}
  - {code: E102, line: 1, col: 1}
  - {code: E103, line: 1, col: 1}
  - {code: E105, line: 2, col: 1}
