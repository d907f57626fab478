session:
  condition: M4
