"""What one capture is asked to do (no bpy): a frozen CaptureSettings, checked once.

The command line (capture_cli.py), the add-on (addon.py) and the budget pilot
(budget_session.py) each build one; the Flamenco job type builds the command line. The
checks raise CaptureError with the option's name, so each front end reports the same message.
"""

import dataclasses
from typing import Optional, Tuple

from . import budget, geometry, limits, manifest
from .errors import CaptureError

CAMERA_PATHS = ("auto", "tiled", "per-view")  # --camera-path (tiled_camera.py)
BOX_MODES = ("cube", "tight")
DEPTH_TYPES = ("half", "float")


def _one_of(name, value, choices):
    if value not in choices:
        raise CaptureError("%s must be one of %s, not %r" % (name, ", ".join(choices), value))


@dataclasses.dataclass(frozen=True)
class CaptureSettings:
    """The settings of a capture into one directory (docs/capture.md). None means "the
    scene's" (samples, seed), "all" (shard, pairs, max_views) or "chosen by the box"
    (face_samples: proportional with a tight box, uniform with a cube)."""

    angular: int = 8                       # N
    spatial: int = 64                      # W
    samples: Optional[int] = None          # Cycles samples per pixel
    box_mode: str = "tight"
    box_object: Optional[str] = None       # fit the box to this object instead of the scene
    face_samples: Optional[str] = None     # geometry.FACE_SAMPLES_MODES
    margin: float = 0.01
    depth_type: str = "float"
    denoise: str = "off"
    seed: Optional[int] = None
    shard: Optional[Tuple[int, int]] = None  # (k, m): the views with index % m == k - 1
    max_views: Optional[int] = None        # stop after rendering this many (resume later)
    pairs: Optional[Tuple[int, ...]] = None  # ordered face pairs to render
    environment: str = "auto"              # manifest.ENVIRONMENT_MODES
    environment_size: int = 1024
    camera_path: str = "auto"
    verify: bool = False                   # read every finished view back
    quiet: bool = True                     # hide Blender's render output
    # explicit grids (--budget's choice: the six faces' (Nu, Nv), N the largest) replace the
    # rule; plan: the budget record that chose them, for the manifest
    grids: Optional[Tuple[Tuple[int, int], ...]] = None
    plan: Optional[dict] = dataclasses.field(default=None, compare=False)
    # --budget: a pilot chooses N, W and the grids (budget_session.py)
    budget_bytes: Optional[int] = None
    budget_spatial: Optional[int] = None   # --budget with --spatial W: that W, grids planned
    pilot_samples: int = budget.PILOT_SAMPLES
    pilot_only: bool = False

    def __post_init__(self):
        limits.check_angular(self.angular)
        limits.check_spatial(self.spatial)
        limits.check_environment_width(self.environment_size)
        _one_of("--box", self.box_mode, BOX_MODES)
        if self.box_object is not None and not self.box_object.strip():
            raise CaptureError("--box-object needs an object's name")
        if self.face_samples is not None:
            _one_of("--face-samples", self.face_samples, geometry.FACE_SAMPLES_MODES)
        _one_of("--depth", self.depth_type, DEPTH_TYPES)
        _one_of("--denoise", self.denoise, manifest.DENOISE_MODES)
        _one_of("--environment", self.environment, manifest.ENVIRONMENT_MODES)
        _one_of("--camera-path", self.camera_path, CAMERA_PATHS)
        if self.shard is not None and not 1 <= self.shard[0] <= self.shard[1]:
            raise CaptureError("shard %d of %d does not exist" % tuple(self.shard))
        if self.grids is not None and (
                len(self.grids) != geometry.NUM_FACES
                or max(max(x) for x in self.grids) != self.angular):
            raise CaptureError("the sample grids %r do not have N = %d as their largest count"
                               % ([list(x) for x in self.grids], self.angular))
        if self.budget_bytes is not None:
            budget.check_budget(self.budget_bytes)
            if self.pilot_samples < 1:
                raise CaptureError("--pilot-samples must be >= 1, not %d" % self.pilot_samples)
            if self.budget_spatial is not None:
                budget.check_spatial(self.budget_spatial)
        elif self.budget_spatial is not None:
            raise CaptureError("a W for the budget's plan needs --budget")
        elif self.pilot_only:
            raise CaptureError("--pilot-only needs --budget")

    @property
    def face_samples_mode(self):
        """The grids' rule: the one asked for, else the box's default."""
        return self.face_samples or geometry.default_face_samples_mode(self.box_mode)

    @property
    def shard_record(self):
        """The shard as the manifest writes it ({"k", "m"}), or None."""
        return None if self.shard is None else {"k": self.shard[0], "m": self.shard[1]}

    def replace(self, **changes):
        """A copy with changes, checked again."""
        return dataclasses.replace(self, **changes)
