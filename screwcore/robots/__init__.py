"""Robot models: a Robot holds POE screws, home pose, joints and limits; loaders read files;
lint says what is wrong with the screws; singularity_report explains a singular configuration."""

from .example_data import example_robots
from .lint import Finding, lint, lint_robot, pose_error, reference_error
from .loading import load_robot, shipped_robots
from .model import Robot, RobotFileError, robot_from_screws
from .singularity import SingularityReport, singularity_report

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
