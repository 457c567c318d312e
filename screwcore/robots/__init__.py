"""Robot models: a Robot holds POE screws, home pose, joints and limits; loaders read files;
lint says what is wrong with the screws; singularity_report explains a singular configuration."""

from .example_data import example_robots
from .lint import Finding, SingularityReport, lint, lint_robot, pose_error, reference_error, singularity_report
from .loading import load_robot, robot_from_screws, shipped_robots
from .model import Robot, RobotFileError

__all__ = [
    "Finding",
    "Robot",
    "RobotFileError",
    "SingularityReport",
    "example_robots",
    "lint",
    "lint_robot",
    "load_robot",
    "pose_error",
    "reference_error",
    "robot_from_screws",
    "shipped_robots",
    "singularity_report",
]
