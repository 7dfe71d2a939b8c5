"""The commands: ``autopilot fly/check/plot/duel/bench/campaign/compare/explore``."""
