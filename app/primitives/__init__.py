"""Scene primitives: small classes that own their viser handles, built once and updated by assignment.

Each takes a scene (client.scene) and a node-name prefix; `update(...)` takes screwcore results. Beside them:
palette (colours), formatting (readout text), quaternions (wxyz of rotations), shapes (small meshes), layer.
"""

from .batched import ArrowsView, PointsView, PolylineView
from .chain import ChainView
from .field import VelocityFieldView
from .frame import FramesView, FrameView
from .motion import ScrewMotionView
from .screw_axis import MovingScrewAxisView, ScrewAxesView, ScrewAxisView
from .twist import TwistsView, TwistView
from .wrench import WrenchesView, WrenchView

__all__ = [
    "ArrowsView",
    "ChainView",
    "FrameView",
    "FramesView",
    "MovingScrewAxisView",
    "PointsView",
    "PolylineView",
    "ScrewAxesView",
    "ScrewAxisView",
    "ScrewMotionView",
    "TwistView",
    "TwistsView",
    "VelocityFieldView",
    "WrenchView",
    "WrenchesView",
]
