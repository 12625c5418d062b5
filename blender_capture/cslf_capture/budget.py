"""capture --budget: the sample grids and W from a quick pilot capture, within a memory budget.

Pure Python (no bpy; numpy only inside measure()), so the planner is tested without Blender
(tests/capture/test_budget.py). Everything here is described in docs/capture.md, "Budget".

- parse_size("400MB") -> bytes.
- light_field_bytes(grids, W): what cslf-pack writes by default (bc1 + BC4 depth at W/2)
  for these grids and W: V 5 W^2 / 8 bytes, V = 5 * sum over faces of Nu * Nv.
- measure(half, grids, W, load): from the pilot's views, how fast the views change between
  neighbouring sample points (g_u, g_v) and how much detail they have (d), per face.
- plan(half, measurements, budget): the grids and W with the lowest predicted error whose
  size fits the budget, with the predicted numbers and a one-line why.
"""

import decimal
import math
import re

from . import geometry
from .errors import CaptureError

PILOT_DIR = "pilot"        # the pilot capture: OUT/pilot/, a capture directory of its own
PLAN_FILE = "plan.json"    # OUT/pilot/plan.json: the measurements and the last plan
PLAN_FORMAT = "cslf-budget-plan"
PILOT_N = 4                # the pilot's grids: proportional, N = 4 along the longest side
PILOT_W = 16               # the pilot's views: 16 x 16
PILOT_SAMPLES = 16         # --pilot-samples' default: raw, a 16 x 16 view's noise below its detail
W_CHOICES = tuple(2 ** k for k in range(3, 11))   # 8, 16, ..., 1024
MAX_COUNT = 1024           # the largest sample count on a face axis
EXITS = 5                  # every sample point of face m has a view toward each of 5 faces
TIE = 1e-9                 # relative: gains per byte this close are equal
NOT_COUNTED = ("the environment map (environment.exr, packed as its own section of "
               "width x height x 6 bytes), the 256-byte header and the 4-byte-per-view table")


class BudgetError(CaptureError):
    pass


# -- sizes -----------------------------------------------------------------------------------
_UNITS = {"": 1, "b": 1,
          "kb": 10 ** 3, "mb": 10 ** 6, "gb": 10 ** 9, "tb": 10 ** 12,
          "kib": 2 ** 10, "mib": 2 ** 20, "gib": 2 ** 30, "tib": 2 ** 40}
_SIZE = re.compile(r"\s*((?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?)\s*([A-Za-z]*)\s*")
SIZE_HELP = ("a size such as 400MB, 1.5GiB, 800KiB or a number of bytes (KB, MB, GB, TB: "
             "10^3, 10^6, 10^9, 10^12 bytes; KiB, MiB, GiB, TiB: 2^10, 2^20, 2^30, 2^40 "
             "bytes; B or nothing: bytes)")


def parse_size(text):
    """'400MB' -> 400000000, '1.5GiB' -> 1610612736, '800KiB' -> 819200, '5000' -> 5000.

    Decimal units are powers of 10, binary ones (KiB, MiB, ...) powers of 2, case is
    ignored, a space before the unit is allowed; a fraction of a byte is dropped. Anything
    else (no number, another unit, a negative, zero or non-finite size) is a BudgetError."""
    s = str(text)
    m = _SIZE.fullmatch(s)
    unit = m.group(2).lower() if m else None
    if m is None or unit not in _UNITS:
        raise BudgetError("bad --budget %r: expected %s" % (s, SIZE_HELP))
    n = int(decimal.Decimal(m.group(1)) * _UNITS[unit])
    if n < 1:
        raise BudgetError("bad --budget %r: the budget must be at least 1 byte" % s)
    return n


def format_size(n):
    """'51,200 bytes (50.0 KiB)'."""
    n = int(n)
    for unit, k in (("TiB", 2 ** 40), ("GiB", 2 ** 30), ("MiB", 2 ** 20), ("KiB", 2 ** 10)):
        if n >= k:
            return "{:,} bytes ({:.1f} {})".format(n, n / k, unit)
    return "{:,} bytes".format(n)


