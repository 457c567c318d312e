"""The app's own pages (importing this registers them)."""

from . import home, playground, robot, wrench  # noqa: F401
