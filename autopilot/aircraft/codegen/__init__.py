"""The generated, numba-compiled aero source and its helpers."""
