"""Planar depth to ray distance, per pixel (no bpy).

Cycles' Depth pass is the distance along the camera's view axis; a view file stores the
distance along each pixel's ray from the sample point (docs/capture.md), a truth render the
distance from the eye. The factor between them is per pixel: geometry.ray_distance_factor is
its definition for one pixel, ray_factor_grid the same for a whole view at once.
"""

import numpy as np

from . import geometry

NO_HIT = 1e9  # Cycles writes 1e10 as depth where no sample of a pixel hit anything


def face_pixel_points(half, n, W):
    """W x W x 3 box-local points of face n that the pixels of any view toward n look at
    (geometry.pixel_st: pixel (x, y) at s = (x + 0.5) / W, t = (y + 0.5) / W, rows as the
    views store them)."""
    U = np.array(geometry.face_u(n))
    V = np.array(geometry.face_v(n))
    hu, hv = geometry.face_extent_uv(half, n)
    c = np.array(geometry.face_point_local(half, n, 0.5, 0.5))
    s = (np.arange(W) + 0.5) / W
    return (c[None, None, :] + U[None, None, :] * ((2 * s - 1) * hu)[None, :, None]
            + V[None, None, :] * ((2 * s - 1) * hv)[:, None, None])


def ray_factor_grid(box, samples, m, i, j, n, W):
    """Per pixel (rows top to bottom) ratio ray distance / planar depth for view (m,i,j,n);
    samples: the face sample grids (geometry.face_grid)."""
    half = box["half_extents"]
    e = np.array(geometry.sample_point_local(half, m, samples, i, j))
    d = geometry.plane_distance_local(half, e, n)
    return np.linalg.norm(face_pixel_points(half, n, W) - e, axis=2) / d


def truth_factor_grid(view):
    """Per pixel ratio ray distance / planar depth of a truth camera view (docs/conventions.md,
    "Cameras"), its lens shift included."""
    eye, axes, th, w, h = geometry.truth_camera(view)
    sx, sy = geometry.view_shift(view)
    x = (2 * (np.arange(w) + 0.5) / w - 1 + sx) * th * w / h
    y = (1 - 2 * (np.arange(h) + 0.5) / h + sy) * th
    return np.sqrt(1.0 + x[None, :] ** 2 + y[:, None] ** 2)


def to_ray_depth(planar, factor):
    """Ray distances (float32) from Cycles' planar depth; +inf where nothing was hit."""
    z = planar.astype(np.float64) * factor
    z[(planar >= NO_HIT) | ~np.isfinite(planar) | (planar < 0)] = np.inf
    return z.astype(np.float32)