def view_count(grids):
    """V: the views of all 30 face pairs, 5 * sum over faces of Nu * Nv."""
    return EXITS * sum(nu * nv for nu, nv in (geometry.face_grid(grids, f)
                                              for f in range(geometry.NUM_FACES)))


def view_bytes(W):
    """Bytes of one view as cslf-pack stores it by default (--depth bc4-half): bc1 colour
    (W^2 / 2: 8 bytes per 4 x 4 block) and BC4 depth at W/2 ((W/2)^2 / 2, the same blocks):
    5 W^2 / 8 (W a multiple of 8, as every W_CHOICES is)."""
    W = int(W)
    return W * W // 2 + (W // 2) ** 2 // 2


def light_field_bytes(grids, W):
    """V * 5 W^2 / 8: the payload and depth of every view (an upper bound of the packed file less
    its header, view table and environment map: empty views are not stored)."""
    return view_count(grids) * view_bytes(W)


SMALLEST_BYTES = 30 * view_bytes(W_CHOICES[0])   # 30 views of 8 x 8: 1200 bytes


def check_budget(budget):
    """A BudgetError naming the smallest possible size when not even 30 views of 8 x 8 fit."""
    if int(budget) < SMALLEST_BYTES:
        raise BudgetError("--budget %s is too small: the smallest light field, 30 views of "
                          "%d x %d pixels (1 x 1 sample on every face), needs %s"
                          % (format_size(budget), W_CHOICES[0], W_CHOICES[0],
                             format_size(SMALLEST_BYTES)))
    return int(budget)


# -- faces ------------------------------------------------------------------------------------
def face_sides(half, f):
    """(L_u, L_v): face f's side lengths along its u and v axes (2 h)."""
    hu, hv = geometry.face_extent_uv(half, f)
    return 2.0 * float(hu), 2.0 * float(hv)


def _check_measurements(meas):
    out = {}
    for key in ("g_u", "g_v", "d"):
        vals = meas.get(key) if isinstance(meas, dict) else None
        if vals is None or len(vals) != geometry.NUM_FACES:
            raise BudgetError("measurements need %s: 6 numbers, one per face" % key)
        vals = [float(x) for x in vals]
        if any(not math.isfinite(x) or x < 0.0 for x in vals):
            raise BudgetError("measurements: %s must be finite and >= 0, not %r" % (key, vals))
        out[key] = vals
    return out


