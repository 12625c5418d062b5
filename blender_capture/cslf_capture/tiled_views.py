"""The tiled capture path: many views in one Cycles render, through an OSL custom camera.

Cycles has OSL custom cameras since Blender 4.5 (camera type 'CUSTOM'): a shader maps the
raster position of every camera sample to a ray's origin and direction. The shader below lays
K views of one face pair (m, n) side by side in one image, a strip of K tiles of W x W with a
guard gap of G pixels between neighbours, so one render (one scene sync, one session) holds
what the per-view path renders with K renders. Each tile's rays are those of the per-view
camera: the ray of tile k at raster position (x, y) goes from view k's sample point e on face
m through face n's point at s = (x - k (W + G)) / W, t = 1 - y / W (y counted from the
image's bottom, Cycles' raster convention; so row r from the top has t = (r + 0.5) / W). This
is the per-view camera's linear map from raster position to face n, continued beyond the tile
where the pixel filter's samples stray outside it; the gap (split in two halves, one
continuing each neighbour) keeps every sample of a tile's W x W pixels on its own view (see
guard_pixels).

Depth: for custom cameras Cycles' Depth pass is the distance from the camera object's
position, not from the ray's origin (kernel camera_z_depth), so it only tells hits from
misses (1e10 where sample 0 missed, as with the perspective camera); the ray distance
comes from the Position pass, the first hit of the pixel's sample 0 (the same sample the
Depth pass uses): Z = |P - e|.

This file is the bpy-free part (the shader, batching, parameters, splitting a render into
views); tiled_camera.py is the camera object in Blender.
"""

import math

import numpy as np

from . import exr, geometry
from .depth import NO_HIT

NAME = "cslf_tiled_camera"
MAX_IMAGE_WIDTH = 8192  # pixels of one render's strip (Blender allows 65536)

# The OSL shader: one render = `count` views of the face pair (m, n), tile k the view with
# the linear sample index L = first + k * stride of face m's grid (i = L % nu, j = L / nu).
# Vectors are box-local; the camera object sits at the box centre with no rotation, and
# Cycles' camera space is Blender's with z negated (blender_camera_matrix), hence the -z.
SHADER = r"""
shader cslf_tiles(
    vector e00 = 0,        /* sample point (0, 0) of face m's grid */
    vector step_i = 0,     /* from sample (i, j) to (i + 1, j) */
    vector step_j = 0,     /* from sample (i, j) to (i, j + 1) */
    int grid_u = 1,        /* Nu of face m */
    int first = 0,         /* linear sample index j * Nu + i of tile 0 */
    int stride = 1,        /* ... and the step from tile to tile */
    int count = 1,         /* tiles in the strip */
    vector corner = 0,     /* face n at s = 0, t = 0 */
    vector axis_s = 0,     /* face n from s = 0 to s = 1 */
    vector axis_t = 0,     /* face n from t = 0 to t = 1 */
    int tile = 1,          /* W */
    int gap = 0,           /* G */
    output point position = 0,
    output vector direction = 0,
    output color throughput = 1)
{
    point r = camera_shader_raster_position();
    float pitch = tile + gap;
    float x = r[0] * (count * pitch - gap);
    int k = (int)floor((x + 0.5 * gap) / pitch);
    k = clamp(k, 0, count - 1);
    float s = (x - k * pitch) / tile;
    float t = 1.0 - r[1];
    int lin = first + k * stride;
    int i = lin % grid_u;
    int j = lin / grid_u;
    vector e = e00 + i * step_i + j * step_j;
    vector d = normalize(corner + s * axis_s + t * axis_t - e);
    position = point(e[0], e[1], -e[2]);
    direction = vector(d[0], d[1], -d[2]);
}
"""

INT_PARAMS = ("grid_u", "first", "stride", "count", "tile", "gap")
VECTOR_PARAMS = ("e00", "step_i", "step_j", "corner", "axis_s", "axis_t")


# -- pure parts ------------------------------------------------------------------------------
def filter_reach(filter_type, width):
    """How far (pixels) Cycles' pixel filter moves a sample from its pixel's centre: the
    importance table spans +-width/2 of the scaled width (Blackman-Harris x 2, Gaussian x 3;
    scene/film.cpp filter_table)."""
    scale = {"BOX": 1.0, "GAUSSIAN": 3.0, "BLACKMAN_HARRIS": 2.0}.get(str(filter_type), 3.0)
    return 0.5 * scale * float(width)


DENOISE_GAP = 16  # px between tiles of a denoised render (see guard_pixels)


