"""Capture manifest: planned views, sharding, atomic write, resume checks, merge.

Pure Python (no bpy). Format: docs/capture.md.
"""

import copy
import glob
import hashlib
import json
import os
import shutil

from . import geometry, integrity, limits
from .errors import CaptureError

FORMAT = "cslf-capture"
VERSION = 1
MANIFEST = "manifest.json"
ENVIRONMENT = "environment.exr"
ENVIRONMENT_MODES = ("auto", "always", "never")
# --denoise: none, OpenImageDenoise with albedo and normal passes, or the scene's own setting
DENOISE_MODES = ("off", "oidn", "auto", "scene")


class ManifestError(CaptureError):
    pass


def view_name(m, i, j, n):
    return "m%d_i%d_j%d_n%d" % (m, i, j, n)


def view_file(name):
    return "views/%s.exr" % name


VIEW_ORDER = ("index = base(pair) + j*Nu_m + i, base(pair) = the sum of Nu_m' * Nv_m' over the "
              "pairs (m', n') before pair, pair = 5*m + (n < m ? n : n - 1)")


def view_index(samples, m, i, j, n):
    """Global index of view (m, i, j, n): base(pair) + j Nu_m + i (geometry.global_view_index;
    pair N^2 + j N + i on a uniform grid). samples: the face_samples (or an int N)."""
    return geometry.global_view_index(samples, m, i, j, n)


def all_views(samples, pairs=None):
    """Every view of a capture with these sample grids (samples: the six faces' (Nu, Nv), or
    an int N for N x N on every face), in view_index order: pair, then j, then i; or only those
    of the face pairs listed in pairs (their index stays view_index)."""
    out = []
    for p in range(geometry.NUM_PAIRS):
        if pairs is not None and p not in pairs:
            continue
        m, n = geometry.pair_faces(p)
        nu, nv = geometry.face_grid(samples, m)
        for j in range(nv):
            for i in range(nu):
                name = view_name(m, i, j, n)
                out.append({
                    "index": view_index(samples, m, i, j, n), "name": name, "m": m, "i": i,
                    "j": j, "n": n, "pair": p, "file": view_file(name),
                })
    return out


def face_samples_info(samples):
    """The manifest's "face_samples": six [Nu, Nv] in face order."""
    out = [list(geometry.face_grid(samples, f)) for f in range(geometry.NUM_FACES)]
    if any(nu < 1 or nv < 1 for nu, nv in out):
        raise ManifestError("every face's sample grid must be at least 1 x 1, not %r" % (out,))
    return out


def face_samples_of(man):
    """A manifest's face_samples (N x N on every face in manifests older than the member)."""
    fs = man.get("face_samples")
    if fs is None:
        return face_samples_info(int(man["angular_resolution"]))
    return fs


def _parse_face(text, whole):
    names = [geometry.face_name(f) for f in range(6)]
    t = text.strip().upper()
    if t in names:
        return names.index(t)
    if t.isdigit() and int(t) < 6:
        return int(t)
    raise ManifestError("bad --pairs %r: %r is not a face (+X, -X, +Y, -Y, +Z, -Z or 0..5)"
                        % (whole, text))


def parse_pairs(text):
    """--pairs 'M:N,M:N,...' (faces by name, e.g. -Y:+Y, or index, e.g. 3:2) -> the sorted
    ordered pair indices."""
    pairs = set()
    for item in text.split(","):
        if item.count(":") != 1:
            raise ManifestError("bad --pairs %r: %r is not M:N (e.g. -Y:+Y or 3:2)" % (text, item))
        m, n = (_parse_face(f, text) for f in item.split(":"))
        if m == n:
            raise ManifestError("bad --pairs %r: %r pairs a face with itself" % (text, item))
        p = geometry.pair_index(m, n)
        if p in pairs:
            raise ManifestError("bad --pairs %r: %r is listed twice" % (text, item))
        pairs.add(p)
    return sorted(pairs)


def parse_shard(text):
    """'K/M' (1-based K) -> (K, M)."""
    try:
        k, m = text.split("/")
        k, m = int(k), int(m)
    except Exception:
        raise ManifestError("bad --shard %r: expected K/M, e.g. 2/8" % (text,))
    if not (m >= 1 and 1 <= k <= m):
        raise ManifestError("bad --shard %r: need 1 <= K <= M" % (text,))
    return k, m


