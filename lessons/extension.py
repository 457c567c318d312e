"""The lessons as a screwlab extension (entry point "screwlab.extensions": lessons): importing this module
registers the pages "lessons" and "lesson", the subcommands `lessons`, `lesson ID`, `export ID`, and the
exercises as questions for a class."""

from . import cli, pages, questions  # noqa: F401
