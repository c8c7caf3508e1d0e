"""Compiled numerics (numba)."""
