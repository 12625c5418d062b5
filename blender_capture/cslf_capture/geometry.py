"""Box, faces, sample grids and view cameras of the cube surface light field.

Pure Python (no bpy, no numpy): the Python mirror of lib/include/cslf/box.h,
sample_grid.h and camera.h. Everything follows docs/conventions.md.

Vectors are 3-tuples of floats. "Box-local" means relative to the box centre.
"""

import math
import numbers

# Face table, in the order of docs/conventions.md.
# (name, axis index of the normal, sign of the normal, U axis, V axis)
FACES = (
    ("+X", 0, +1, (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)),
    ("-X", 0, -1, (0.0, -1.0, 0.0), (0.0, 0.0, 1.0)),
    ("+Y", 1, +1, (-1.0, 0.0, 0.0), (0.0, 0.0, 1.0)),
    ("-Y", 1, -1, (1.0, 0.0, 0.0), (0.0, 0.0, 1.0)),
    ("+Z", 2, +1, (1.0, 0.0, 0.0), (0.0, 1.0, 0.0)),
    ("-Z", 2, -1, (1.0, 0.0, 0.0), (0.0, -1.0, 0.0)),
)
NUM_FACES = 6
NUM_PAIRS = 30


def add(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def scale(a, s):
    return (a[0] * s, a[1] * s, a[2] * s)


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def norm(a):
    return math.sqrt(dot(a, a))


def normalize(a):
    n = norm(a)
    return (a[0] / n, a[1] / n, a[2] / n)


def face_name(f):
    return FACES[f][0]


def face_normal(f):
    _, k, s, _, _ = FACES[f]
    n = [0.0, 0.0, 0.0]
    n[k] = float(s)
    return tuple(n)


def face_u(f):
    return FACES[f][3]


def face_v(f):
    return FACES[f][4]


def axis_of(vec):
    """Index of the coordinate axis a signed unit axis vector lies along."""
    for k in range(3):
        if vec[k] != 0.0:
            return k
    raise ValueError("zero vector")


def face_extent_uv(half, f):
    """(h_U, h_V): half-extents of face f along its u and v axes."""
    return half[axis_of(face_u(f))], half[axis_of(face_v(f))]


def pair_index(m, n):
    """Ordered face pair number: 5 m + (n < m ? n : n - 1)."""
    if not (0 <= m < 6 and 0 <= n < 6) or m == n:
        raise ValueError("bad face pair (%r, %r)" % (m, n))
    return 5 * m + (n if n < m else n - 1)


def pair_faces(p):
    """Inverse of pair_index: (m, n)."""
    if not 0 <= p < NUM_PAIRS:
        raise ValueError("bad pair index %r" % (p,))
    m, r = divmod(p, 5)
    n = r if r < m else r + 1
    return m, n


def pair_views(samples, pair):
    """Views of face pair `pair`: the Nu_m x Nv_m sample points of its face m."""
    nu, nv = face_grid(samples, pair_faces(pair)[0])
    return nu * nv


def pair_view_base(samples, pair):
    """Global view index of the first view of `pair`: the views of the pairs before it."""
    return sum(pair_views(samples, p) for p in range(pair))


def view_count(samples, pairs=None):
    """Views of a capture of these pairs (None: all 30)."""
    return sum(pair_views(samples, p) for p in (range(NUM_PAIRS) if pairs is None else pairs))


def global_view_index(samples, m, i, j, n):
    """Global view index of view (m, i, j, n): base(pair) + j Nu_m + i, pair N^2 + j N + i on
    a uniform N x N grid (docs/conventions.md, Sample grids)."""
    nu, nv = face_grid(samples, m)
    if not (0 <= i < nu and 0 <= j < nv):
        raise ValueError("sample (%r, %r) is not in face %d's %d x %d grid" % (i, j, m, nu, nv))
    return pair_view_base(samples, pair_index(m, n)) + j * nu + i


def face_point_local(half, f, u, v):
    """Box-local point of face f at (u, v) in [0,1]^2."""
    _, k, s, U, V = FACES[f]
    hu, hv = face_extent_uv(half, f)
    p = [0.0, 0.0, 0.0]
    p[k] = s * half[k]
    p = add(tuple(p), add(scale(U, (2.0 * u - 1.0) * hu), scale(V, (2.0 * v - 1.0) * hv)))
    # set the face coordinate exactly (adding +-0 terms keeps it, but be explicit)
    p = list(p)
    p[k] = s * half[k]
    return tuple(p)


def face_uv_local(half, f, q):
    """(u, v) of a box-local point q (on or projected onto face f)."""
    U, V = face_u(f), face_v(f)
    hu, hv = face_extent_uv(half, f)
    return 0.5 + dot(q, U) / (2.0 * hu), 0.5 + dot(q, V) / (2.0 * hv)


FACE_SAMPLES_MODES = ("uniform", "proportional")


def default_face_samples_mode(box_mode):
    """--face-samples' default: proportional for a tight box, uniform for a cube."""
    return "proportional" if box_mode == "tight" else "uniform"


def face_samples(half, N, mode="uniform"):
    """The sample grid (Nu, Nv) of each face, in face order (docs/conventions.md, Sample grids).

    'uniform': N x N on every face. 'proportional': Nu = max(1, floor(N * L_u / L_max + 0.5)),
    Nv likewise, with L_u, L_v the face's side lengths along its u and v axes (2 h) and L_max
    the box's longest side (2 max(h)): N is the count along the box's longest side.
    """
    N = int(N)
    if N < 1:
        raise ValueError("N must be >= 1")
    if mode == "uniform":
        return [(N, N) for _ in range(NUM_FACES)]
    if mode != "proportional":
        raise ValueError("face samples must be one of %s, not %r"
                         % (", ".join(FACE_SAMPLES_MODES), mode))
    side = tuple(2.0 * float(h) for h in half)
    longest = max(side)

    def count(axis):
        return max(1, int(math.floor(float(N) * side[axis] / longest + 0.5)))
    return [(count(axis_of(face_u(f))), count(axis_of(face_v(f)))) for f in range(NUM_FACES)]


def face_grid(samples, f):
    """(Nu, Nv) of face f. samples: an int N (N x N on every face), one (Nu, Nv) pair (the
    grid of the face in question), or the six faces' pairs (a manifest's face_samples)."""
    if isinstance(samples, numbers.Integral):
        return int(samples), int(samples)
    if len(samples) == NUM_FACES:
        samples = samples[f]
    if len(samples) != 2:
        raise ValueError("bad sample grid %r" % (samples,))
    return int(samples[0]), int(samples[1])


def grids_text(samples):
    """'+X 4x2, -X 4x2, ...' of the six faces' grids."""
    return ", ".join("%s %dx%d" % ((face_name(f),) + face_grid(samples, f))
                     for f in range(NUM_FACES))


def sample_uv(grid, i, j):
    """(u, v) of sample (i, j) of a face's grid (an int N or (Nu, Nv)): its cell centre."""
    nu, nv = (int(grid), int(grid)) if isinstance(grid, numbers.Integral) else grid
    if not (0 <= i < nu and 0 <= j < nv):
        raise ValueError("sample (%r, %r) is not in a %d x %d grid" % (i, j, nu, nv))
    return (i + 0.5) / nu, (j + 0.5) / nv


def sample_point_local(half, m, samples, i, j):
    """Box-local sample point (i, j) of face m's Nu x Nv grid, exactly on the face plane.
    samples: as in face_grid."""
    u, v = sample_uv(face_grid(samples, m), i, j)
    return face_point_local(half, m, u, v)


def sample_point(box, m, samples, i, j):
    return add(box["center"], sample_point_local(box["half_extents"], m, samples, i, j))


def pixel_st(W, x, y):
    """(s, t) of pixel (x, y) of a W x W view: x column from the left, y row from the top."""
    return (x + 0.5) / W, (y + 0.5) / W


def plane_distance_local(half, e, n):
    """Distance from box-local point e to face n's plane, measured along n's outward normal."""
    _, k, s, _, _ = FACES[n]
    return half[k] - s * e[k]


def view_camera(box, samples, m, i, j, n):
    """Off-axis perspective camera of view (m, i, j, n); samples as in face_grid.

    Returns a dict:
      location        world position of the sample point (the pinhole)
      axes            (X, Y, Z) camera axes in world space: X = U_n (right), Y = -V_n (up),
                      Z = -normal_n (Blender cameras look along -Z)
      distance        distance d from the pinhole to face n's plane
      frame           (x0, x1, y0, y1): face n's extent on the plane z = -d in camera
                      coordinates (x right, y up); the view frustum covers exactly this
      sensor_fit      'HORIZONTAL' or 'VERTICAL' (the larger face dimension)
      lens, sensor    focal length and sensor size in mm (for the fitted dimension)
      shift_x, shift_y  Blender lens shift, in units of the fitted dimension's extent
      pixel_aspect    (ax, ay) Blender pixel aspect, >= 1 each, for non-square faces
    """
    if m == n:
        raise ValueError("view needs two different faces")
    half = box["half_extents"]
    e = sample_point_local(half, m, samples, i, j)
    U, V = face_u(n), face_v(n)
    Nn = face_normal(n)
    hu, hv = face_extent_uv(half, n)
    d = plane_distance_local(half, e, n)
    if not d > 0.0:
        raise ValueError("sample point on the image plane")
    # camera coordinates of face n's centre (box-local c_n = Nn * h_k; dot(c_n, U) = 0)
    cx = -dot(e, U)
    cy = dot(e, V)
    frame = (cx - hu, cx + hu, cy - hv, cy + hv)
    lens = 50.0
    if hu >= hv:
        fit, big = "HORIZONTAL", hu
        aspect = (hu / hv, 1.0)
    else:
        fit, big = "VERTICAL", hv
        aspect = (1.0, hv / hu)
    sensor = lens * (2.0 * big) / d
    shift_x = cx / (2.0 * big)
    shift_y = cy / (2.0 * big)
    return {
        "location": add(box["center"], e),
        "axes": (U, scale(V, -1.0), scale(Nn, -1.0)),
        "distance": d,
        "frame": frame,
        "sensor_fit": fit,
        "lens": lens,
        "sensor": sensor,
        "shift_x": shift_x,
        "shift_y": shift_y,
        "pixel_aspect": aspect,
    }


def view_pixel_target(box, n, W, x, y):
    """World point on face n that pixel (x, y) of any view toward face n looks at."""
    s, t = pixel_st(W, x, y)
    return add(box["center"], face_point_local(box["half_extents"], n, s, t))


def project_to_view(box, samples, m, i, j, n, W, p):
    """Project world point p into view (m, i, j, n) (samples as in face_grid).

    Returns (x, y, dist): continuous pixel coordinates (pixel (x, y)'s centre is at x + 0.5,
    y + 0.5; the image spans [0, W]^2) and the distance from the pinhole, or None when p is
    not in front of the camera.
    """
    half = box["half_extents"]
    e = sample_point_local(half, m, samples, i, j)
    q = sub(p, box["center"])
    dvec = sub(q, e)
    Nn = face_normal(n)
    along = dot(dvec, Nn)
    if along <= 0.0:
        return None
    d = plane_distance_local(half, e, n)
    hit = add(e, scale(dvec, d / along))  # on face n's plane
    s, t = face_uv_local(half, n, hit)
    return s * W, t * W, norm(dvec)


def ray_distance_factor(box, samples, m, i, j, n, W, x, y):
    """Ratio (ray distance) / (planar depth along face n's normal) for pixel (x, y)."""
    half = box["half_extents"]
    e = sample_point_local(half, m, samples, i, j)
    s, t = pixel_st(W, x, y)
    p = face_point_local(half, n, s, t)
    d = plane_distance_local(half, e, n)
    return norm(sub(p, e)) / d


def fit_box(bmin, bmax, mode="cube", margin_frac=0.01):
    """Capture box around the bounds [bmin, bmax].

    mode 'cube': a cube centred on the bounds' centre whose half-extent is half the largest
    extent; 'tight': the bounds themselves. Then a margin of margin_frac times the largest
    extent (at least 1e-6 of it, and an absolute minimum for degenerate bounds) is added on every
    side, so no geometry touches a face.
    """
    if mode not in ("cube", "tight"):
        raise ValueError("box mode must be 'cube' or 'tight'")
    center = tuple(0.5 * (bmin[k] + bmax[k]) for k in range(3))
    ext = tuple(bmax[k] - bmin[k] for k in range(3))
    if any(not math.isfinite(v) or v < 0.0 for v in ext):
        raise ValueError("bad bounds")
    big = max(ext)
    if big <= 0.0:
        big = 1e-3  # a single point: give it a small box
    margin = margin_frac * big
    if mode == "cube":
        half = (0.5 * big + margin,) * 3
    else:
        # a flat axis gets at least the margin so every half-extent is strictly positive
        half = tuple(0.5 * ext[k] + margin for k in range(3))
    return {"center": center, "half_extents": half, "margin": margin, "mode": mode}


# One object makes the box this many times as large as the others need: warn (capture).
DOMINANT_FACTOR = 4.0


def dominating_object(per_object):
    """The object that alone makes the bounds more than DOMINANT_FACTOR times as large (largest
    extent) as all the others together need, as (name, others_min, others_max), or None:
    a ground plane or a sky dome under a small subject, which a box fitted to everything
    spends its samples on. per_object: {name: (min, max)}."""
    if len(per_object) < 2:
        return None

    def union(items):
        lo = [min(b[0][k] for b in items) for k in range(3)]
        hi = [max(b[1][k] for b in items) for k in range(3)]
        return lo, hi

    def extent(lo, hi):
        return max(hi[k] - lo[k] for k in range(3))

    lo, hi = union(list(per_object.values()))
    whole = extent(lo, hi)
    found = []
    # only an object that reaches the bounds on some side can be the one
    for name in sorted(per_object):
        a, b = per_object[name]
        if not any(a[k] == lo[k] or b[k] == hi[k] for k in range(3)):
            continue
        olo, ohi = union([v for k, v in per_object.items() if k != name])
        if DOMINANT_FACTOR * extent(olo, ohi) < whole:
            found.append((name, tuple(olo), tuple(ohi)))
    # two small objects far apart both qualify: the scene is spread out, no one object is it
    return found[0] if len(found) == 1 else None


def truth_camera(view):
    """Camera of a ground-truth view (docs/conventions.md, Cameras).

    Returns (eye, (r, up', -f), tan_half_vertical_fov, width, height).
    """
    eye = tuple(float(c) for c in view["eye"])
    target = tuple(float(c) for c in view["target"])
    up = tuple(float(c) for c in view.get("up", (0.0, 0.0, 1.0)))
    f = normalize(sub(target, eye))
    r = normalize(cross(f, up))
    u2 = cross(r, f)
    th = math.tan(math.radians(float(view["fov_deg"])) / 2.0)
    return eye, (r, u2, scale(f, -1.0)), th, int(view["width"]), int(view["height"])


def view_shift(view):
    """A view's lens shift (sx, sy) in half images (docs/conventions.md, "Lens shift")."""
    s = view.get("shift") or (0.0, 0.0)
    return float(s[0]), float(s[1])


def truth_pixel_dir(view, x, y):
    eye, (r, u2, mf), th, w, h = truth_camera(view)
    f = scale(mf, -1.0)
    sx, sy = view_shift(view)
    a = (2.0 * (x + 0.5) / w - 1.0 + sx) * th * w / h
    b = (1.0 - 2.0 * (y + 0.5) / h + sy) * th
    return add(f, add(scale(r, a), scale(u2, b)))
