"""The add-on package as Blender's extension command builds it: cslf_capture/ with a copy
of lib/limits.json (limits.py reads it beside itself when no checkout is around it).

  python3 blender_capture/extension_source.py DIR   ->  DIR/cslf_capture/
"""

import os
import shutil
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
PACKAGE = os.path.join(HERE, "cslf_capture")
LIMITS = os.path.join(HERE, os.pardir, "lib", "limits.json")


def stage(dest_dir):
    """Copy the package and limits.json into dest_dir/cslf_capture; returns that folder."""
    dest = os.path.join(dest_dir, "cslf_capture")
    shutil.rmtree(dest, ignore_errors=True)
    shutil.copytree(PACKAGE, dest, ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
    shutil.copy(LIMITS, os.path.join(dest, "limits.json"))
    return dest


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: extension_source.py DIR")
    print(stage(sys.argv[1]))
