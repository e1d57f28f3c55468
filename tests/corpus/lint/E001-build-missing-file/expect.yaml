# built at test time: missing-file
intent: E001
exit: 2
build: {kind: "missing"}
diagnostics:
  - {code: E001, line: 0, col: 0}
