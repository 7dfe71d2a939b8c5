"""An aircraft's definition read from its JSBSim XML files."""
