# built at test time: directory
intent: E001
exit: 2
build: {kind: "directory"}
diagnostics:
  - {code: E001, line: 0, col: 0}
