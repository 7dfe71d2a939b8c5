"""Engines and thrusters of any JSBSim aircraft for the controller's model (docs/propulsion.md)."""
