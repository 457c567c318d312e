"""Files screwlab ships and reads at run time: robots/ holds the robot models (see robots/README.md)."""
