# Rule: the top level must be a mapping
- vehicle
- front
- rear
