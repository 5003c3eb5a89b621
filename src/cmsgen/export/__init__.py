"""Exports of the low-order models: generated C code (CasADi) and linear state-space models."""
