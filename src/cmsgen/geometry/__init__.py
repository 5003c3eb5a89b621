"""Rigid geometry: rotations and rigid-body transformations (numeric)."""
