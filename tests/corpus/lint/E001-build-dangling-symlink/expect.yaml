# built at test time: dangling-symlink
intent: E001
exit: 2
build: {kind: "dangling_symlink"}
diagnostics:
  - {code: E001, line: 0, col: 0}
