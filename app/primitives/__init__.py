"""Scene primitives: small classes that own their viser handles, built once and updated by assignment.

Each takes a scene (client.scene) and a node-name prefix; `update(...)` takes screwcore results.
"""

from .chain import ChainState, ChainView, chain_state
from .field import VelocityFieldView
from .frame import FrameView
from .motion import ScrewMotionView
from .screw_axis import MovingScrewAxisView, ScrewAxesView, ScrewAxisView
from .twist import TwistView
from .wrench import WrenchView

__all__ = [
    "ChainState",
    "ChainView",
    "FrameView",
    "MovingScrewAxisView",
    "ScrewAxesView",
    "ScrewAxisView",
    "ScrewMotionView",
    "TwistView",
    "VelocityFieldView",
    "WrenchView",
    "chain_state",
]
