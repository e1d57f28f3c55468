# YAML-level trap: binary-elf
intent: E003
exit: 2
diagnostics:
  - {code: E003, line: 1, col: 8}
