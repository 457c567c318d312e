"""The lessons as a screwlab extension (entry point "screwlab.extensions": lessons): importing this module
registers the pages "lessons" and "lesson" and the subcommands `lessons`, `lesson ID`, `export ID`."""

from . import cli, pages  # noqa: F401
