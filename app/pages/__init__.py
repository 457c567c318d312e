"""The app's own pages (importing this registers them)."""

from . import playground, robot, robot_debug, wrench  # noqa: F401  (robot_debug replaces robot's page)