def guard_pixels(filter_type, width, denoised=False):
    """Gap G between neighbouring tiles so that no sample of a tile's W x W pixels lands in
    the half gap of its neighbour: the last pixel's centre (W - 0.5) plus the reach J must stay
    below the gap's middle (W + G / 2): G >= 2 J - 1 (0 for a box filter of 1 px or less).
    A denoised render needs more: the denoiser reads a neighbourhood of every pixel, so each
    tile keeps DENOISE_GAP px of its own frustum's continuation around it (8 px each side)
    before its neighbour's begins; the test measures what is left of the mixing."""
    reach = filter_reach(filter_type, width)
    gap = max(0, int(math.ceil(2.0 * reach - 1.0 - 1e-9)))
    return max(gap, DENOISE_GAP) if denoised else gap


def linear_index(grids, v):
    """j * Nu_m + i of view v (a manifest view: m, i, j, n)."""
    nu, _ = geometry.face_grid(grids, v["m"])
    return v["j"] * nu + v["i"]


def views_in_batches(views, grids, W, gap, max_width=MAX_IMAGE_WIDTH):
    """Split views (listing order) into batches one render each: views of one face pair whose
    linear sample indices step by the same stride (1 in a whole capture, M in a shard of M),
    at most as many as fit max_width pixels. Yields lists of views."""
    most = max(1, (max_width + gap) // (W + gap))
    batch = []
    stride = None
    for v in views:
        if batch:
            last = batch[-1]
            step = linear_index(grids, v) - linear_index(grids, last)
            same = (v["m"], v["n"]) == (last["m"], last["n"]) and step > 0 and \
                (stride is None or step == stride) and len(batch) < most
            if same:
                stride = step
                batch.append(v)
                continue
            yield batch
        batch = [v]
        stride = None
    if batch:
        yield batch


def batch_params(box, grids, W, gap, views):
    """The shader's parameters for one batch (views_in_batches) and the image size."""
    m, n = views[0]["m"], views[0]["n"]
    half = box["half_extents"]
    nu, nv = geometry.face_grid(grids, m)
    hu_m, hv_m = geometry.face_extent_uv(half, m)
    hu_n, hv_n = geometry.face_extent_uv(half, n)
    first = linear_index(grids, views[0])
    stride = linear_index(grids, views[1]) - first if len(views) > 1 else 1
    for k, v in enumerate(views):
        if (v["m"], v["n"]) != (m, n) or linear_index(grids, v) != first + k * stride:
            raise ValueError("views %s are not one face pair's arithmetic run"
                             % [x["name"] for x in views])
    p = {
        "e00": geometry.sample_point_local(half, m, grids, 0, 0),
        "step_i": geometry.scale(geometry.face_u(m), 2.0 * hu_m / nu),
        "step_j": geometry.scale(geometry.face_v(m), 2.0 * hv_m / nv),
        "grid_u": nu, "first": first, "stride": stride, "count": len(views),
        "corner": geometry.face_point_local(half, n, 0.0, 0.0),
        "axis_s": geometry.scale(geometry.face_u(n), 2.0 * hu_n),
        "axis_t": geometry.scale(geometry.face_v(n), 2.0 * hv_n),
        "tile": W, "gap": gap,
    }
    return p, (len(views) * (W + gap) - gap, W)


def split_tiles(rgba, hit_depth, position, box, grids, W, gap, views):
    """Cut one batch's image (rows top to bottom) into its views: [(rgba W x W x 4, ray
    depth W x W float32, +inf where nothing was hit)]. position: the Position pass (world),
    hit_depth: the Depth pass (for custom cameras only a hit / miss flag)."""
    out = []
    half = box["half_extents"]
    c = np.asarray(box["center"], dtype=np.float64)
    for k, v in enumerate(views):
        x0 = k * (W + gap)
        tile = rgba[:, x0:x0 + W, :]
        z = hit_depth[:, x0:x0 + W]
        p = position[:, x0:x0 + W, :].astype(np.float64)
        e = c + np.asarray(geometry.sample_point_local(half, v["m"], grids, v["i"], v["j"]))
        d = np.linalg.norm(p - e[None, None, :], axis=2)
        d[(z >= NO_HIT) | ~np.isfinite(z) | (z <= 0)] = np.inf
        out.append((np.ascontiguousarray(tile), d.astype(np.float32)))
    return out


def read_blender_exr(path):
    """(rgba H x W x 4, Depth pass H x W, Position pass H x W x 3, metadata) of the batch's
    multilayer EXR written by Blender (float32, rows top to bottom)."""
    p, meta = exr.read_passes(path, {"Combined": "RGBA", "Depth": "Z", "Position": "XYZ"})
    return p["Combined"], p["Depth"], p["Position"], meta
