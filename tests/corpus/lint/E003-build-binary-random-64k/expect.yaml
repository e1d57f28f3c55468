# built at test time: binary-random-64k
intent: E003
exit: 2
build: {kind: "random", bytes: 65536, seed: 7}
diagnostics:
  - {code: E003, line: 1, col: 133}
