"""The ground floor.

Errors, state vectors, bounds, messages and the stage contracts, YAML checking, units,
the compiler and cache settings.
"""
