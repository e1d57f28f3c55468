# hexapod with: free-contact-exhibit
intent: W206
exit: 1
diagnostics:
  - {code: W206, line: 49, col: 3}
