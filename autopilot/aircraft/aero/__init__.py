"""An aircraft's aerodynamics translated.

Functions, operators, resolution, the alpha-dot split, evaluation.
"""