def shard_views(views, k, m):
    """The views of shard k of m: view index % m == k - 1 (disjoint, covering)."""
    return [v for v in views if v["index"] % m == k - 1]


def manifest_name(shard):
    if shard is None:
        return MANIFEST
    return "manifest_shard%dof%d.json" % (shard["k"], shard["m"])


def sha256_file(path, bufsize=1 << 20):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        while True:
            b = f.read(bufsize)
            if not b:
                break
            h.update(b)
    return h.hexdigest()


def image_info(W, depth_type):
    if depth_type not in ("half", "float"):
        raise ManifestError("depth type must be half or float")
    return {
        "width": W, "height": W,
        "channels": ["R", "G", "B", "A", "Z"],
        "pixel_types": {"R": "half", "G": "half", "B": "half", "A": "half", "Z": depth_type},
        "compression": "zip",
        "line_order": "increasing_y",
        "row_order": "row 0 is the top row: t = 0.5 / W; column 0: s = 0.5 / W",
        "color": "premultiplied scene-linear Rec.709 RGBA, A = coverage",
        "depth": "Z = distance along the ray from the sample point to the first surface; "
                 "+inf where nothing was hit",
    }


def environment_info(width):
    """The manifest's "environment" member for an environment map of width W (height W/2),
    or None (not captured) for width None."""
    if width is None:
        return None
    width = limits.check_environment_width(width, "the environment map's width")
    return {"file": ENVIRONMENT, "width": width, "height": width // 2}


def wants_environment(mode, world_colour):
    """Whether a capture renders the environment map: --environment auto renders it only when
    the world is not one uniform colour (world_colour None), always/never as they say."""
    if mode not in ENVIRONMENT_MODES:
        raise ManifestError("--environment must be one of %s, not %r"
                            % (", ".join(ENVIRONMENT_MODES), mode))
    return mode == "always" or (mode == "auto" and world_colour is None)


def renders_environment(man):
    """Whether the capture described by man renders environment.exr itself: a capture with an
    environment map renders it in its whole (unsharded) run or in shard 1 of M."""
    return man.get("environment") is not None and (man.get("shard") or {}).get("k", 1) == 1


def faces_table():
    return [{"index": f, "name": geometry.face_name(f), "normal": list(geometry.face_normal(f)),
             "u": list(geometry.face_u(f)), "v": list(geometry.face_v(f))} for f in range(6)]


def new_manifest(box, N, W, depth_type, render_info, scene_info, shard, pairs=None,
                 world_colour=None, environment=None, face_samples=None, budget=None):
    """pairs: the ordered face pairs to capture (None: all 30); world_colour: linear RGB of
    the scene's world when it is uniform, else None; environment: the width of the
    equirectangular environment map to render (None: none); face_samples: the six faces'
    (Nu, Nv) (None: N x N on every face), N the largest count; budget: the plan of
    capture --budget (budget.budget_record) that chose face_samples and W, or None."""
    pairs = list(range(geometry.NUM_PAIRS)) if pairs is None else sorted(pairs)
    fs = face_samples_info(N if face_samples is None else face_samples)
    if max(max(s) for s in fs) != N:
        raise ManifestError("the largest face sample count must be N = %d, not %d"
                            % (N, max(max(s) for s in fs)))
    views = all_views(fs, pairs)
    total = len(views)
    if shard is not None:
        views = shard_views(views, shard["k"], shard["m"])
    for v in views:
        v["done"] = False
    return {
        "format": FORMAT,
        "version": VERSION,
        "complete": False,
        "box": {"center": list(box["center"]), "half_extents": list(box["half_extents"]),
                "mode": box["mode"], "margin": box["margin"], "object": box.get("object")},
        "angular_resolution": N,
        "face_samples": fs,
        "spatial_resolution": W,
        "faces": faces_table(),
        "pair_numbering": "pair = 5*m + (n < m ? n : n - 1)",
        "pairs": [{"pair": p, "m": geometry.pair_faces(p)[0], "n": geometry.pair_faces(p)[1]}
                  for p in range(geometry.NUM_PAIRS)],
        "view_order": VIEW_ORDER,
        "captured_pairs": pairs,
        "world_colour": None if world_colour is None else [float(c) for c in world_colour],
        "environment": environment_info(environment),
        "budget": None if budget is None else copy.deepcopy(budget),
        "image": image_info(W, depth_type),
        "render": render_info,
        "scene": scene_info,
        "shard": None if shard is None else {"k": shard["k"], "m": shard["m"],
                                             "rule": "index % m == k - 1"},
        "total_views": total,
        "views": views,
        "timing": {},
    }


# Keys that must agree for two manifests to describe the same capture.
_SETTINGS_KEYS = ("format", "version", "box", "angular_resolution", "face_samples",
                  "spatial_resolution", "image", "render", "scene", "total_views",
                  "captured_pairs", "environment", "budget")


def captured_pairs(man):
    """The pairs a manifest captures (all 30 in manifests older than captured_pairs)."""
    p = man.get("captured_pairs")
    return list(range(geometry.NUM_PAIRS)) if p is None else p


def settings_of(man):
    s = {k: man.get(k) for k in _SETTINGS_KEYS}
    s = copy.deepcopy(s)
    s["captured_pairs"] = captured_pairs(man)
    if man.get("angular_resolution") is not None:
        s["face_samples"] = face_samples_of(man)
    # --budget: the budget is the setting (the plan follows from it and the pilot; its
    # grids and W are compared as face_samples and spatial_resolution)
    if isinstance(s.get("budget"), dict):
        s["budget"] = {"bytes": s["budget"].get("bytes"), "spatial": s["budget"].get("spatial")}
    # which camera rendered the views (render.camera_path: the tiled custom camera or one
    # perspective render per view) is not a setting: both give the same rays
    if isinstance(s.get("render"), dict):
        s["render"].pop("camera_path", None)
        # where the build keeps its colour config differs between machines; the build (a
        # setting) fixes the config, and captures older than these fields resume
        cm = s["render"].get("colour_management")
        if isinstance(cm, dict):
            for k in ("ocio_config", "ocio_config_sha256", "ocio_config_name",
                      "ocio_config_description", "ocio_profile_version", "blender_version",
                      "blender_build", "baked_view"):
                cm.pop(k, None)
    # the scene's file name may differ between machines; its hash may not
    if isinstance(s.get("scene"), dict):
        s["scene"] = {"sha256": s["scene"].get("sha256")}
    return s


def blender_build(version, build_hash):
    """The Blender build a capture is made with, as the manifest records it."""
    return "%s (build %s)" % (version, build_hash)


def _build_of(man):
    r = man.get("render") or {}
    return r.get("blender_build") or r.get("cycles_version") or r.get("blender_version")


def settings_diff(a, b):
    """Human-readable list of the settings in which manifests a and b differ; another Blender
    build comes first, said as such (builds render differently: a farm pins one)."""
    sa, sb = settings_of(a), settings_of(b)
    out = []
    if _build_of(a) != _build_of(b):
        out.append("it was made with Blender %s, this is Blender %s: resuming or merging across "
                   "Blender builds is refused, since they render differently (a render farm "
                   "must run one build on every node)" % (_build_of(a), _build_of(b)))
        for s in (sa, sb):
            for k in ("blender_version", "blender_build", "cycles_version"):
                (s.get("render") or {}).pop(k, None)

    def walk(x, y, path):
        if isinstance(x, dict) and isinstance(y, dict):
            for k in sorted(set(x) | set(y)):
                walk(x.get(k), y.get(k), path + "." + k if path else k)
        elif x != y:
            out.append("%s: %r != %r" % (path, x, y))
    walk(sa, sb, "")
    return out


def write_atomic(path, man):
    """Write JSON man to path by a temporary name and a rename: a failure (a full disk) leaves
    the previous file as it was and no temporary, and says which folder and its free space."""
    tmp = "%s.tmp.%d" % (path, os.getpid())
    try:
        with open(tmp, "w") as f:
            json.dump(man, f, indent=1, sort_keys=False)
            f.write("\n")
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except OSError as e:
        integrity.remove_quietly(tmp)
        if integrity.is_disk_full(e, path):
            raise ManifestError(integrity.disk_full_message(
                os.path.dirname(os.path.abspath(path)), os.path.basename(path))) from e
        raise


def read(path):
    with open(path) as f:
        man = json.load(f)
    if man.get("format") != FORMAT:
        raise ManifestError("%s is not a cslf-capture manifest" % path)
    if man.get("version") != VERSION:
        raise ManifestError("%s: unsupported manifest version %r" % (path, man.get("version")))
    check_limits(man, path)
    return man


def check_limits(man, path):
    """N, W and the environment map's width within the limits the packer reads (limits.py)."""
    if man.get("angular_resolution") is not None:
        limits.check_angular(man["angular_resolution"], "%s: angular_resolution" % path)
    if man.get("spatial_resolution") is not None:
        limits.check_spatial(man["spatial_resolution"], "%s: spatial_resolution" % path)
    env = man.get("environment")
    if isinstance(env, dict) and env.get("width") is not None:
        limits.check_environment_width(env["width"], "%s: environment.width" % path)


def mark_done_from_files(man, outdir):
    """Set each view's done flag from the existence of its EXR (rendered to a temporary name
    and renamed, so an existing file is complete). Returns the number done."""
    n = 0
    for v in man["views"]:
        v["done"] = os.path.exists(os.path.join(outdir, v["file"]))
        n += v["done"]
    return n


def find_manifests(d):
    paths = sorted(glob.glob(os.path.join(d, "manifest_shard*of*.json")))
    if os.path.exists(os.path.join(d, MANIFEST)):
        paths.append(os.path.join(d, MANIFEST))
    return paths


def merge(indirs, outdir, move=False, log=print):
    """Merge shard captures (or a capture split over several directories) into outdir."""
    parts = []
    for d in indirs:
        ps = find_manifests(d)
        if not ps:
            raise ManifestError("no capture manifest in %s" % d)
        for p in ps:
            parts.append((d, p, read(p)))
    ref = parts[0][2]
    for d, p, man in parts[1:]:
        diff = settings_diff(ref, man)
        if diff:
            raise ManifestError("%s does not match %s: %s" % (p, parts[0][1], "; ".join(diff)))
    planned = all_views(face_samples_of(ref), captured_pairs(ref))
    # every view is read back (checksum against its record, size, channels, finite values;
    # docs/capture.md, "Damaged views"); the first good copy of each is merged
    cands = {}
    for d, p, man in parts:
        for v in man["views"]:
            src = os.path.join(d, v["file"])
            if os.path.exists(src):
                cands.setdefault(v["name"], []).append((d, p, man, v))
    width = int(ref["spatial_resolution"])
    channels = integrity.expected_channels(ref)
    have, damaged = {}, []
    for v in planned:
        for d, p, man, sv in cands.get(v["name"], []):
            problem, rec = integrity.read_back(sv, os.path.join(d, sv["file"]), width, channels)
            if problem is None:
                have[v["name"]] = (d, sv, rec)
                break
            damaged.append((os.path.join(d, sv["file"]), problem, man.get("shard")))
    missing = [v["name"] for v in planned if v["name"] not in have]
    if missing:
        shards = sorted({(m["shard"] or {}).get("k", 0) for _, _, m in parts})
        bad = [x for x in damaged if os.path.basename(x[0])[:-4] in set(missing)]
        msg = "%d of %d views missing (e.g. %s); shards seen: %s" % (
            len(missing), len(planned), ", ".join(missing[:5]), shards)
        if bad:
            sh = sorted({"%d/%d" % (s["k"], s["m"]) for _, _, s in bad if s})
            msg += ("; %d of them damaged (e.g. %s: %s): run the capture command of %s again "
                    "with --verify (it re-renders only the damaged views), then merge again"
                    % (len(bad), bad[0][0], bad[0][1],
                       "shard(s) " + ", ".join(sh) if sh else "the capture"))
        raise ManifestError(msg)
    for path, problem, _ in damaged:
        log("cslf capture: merge: %s: damaged (%s); another copy of the view is merged"
            % (path, problem))
    env_src = _environment_source(ref, parts)  # before anything is moved: a failure loses nothing
    baked_src = _baked_view_source(parts[0][0], ref)
    os.makedirs(os.path.join(outdir, "views"), exist_ok=True)
    out = copy.deepcopy(ref)
    out["shard"] = None
    out["merged_from"] = [{"dir": os.path.abspath(d), "manifest": os.path.basename(p),
                           "shard": m.get("shard")} for d, p, m in parts]
    timing = {"render_wall_s": 0.0, "cycles_render_s": 0.0, "views_rendered": 0}
    for _, _, m in parts:
        t = m.get("timing") or {}
        for k in timing:
            timing[k] += t.get(k, 0) or 0
    out["timing"] = timing
    views = []
    for v in planned:
        d, sv, rec = have[v["name"]]
        src = os.path.join(d, v["file"])
        dst = os.path.join(outdir, v["file"])
        if os.path.abspath(src) != os.path.abspath(dst):
            tmp = os.path.join(os.path.dirname(dst), ".%s.tmp%d.exr"
                               % (os.path.basename(dst)[:-4], os.getpid()))
            try:
                if move:
                    shutil.move(src, tmp)
                else:
                    shutil.copyfile(src, tmp)
                got = integrity.file_record(tmp)
                if got != rec:
                    raise ManifestError("%s: the copy of %s is %d bytes with CRC-32 %08x, the "
                                        "view was %d bytes with %08x: the copy failed"
                                        % (dst, src, got[0], got[1], rec[0], rec[1]))
                os.replace(tmp, dst)
            except (OSError, ManifestError) as e:
                if move and os.path.exists(tmp) and not os.path.exists(src):
                    os.replace(tmp, src)  # put it back: a failed merge loses nothing
                integrity.remove_quietly(tmp)
                if isinstance(e, OSError) and integrity.is_disk_full(e, dst):
                    raise ManifestError(integrity.disk_full_message(outdir, dst)) from e
                raise
        nv = dict(v)
        nv["done"] = True
        integrity.set_record(nv, rec)
        for k in ("render_s", "cycles_render_s"):
            if k in sv:
                nv[k] = sv[k]
        views.append(nv)
    out["views"] = views
    env = _merge_environment(env_src, outdir, move)
    _merge_baked_view(baked_src, outdir)
    out["complete"] = True
    write_atomic(os.path.join(outdir, MANIFEST), out)
    log("cslf capture: merged %d views%s from %d manifest(s) into %s"
        % (len(views), " and %s" % ENVIRONMENT if env else "", len(parts), outdir))
    return out


def _environment_source(ref, parts):
    """The environment.exr to merge when the capture has one: from the directory of the part
    that rendered it (shard 1, or a whole capture), else from any part's directory; None when
    the capture has none. Raises when it should have one and none is there."""
    if ref.get("environment") is None:
        return None
    dirs = [d for d, _, m in parts if renders_environment(m)] + [d for d, _, _ in parts]
    srcs = [os.path.join(d, ENVIRONMENT) for d in dirs
            if os.path.exists(os.path.join(d, ENVIRONMENT))]
    if not srcs:
        raise ManifestError("the capture has an environment map but no %s is in %s (shard 1 "
                            "of M renders it: run or resume that shard)"
                            % (ENVIRONMENT, ", ".join(sorted({d for d, _, _ in parts}))))
    return srcs[0]


def _merge_environment(src, outdir, move):
    """Copy (move) the environment map src into outdir; returns whether there is one."""
    if src is None:
        return False
    dst = os.path.join(outdir, ENVIRONMENT)
    if os.path.abspath(src) != os.path.abspath(dst):
        tmp = os.path.join(outdir, ".%s.tmp" % ENVIRONMENT)
        if move:
            shutil.move(src, tmp)
        else:
            shutil.copyfile(src, tmp)
        os.replace(tmp, dst)
    return True


def _baked_view_source(src_dir, ref):
    """The baked view table (baked_view.py) to merge when the capture has one: the first
    part's (every shard bakes the same view of the same config); None when it has none. Raises
    when it should be there and is not."""
    baked = ((ref.get("render") or {}).get("colour_management") or {}).get("baked_view")
    if not baked:
        return None
    src = os.path.join(src_dir, baked["file"])
    if not os.path.exists(src):
        raise ManifestError("%s: the baked view table is missing (run or resume that capture)"
                            % src)
    return src


def _merge_baked_view(src, outdir):
    """Copy the baked view table src (None: none) into outdir."""
    if src is None:
        return
    dst = os.path.join(outdir, os.path.basename(src))
    if os.path.abspath(src) != os.path.abspath(dst):
        tmp = dst + ".tmp"
        shutil.copyfile(src, tmp)
        os.replace(tmp, dst)
