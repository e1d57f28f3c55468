# built at test time: missing-parent
intent: E001
exit: 2
build: {kind: "missing_parent"}
diagnostics:
  - {code: E001, line: 0, col: 0}
