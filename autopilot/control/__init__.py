"""The controllers.

INL-MPC (``control.mpc``) and the baselines it is compared with (``control.baselines``).
"""
