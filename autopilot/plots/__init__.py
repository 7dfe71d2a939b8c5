"""Plots of flight logs: one run, several runs on the same axes, the route, the compass."""
