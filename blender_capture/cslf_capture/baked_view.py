"""The recorded view transform baked into a table, for players whose OpenColorIO is older than
the config (docs/capture.md, "Baked view"). Blender 5.0's config is profile 2.4; the player's
OpenColorIO (Debian's 2.1) reads it down-converted and cannot build the views that need 2.4's
built-in transforms (the ACES 2.0 output transforms). The capture runs where a new enough
OpenColorIO is: PyOpenColorIO (the `opencolorio` wheel in the bpy module's environment) bakes
the view, look, display and gamma (not the exposure: the player scales by 2^exposure first)
on the lattice and log2 shaper of lib's bakeDisplayLut (lib/src/display_lut.cpp), which the
player then applies as it applies its own tables. Rule: bake whenever the config's profile is
newer than the oldest OpenColorIO the players are built with (PLAYER_OCIO); which views a
down-converted config loses is the player's concern, and a table costs 3.3 MB."""

import hashlib
import math
import os

import numpy as np

from . import integrity
from .errors import DiskFullError

PLAYER_OCIO = (2, 1)  # Debian 12's libopencolorio-dev, what cslf-play and cslf-render link
FILE = "baked_view.f32"
EDGE = 65
LOW_STOPS = -12.5
PROBE_SEED = 14


def profile_of(text):
    """(major, minor) of an ocio_profile_version such as '2', '2.4'; None when unreadable."""
    parts = str(text).strip().split(".")
    try:
        return (int(parts[0]), int(parts[1]) if len(parts) > 1 else 0)
    except ValueError:
        return None


def needed(profile_version):
    """Whether a config of this profile version needs its view baked for the players."""
    p = profile_of(profile_version)
    return p is not None and p > PLAYER_OCIO


def processor(config_path, display, view, look, gamma):
    """Blender's display pipeline less the exposure (as lib's blenderProcessor): the look in its
    own process space, the view and display, then the display-referred power 1 / gamma."""
    import PyOpenColorIO as OCIO
    config = OCIO.Config.CreateFromFile(config_path)
    dvt = OCIO.DisplayViewTransform(src="scene_linear", display=display, view=view)
    pipeline = OCIO.LegacyViewingPipeline()
    pipeline.setDisplayViewTransform(dvt)
    if look and look != "None":
        pipeline.setLooksOverrideEnabled(True)
        pipeline.setLooksOverride(look)
    if gamma != 1.0:
        e = 1.0 / max(float(gamma), 1e-5)
        pipeline.setDisplayCC(OCIO.ExponentTransform(value=[e, e, e, 1.0]))
    return pipeline.getProcessor(config, config.getCurrentContext()).getDefaultCPUProcessor()


def _apply(cpu, rgb):
    """cpu applied to an (n, 3) float32 array."""
    out = np.ascontiguousarray(rgb, dtype=np.float32).copy()
    cpu.applyRGB(out.reshape(-1))
    return out


def scene_white(cpu):
    """The smallest scene-linear grey shown as display white (every channel >= 0.999),
    searched over [2^-8, 2^12] as DisplayTransform::sceneWhite."""
    def white(stops):
        c = _apply(cpu, np.full((1, 3), 2.0 ** stops, dtype=np.float32))[0]
        return float(c.min()) >= 0.999
    lo, hi = -8.0, 12.0
    if white(lo):
        return 2.0 ** lo
    if not white(hi):
        return 2.0 ** hi
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        if white(mid):
            hi = mid
        else:
            lo = mid
    return 2.0 ** hi


def shaper(white, edge=EDGE, low=LOW_STOPS):
    """bakeDisplayLut's high stops: about 16 times white (at most 2^16), stretched so that
    scene-linear 1 is a lattice point."""
    top = min(math.log2(white) + 4.0, 16.0)
    one = math.log2(1.0 + 2.0 ** low) - low
    steps = max(1.0, math.floor(one / (top - low) * (edge - 1) + 0.5))  # C++ std::round
    return float(np.float32(low + one * (edge - 1) / steps))


def lattice_axis(edge, low, high):
    """The shaper's inverse at each lattice point, in float32 as lib computes it."""
    t = np.arange(edge, dtype=np.float32) / np.float32(edge - 1)
    low32, high32 = np.float32(low), np.float32(high)
    return np.maximum(np.exp2(low32 + t * (high32 - low32)) - np.exp2(low32),
                      np.float32(0)).astype(np.float32)


