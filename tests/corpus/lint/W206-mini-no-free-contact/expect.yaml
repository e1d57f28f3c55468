# mini with: no-free-contact
intent: W206
exit: 1
diagnostics:
  - {code: W206, line: 16, col: 3}