# -- the pilot's measurements -----------------------------------------------------------------
def measure(half, grids, W, load, load_depth=None):
    """Measure the pilot: half its box's half-extents, grids its six (Nu, Nv), W its views'
    size, load(m, i, j, n) the view's pixels (rows top to bottom, premultiplied linear RGB in
    the first three channels), load_depth(m, i, j, n) its ray distances (W x W, +inf where
    nothing was hit), or None for views without depth. Returns {"g_u", "g_v", "d": six
    numbers each, "g_u_from", "g_v_from": how each g was found, "aligned": whether g was
    measured through the depth}:

    - g_f,u: the mean absolute RGB difference between views (i, j, n) and (i + 1, j, n) of
      face f (same exit face n; over all n != f, all such pairs and pixels) divided by the
      distance of their sample points, L_f,u / Nu_f; g_f,v along v. With depth, what the
      depth-corrected modes (DBLI, EBLI: the player's with depth) leave: each view's surface
      points against what the other sees of them, the mean of both ways
      (aligned_difference); without, the same pixel of both (what BLI interpolates). An axis
      with one sample takes the other axis's value ("v" / "u"), a face with one sample on
      both the mean of the values measured on the other faces ("other faces").
    - d_f: how much detail the views toward face f have: the mean absolute difference of
      horizontally neighbouring pixels divided by the pixel pitch L_f,u / W, and the same
      vertically with L_f,v / W, averaged.
    """
    import numpy as np

    grids = [geometry.face_grid(grids, f) for f in range(geometry.NUM_FACES)]
    cache = {}

    def rgb(m, i, j, n):
        key = (m, i, j, n)
        if key not in cache:
            a = np.asarray(load(m, i, j, n), dtype=np.float64)
            if a.ndim != 3 or a.shape[0] != W or a.shape[1] != W or a.shape[2] < 3:
                raise BudgetError("pilot view m%d_i%d_j%d_n%d is %r, not %d x %d RGB"
                                  % (m, i, j, n, a.shape, W, W))
            cache[key] = np.nan_to_num(a[:, :, :3], nan=0.0, posinf=0.0, neginf=0.0)
        return cache[key]

    depths = {}

    def depth(m, i, j, n):
        key = (m, i, j, n)
        if key not in depths:
            z = np.asarray(load_depth(m, i, j, n), dtype=np.float64).reshape(-1)
            if z.size != W * W:
                raise BudgetError("pilot view m%d_i%d_j%d_n%d's depth has %d values, not %d"
                                  % (m, i, j, n, z.size, W * W))
            depths[key] = z.reshape(W, W)
        return depths[key]

    def seen(m, i, j):
        """What sample point (m, i, j) sees toward face n: (rgb, ray distance)."""
        return lambda n: (rgb(m, i, j, n), depth(m, i, j, n))

    g = [[None, None] for _ in range(geometry.NUM_FACES)]
    for f in range(geometry.NUM_FACES):
        nu, nv = grids[f]
        sides = face_sides(half, f)
        for a, count in ((0, nu), (1, nv)):
            if count < 2:
                continue
            total, k = 0.0, 0
            for n in range(geometry.NUM_FACES):
                if n == f:
                    continue
                for j in range(nv - (a == 1)):
                    for i in range(nu - (a == 0)):
                        i2, j2 = (i + 1, j) if a == 0 else (i, j + 1)
                        if load_depth is None:
                            diff = np.abs(rgb(f, i, j, n) - rgb(f, i2, j2, n))
                        else:
                            diff = 0.5 * (
                                aligned_difference(half, grids, W, (f, i, j, n), (f, i2, j2),
                                                   seen(f, i, j)(n), seen(f, i2, j2)) +
                                aligned_difference(half, grids, W, (f, i2, j2, n), (f, i, j),
                                                   seen(f, i2, j2)(n), seen(f, i, j)))
                        total += float(diff.sum())
                        k += diff.size
            g[f][a] = (total / k) / (sides[a] / count)
    measured = {f: [x for x in g[f] if x is not None] for f in range(geometry.NUM_FACES)}
    g_from = [["measured", "measured"] for _ in range(geometry.NUM_FACES)]
    out_g = [[0.0, 0.0] for _ in range(geometry.NUM_FACES)]
    for f in range(geometry.NUM_FACES):
        for a in (0, 1):
            if g[f][a] is not None:
                out_g[f][a] = g[f][a]
            elif g[f][1 - a] is not None:
                out_g[f][a] = g[f][1 - a]
                g_from[f][a] = "uv"[1 - a]
            else:
                others = [x for h in range(geometry.NUM_FACES) if h != f for x in measured[h]]
                out_g[f][a] = sum(others) / len(others) if others else 0.0
                g_from[f][a] = "other faces"
    d = []
    for f in range(geometry.NUM_FACES):
        lu, lv = face_sides(half, f)
        sx = sy = 0.0
        kx = ky = 0
        for m in range(geometry.NUM_FACES):
            if m == f:
                continue
            nu, nv = grids[m]
            for j in range(nv):
                for i in range(nu):
                    v = rgb(m, i, j, f)
                    dx = np.abs(v[:, 1:] - v[:, :-1])
                    dy = np.abs(v[1:, :] - v[:-1, :])
                    sx += float(dx.sum())
                    sy += float(dy.sum())
                    kx += dx.size
                    ky += dy.size
        rate_x = (sx / kx) / (lu / W) if kx else 0.0
        rate_y = (sy / ky) / (lv / W) if ky else 0.0
        d.append(0.5 * (rate_x + rate_y))
    return {"g_u": [x[0] for x in out_g], "g_v": [x[1] for x in out_g], "d": d,
            "g_u_from": [x[0] for x in g_from], "g_v_from": [x[1] for x in g_from],
            "aligned": load_depth is not None,
            "units": "radiance (linear RGB, premultiplied) per metre"}


