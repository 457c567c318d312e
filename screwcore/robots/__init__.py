"""Robot models: a Robot holds POE screws, home pose, joints and limits; loaders read files."""

from .loading import load_robot, shipped_robots
from .model import Robot, RobotFileError

__all__ = ["Robot", "RobotFileError", "load_robot", "shipped_robots"]
