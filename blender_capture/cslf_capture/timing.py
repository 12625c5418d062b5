"""Times as the capture reads and prints them (no bpy)."""

import math


def parse_blender_time(text):
    """Blender's 'MM:SS.cc' / 'HH:MM:SS.cc' time strings -> seconds (None if unknown)."""
    try:
        parts = [float(p) for p in str(text).split(":")]
    except ValueError:
        return None
    t = 0.0
    for p in parts:
        t = t * 60.0 + p
    return t


def format_eta(seconds):
    """'1h02m', '3m05s', '12s', or '?' when unknown."""
    if seconds is None or not math.isfinite(seconds):
        return "?"
    s = int(round(seconds))
    if s >= 3600:
        return "%dh%02dm" % (s // 3600, (s % 3600) // 60)
    if s >= 60:
        return "%dm%02ds" % (s // 60, s % 60)
    return "%ds" % s
