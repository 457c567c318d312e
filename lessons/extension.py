"""The lessons as a screwlab extension (entry point "screwlab.extensions": lessons): importing this module
registers the pages "lessons" and "lesson", the subcommands `lessons`, `lesson ID`, `export ID`, `progress`, the
exercises as questions for a class, and the home screen's Continue (progress.resume)."""

from . import cli, pages, questions  # noqa: F401
