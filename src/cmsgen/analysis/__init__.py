"""Analyses: eigen-solutions with Sturm-sequence checks, frequency responses."""