def aligned_difference(half, grids, W, view_a, sample_b, a, load_b):
    """|RGB difference| (W x W x 3) of view_a's pixels (view_a: (m, i, j, n); a: its (rgb,
    ray distance) arrays) against what sample point sample_b ((m, i, j) of the same face)
    sees at the same surface points, as the depth-corrected modes reproject a tap: each
    pixel's point X (its ray at its depth) on the ray from sample_b, which leaves the box
    through some face n' (n or another); view (sample_b, n') (load_b(n'): its (rgb, ray
    distance)) is read there bilinearly where its nearest depth holds X (within 5 % of the
    distance and two pilot texels of the larger face, so that grazing surfaces still pass).
    Where view_a's pixel sees nothing, 0: what sample_b sees there is its own surface,
    measured from its side. Where X is hidden from sample_b, the same pixel of both views
    toward n: the modes fall back to the unaligned taps where depth does not help."""
    import numpy as np

    from .depth import NO_HIT, face_pixel_points

    m, n = view_a[0], view_a[3]
    rgb_a, z_a = a
    ea = np.array(geometry.sample_point_local(half, m, grids, view_a[1], view_a[2]))
    eb = np.array(geometry.sample_point_local(half, m, grids, sample_b[1], sample_b[2]))
    h = np.array(half, dtype=np.float64)
    ray = face_pixel_points(half, n, W) - ea
    ray /= np.linalg.norm(ray, axis=2, keepdims=True)
    hit = np.isfinite(z_a) & (z_a < NO_HIT)
    X = ea + np.where(hit, z_a, 0.0)[:, :, None] * ray
    to_x = X - eb
    dist = np.linalg.norm(to_x, axis=2)
    hit &= dist > 1e-9
    # where the ray from sample_b through X leaves the box: the slab method's exit
    with np.errstate(divide="ignore", invalid="ignore"):
        t_axes = (np.sign(to_x) * h - eb) / to_x
    t_axes = np.where(np.abs(to_x) > 1e-12, t_axes, np.inf)
    axis = np.argmin(t_axes, axis=2)
    t_exit = np.take_along_axis(t_axes, axis[:, :, None], axis=2)[:, :, 0]
    positive = np.take_along_axis(to_x, axis[:, :, None], axis=2)[:, :, 0] > 0
    exit_face = 2 * axis + np.where(positive, 0, 1)  # FACES: +X, -X, +Y, -Y, +Z, -Z
    Q = eb + np.where(np.isfinite(t_exit), t_exit, 0.0)[:, :, None] * to_x
    tol = 0.05 * dist + 2.0 * (2.0 * float(h.max()) / W)  # two texels of the larger face
    rgb_b_n = load_b(n)[0]
    out = np.abs(rgb_a - rgb_b_n)  # the fallback: the same pixel toward n
    for exit_n in range(geometry.NUM_FACES):
        where = hit & (exit_face == exit_n)
        if exit_n == m or not where.any():
            continue
        rgb_b, z_b = load_b(exit_n)
        U, V = np.array(geometry.face_u(exit_n)), np.array(geometry.face_v(exit_n))
        hu, hv = geometry.face_extent_uv(half, exit_n)
        centre = np.array(geometry.face_point_local(half, exit_n, 0.5, 0.5))
        x = np.clip((0.5 + (Q - centre) @ U / (2 * hu)) * W - 0.5, 0, W - 1)  # centres at
        y = np.clip((0.5 + (Q - centre) @ V / (2 * hv)) * W - 0.5, 0, W - 1)  # integers
        xn, yn = np.rint(x).astype(int), np.rint(y).astype(int)
        seen = where & (np.abs(z_b[yn, xn] - dist) <= tol)
        x0 = np.clip(np.floor(x).astype(int), 0, max(W - 2, 0))
        y0 = np.clip(np.floor(y).astype(int), 0, max(W - 2, 0))
        fx, fy = (x - x0)[:, :, None], (y - y0)[:, :, None]
        x1, y1 = np.minimum(x0 + 1, W - 1), np.minimum(y0 + 1, W - 1)
        at = ((1 - fy) * ((1 - fx) * rgb_b[y0, x0] + fx * rgb_b[y0, x1]) +
              fy * ((1 - fx) * rgb_b[y1, x0] + fx * rgb_b[y1, x1]))
        out = np.where(seen[:, :, None], np.abs(rgb_a - at), out)
    return np.where(hit[:, :, None], out, 0.0)


