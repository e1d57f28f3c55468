# mini under --max-size 100
intent: E002
exit: 2
args: ["--max-size", "100"]
diagnostics:
  - {code: E002, line: 0, col: 0}
