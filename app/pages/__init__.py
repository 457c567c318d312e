"""The app's own pages (importing this registers them)."""

from . import playground, robot, wrench  # noqa: F401
