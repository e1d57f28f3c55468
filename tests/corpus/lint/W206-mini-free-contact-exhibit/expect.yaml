# mini with: free-contact-exhibit
intent: W206
exit: 1
diagnostics:
  - {code: W206, line: 16, col: 3}