# -- the predicted error ----------------------------------------------------------------------
def angular_error(half, meas, grids):
    """E_a = sum over faces of A_f (g_f,u L_f,u / Nu_f + g_f,v L_f,v / Nv_f) / 2."""
    meas = _check_measurements(meas)
    e = 0.0
    for f in range(geometry.NUM_FACES):
        lu, lv = face_sides(half, f)
        nu, nv = geometry.face_grid(grids, f)
        e += lu * lv * (meas["g_u"][f] * lu / nu + meas["g_v"][f] * lv / nv) / 2.0
    return e


def spatial_error(half, meas, W):
    """E_s(W) = sum over faces of A_f d_f (L_f,u + L_f,v) / (2 W) / 2."""
    meas = _check_measurements(meas)
    e = 0.0
    for f in range(geometry.NUM_FACES):
        lu, lv = face_sides(half, f)
        e += lu * lv * meas["d"][f] * (lu + lv) / (2.0 * W) / 2.0
    return e


# -- the planner ------------------------------------------------------------------------------
def plan_grids(half, meas, budget, W):
    """The sample grids for views of W x W within budget bytes (None when 30 views of W x W do
    not fit): from 1 x 1 on every face, add one sample along the (face, axis) whose E_a
    decreases most per byte added (5 * the other axis's count * view_bytes(W)), as long as it
    fits and
    no count exceeds MAX_COUNT. Axes whose gain per byte is equal (to TIE) are added together
    or not at all, so faces that look alike get alike grids; an addition that does not fit
    is not tried again (its cost only grows), and the others are tried on."""
    meas = _check_measurements(meas)
    vb = view_bytes(W)
    nf = geometry.NUM_FACES
    counts = [[1, 1] for _ in range(nf)]
    views = EXITS * nf  # V = 5 * sum of Nu * Nv
    if views * vb > budget:
        return None
    sides = [face_sides(half, f) for f in range(nf)]
    # the gain of one more sample along axis a of face f is coef (1/n - 1/(n + 1)), its cost
    # EXITS * (the other axis's count) * vb bytes
    coef = [[sides[f][0] * sides[f][1] * meas[key][f] * sides[f][a] / 2.0
             for a, key in ((0, "g_u"), (1, "g_v"))] for f in range(nf)]

    def ratio(f, a):
        n = counts[f][a]
        if n >= MAX_COUNT:
            return None
        return coef[f][a] * (1.0 / n - 1.0 / (n + 1)) / (EXITS * counts[f][1 - a] * vb)

    ratios = [[ratio(f, a) for a in (0, 1)] for f in range(nf)]  # None: out of the running
    while True:
        best = max((r for rs in ratios for r in rs if r is not None), default=None)
        if best is None or not best > 0.0:
            break  # nothing left to add, or nothing left to gain
        floor = best * (1.0 - TIE)
        group = [(f, a) for f in range(nf) for a in (0, 1)
                 if ratios[f][a] is not None and ratios[f][a] >= floor]
        faces = {f for f, _ in group}
        new = {f: list(counts[f]) for f in faces}
        for f, a in group:
            new[f][a] += 1
        added = sum(new[f][0] * new[f][1] - counts[f][0] * counts[f][1] for f in faces)
        if (views + EXITS * added) * vb <= budget:
            views += EXITS * added
            for f in faces:
                counts[f] = new[f]
                ratios[f] = [ratio(f, a) if ratios[f][a] is not None else None
                             for a in (0, 1)]
        else:
            for f, a in group:
                ratios[f][a] = None
    return counts


