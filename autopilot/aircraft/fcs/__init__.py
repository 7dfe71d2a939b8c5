"""The flight-control system read as writers and piecewise-linear maps of the commands."""
