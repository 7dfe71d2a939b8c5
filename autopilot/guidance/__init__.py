"""Route geometry over the ground.

Tracks, circles, turns, loiter entries, direct-to and L1 guidance.
"""