def check_spatial(W):
    """--budget's --spatial W: a multiple of 8 (BC4 depth at W/2 is in blocks of 4 x 4)."""
    W = int(W)
    if W < W_CHOICES[0] or W % 8:
        raise BudgetError("--spatial %d with --budget: W must be a multiple of 8 (8, 16, 24, "
                          "...), as BC4 depth at W/2 is stored in blocks of 4 x 4" % W)
    return W


def plan(half, meas, budget, spatial=None):
    """The choice for a budget of `budget` bytes: for every W of W_CHOICES where 30 views of
    W x W fit, plan_grids; keep the W with the lowest E = E_a + E_s (ties: the larger W).
    spatial: this W only (capture --budget SIZE --spatial W), the grids still planned.

    Returns {"bytes", "spatial", "predicted_bytes", "choice": {"W", "face_samples",
    "angular_resolution", "views"}, "predicted_error": {"angular", "spatial", "total"},
    "candidates": [per W], "why"}. A budget below SMALLEST_BYTES, or one that 30 views of the
    given W do not fit, is a BudgetError naming it."""
    budget = int(budget)
    meas = _check_measurements(meas)
    half = tuple(float(h) for h in half)
    cands = []
    for W in W_CHOICES if spatial is None else (check_spatial(spatial),):
        grids = plan_grids(half, meas, budget, W)
        if grids is None:
            continue
        ea = angular_error(half, meas, grids)
        es = spatial_error(half, meas, W)
        cands.append({"W": W, "face_samples": grids, "views": view_count(grids),
                      "bytes": light_field_bytes(grids, W), "angular": ea, "spatial": es,
                      "total": ea + es})
    if not cands:
        check_budget(budget)
        raise BudgetError("--budget %s: 30 views of %d x %d, %s, do not fit it; give a smaller "
                          "--spatial or a larger budget"
                          % (format_size(budget), spatial, spatial,
                             format_size(30 * view_bytes(spatial))))
    best = cands[0]
    for c in cands[1:]:
        if c["total"] <= best["total"] * (1.0 + 1e-12):
            best = c  # lower, or equal: the larger W
    out = {
        "bytes": budget,
        "spatial": None if spatial is None else int(spatial),
        "predicted_bytes": best["bytes"],
        "choice": {"W": best["W"], "face_samples": [list(x) for x in best["face_samples"]],
                   "angular_resolution": max(max(x) for x in best["face_samples"]),
                   "views": best["views"]},
        "predicted_error": {"angular": best["angular"], "spatial": best["spatial"],
                            "total": best["total"]},
        "candidates": cands,
    }
    out["why"] = why(half, meas, out) if spatial is None else (
        "W = %d as --spatial gives it; the grids of the lowest predicted error that fit"
        % best["W"])
    return out


def _g_text(x):
    return "%.3g" % x


