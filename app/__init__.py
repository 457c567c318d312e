"""screwlab: the browser app of screw theory, and `screwlab.Viewer` for scripts and notebooks.

`import screwlab` starts nothing and imports no server code; `screwlab.Viewer` is loaded on first use."""

__all__ = ["Viewer"]


def __getattr__(name: str):
    if name == "Viewer":
        from .viewer import Viewer

        return Viewer
    raise AttributeError(f"module 'screwlab' has no attribute {name!r}")
