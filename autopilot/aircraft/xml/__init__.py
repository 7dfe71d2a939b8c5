"""JSBSim's XML read with line numbers and its tables."""