def why(half, meas, p):
    """One sentence: why this W (and not the next larger or smaller one)."""
    meas = _check_measurements(meas)
    cands = {c["W"]: c for c in p["candidates"]}
    best = cands[p["choice"]["W"]]
    W = best["W"]
    larger, smaller = cands.get(2 * W), cands.get(W // 2)
    parts = []
    if larger is not None:
        # the face whose angular error grows most at 2W
        def face_term(grids, f):
            lu, lv = face_sides(half, f)
            nu, nv = grids[f]
            return lu * lv * (meas["g_u"][f] * lu / nu + meas["g_v"][f] * lv / nv) / 2.0
        f = max(range(geometry.NUM_FACES),
                key=lambda h: face_term(larger["face_samples"], h)
                - face_term(best["face_samples"], h))
        fastest = max(range(geometry.NUM_FACES), key=lambda h: meas["g_u"][h] + meas["g_v"][h])
        parts.append("W = %d would leave too few samples on %s%s (predicted error %s against "
                     "%s)" % (2 * W, geometry.face_name(f),
                              ", whose views change fastest" if f == fastest else "",
                              _g_text(larger["total"]), _g_text(best["total"])))
    elif W == W_CHOICES[-1]:
        parts.append("the largest W there is")
    else:
        parts.append("30 views of %d x %d would not fit" % (2 * W, 2 * W))
    if smaller is not None:
        parts.append("W = %d would lose more detail than its extra samples gain (%s)"
                     % (W // 2, _g_text(smaller["total"])))
    elif W == W_CHOICES[0] and larger is None:
        return ("W = %d: the only size whose 30 views fit the budget, with the samples it "
                "leaves" % W)
    return "W = %d: %s" % (W, ", and ".join(parts))


def budget_record(p, meas, pilot_settings):
    """The manifest's "budget" member (docs/capture.md): the plan p, the measurements it
    came from and the pilot's settings."""
    m = dict(meas)
    m["faces"] = [geometry.face_name(f) for f in range(geometry.NUM_FACES)]
    return {
        "bytes": p["bytes"],
        "spatial": p.get("spatial"),
        "predicted_bytes": p["predicted_bytes"],
        "pilot": PILOT_DIR,
        "pilot_settings": pilot_settings,
        "measurements": m,
        "choice": p["choice"],
        "predicted_error": p["predicted_error"],
        "why": p["why"],
        "candidates": p["candidates"],
        "model": "bytes = V * 5 W^2 / 8, V = 5 * sum of Nu * Nv over the faces (cslf-pack's "
                 "default: bc1 + BC4 depth at W/2; empty views are not stored)",
        "not_counted": NOT_COUNTED,
    }


def table(rec):
    """The lines printed for a plan (rec: budget_record's dict)."""
    m = rec["measurements"]
    ch = rec["choice"]
    lines = ["budget %s; measured on the pilot (%s/: %d views of %d x %d, %d samples):"
             % (format_size(rec["bytes"]), rec["pilot"],
                view_count(rec["pilot_settings"]["face_samples"]),
                rec["pilot_settings"]["spatial"], rec["pilot_settings"]["spatial"],
                rec["pilot_settings"]["samples"]),
             "  face       g_u       g_v         d   samples   (g: change per metre between "
             "sample points%s; d: detail per metre; radiance/m)"
             % (", through the depth" if m.get("aligned") else "")]
    for f in range(geometry.NUM_FACES):
        nu, nv = ch["face_samples"][f]
        note = []
        for key, ax in (("g_u_from", "u"), ("g_v_from", "v")):
            src = (m.get(key) or ["measured"] * 6)[f]
            if src != "measured":
                note.append("g_%s from %s" % (ax, {"u": "g_u", "v": "g_v"}.get(src, src)))
        lines.append("  %-4s %9.4g %9.4g %9.4g   %3d x %-3d%s"
                     % (geometry.face_name(f), m["g_u"][f], m["g_v"][f], m["d"][f], nu, nv,
                        "  (%s)" % ", ".join(note) if note else ""))
    pe = rec["predicted_error"]
    lines.append("  W = %d, N = %d, %d views: predicted %s of the budget %s (%.1f %%); "
                 "predicted error: angular %.4g, spatial %.4g"
                 % (ch["W"], ch["angular_resolution"], ch["views"],
                    format_size(rec["predicted_bytes"]), format_size(rec["bytes"]),
                    100.0 * rec["predicted_bytes"] / rec["bytes"], pe["angular"], pe["spatial"]))
    lines.append("  why: %s" % rec["why"])
    lines.append("  not in the budget: %s" % rec["not_counted"])
    return lines
