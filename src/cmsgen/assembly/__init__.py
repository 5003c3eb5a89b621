"""Assembly of the global finite-element model of a whole structure (the yardstick)."""