def lookup(table, edge, low, high, rgb):
    """DisplayLut::lookup: the shaper, then trilinear interpolation; rgb (n, 3)."""
    t = (np.log2(np.maximum(rgb, 0.0) + 2.0 ** low) - low) / (high - low)
    p = np.clip(t, 0.0, 1.0) * (edge - 1)
    base = np.minimum(np.floor(p).astype(int), edge - 2)
    f = p - base
    cube = table.reshape(edge, edge, edge, 3)  # [b][g][r]
    out = np.zeros_like(rgb, dtype=np.float64)
    for corner in range(8):
        d = np.array([corner & 1, (corner >> 1) & 1, corner >> 2])
        w = np.prod(np.where(d == 1, f, 1.0 - f), axis=1)
        idx = base + d
        out += w[:, None] * cube[idx[:, 2], idx[:, 1], idx[:, 0]]
    return out


def probe_error_codes(cpu, table, edge, low, high):
    """How far the table strays from the exact transform: the 99.9th percentile, in 8-bit
    codes, over 4096 colours spread evenly in stops from 2^-12 to the shaper's top (the
    statistic of DisplayLut::probeErrorCodes; numpy's generator, not lib's)."""
    rng = np.random.default_rng(PROBE_SEED)
    probe = np.exp2(rng.uniform(-12.0, high, size=(4096, 3))).astype(np.float32)
    exact = np.clip(_apply(cpu, probe), 0.0, 1.0)
    ours = np.clip(lookup(table, edge, low, high, probe.astype(np.float64)), 0.0, 1.0)
    codes = 255.0 * np.abs(exact - ours).max(axis=1)
    return float(np.sort(codes)[4091])


def bake(config_path, display, view, look, gamma, edge=EDGE):
    """(table as an (edge^3, 3) float32 array, red fastest; low; high; probe error)."""
    cpu = processor(config_path, display, view, look, gamma)
    high = shaper(scene_white(cpu), edge)
    axis = lattice_axis(edge, LOW_STOPS, high)
    b, g, r = np.meshgrid(axis, axis, axis, indexing="ij")
    lattice = np.stack([r, g, b], axis=-1).reshape(-1, 3)
    table = _apply(cpu, lattice)
    return table, LOW_STOPS, high, probe_error_codes(cpu, table, edge, LOW_STOPS, high)


def write(outdir, colour_management, log=print):
    """Bakes the view of colour_management (the manifest's entry) into outdir/FILE when its
    config needs it; returns the manifest's "baked_view" entry, or None. Without PyOpenColorIO
    (an artist's own Blender build) it says what that means and bakes nothing: the players
    still show every view their OpenColorIO builds, so only views such as ACES 2.0 are lost."""
    cm = colour_management
    if not needed(cm.get("ocio_profile_version", "")):
        return None
    try:
        import PyOpenColorIO as OCIO
    except ImportError as e:
        log("cslf capture: warning: the scene's OpenColorIO config is profile %s, newer than the "
            "players' OpenColorIO %d.%d, and this Blender's Python has no PyOpenColorIO (%s) to "
            "bake its view transform '%s' with: players show it only if their OpenColorIO can "
            "build it (not the ACES 2.0 views); install the opencolorio wheel into this Python "
            "(./cslf setup --blender X.Y does for the official builds)"
            % (cm.get("ocio_profile_version"), PLAYER_OCIO[0], PLAYER_OCIO[1], e,
               cm["view_transform"]))
        return None
    table, low, high, probe = bake(cm["ocio_config"], cm["display_device"],
                                   cm["view_transform"], cm["look"], float(cm["gamma"]))
    data = np.ascontiguousarray(table, dtype="<f4").tobytes()
    path = os.path.join(outdir, FILE)
    tmp = os.path.join(outdir, ".%s.tmp%d" % (FILE, os.getpid()))  # hidden, as a view's
    try:
        with open(tmp, "wb") as f:
            f.write(data)
        os.replace(tmp, path)
    except OSError as e:
        integrity.remove_quietly(tmp)
        if integrity.is_disk_full(e, outdir, len(data)):
            raise DiskFullError(integrity.disk_full_message(outdir, path)) from e
        raise
    return {"file": FILE, "edge": EDGE, "low_stops": low, "high_stops": high,
            "probe_error_codes": round(probe, 4), "baked_with": "PyOpenColorIO " + OCIO.__version__,
            "sha256": hashlib.sha256(data).hexdigest(), "bytes": len(data)}
