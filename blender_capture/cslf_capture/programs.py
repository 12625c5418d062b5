"""The cslf programs the add-on runs after a capture: the packer and the player (no bpy).

Where they are: the add-on preference (a folder holding cslf-pack and cslf-play), else
$CSLF_BUILD/bin, else the build folder of the cslf checkout the add-on runs from (a link or
the tests), else PATH. Packing runs as a child process that the add-on polls, so Blender's
window stays live; the player is started and left running on its own.
"""

import os
import shutil
import subprocess

from .errors import CaptureError

PACK = "cslf-pack"
PLAY = "cslf-play"
PACKED_NAME = "light_field.cslf"  # the packed file, inside the capture folder
CODECS = ("bc1", "rgba8", "rgba16f")
DEPTHS = ("auto", "full", "half", "quarter", "none")


class ProgramError(CaptureError):
    pass


def _checkout_bin():
    here = os.path.dirname(os.path.realpath(__file__))
    return os.path.join(os.path.dirname(os.path.dirname(here)), "build", "bin")


def find(program, preference=""):
    """The path of program (cslf-pack, cslf-play), or ProgramError saying where it looked."""
    places = []
    if preference:
        places.append(os.path.abspath(os.path.expanduser(preference)))
    if os.environ.get("CSLF_BUILD"):
        places.append(os.path.join(os.environ["CSLF_BUILD"], "bin"))
    places.append(_checkout_bin())
    for d in places:
        p = os.path.join(d, program)
        if os.path.isfile(p) and os.access(p, os.X_OK):
            return p
    on_path = shutil.which(program)
    if on_path:
        return on_path
    raise ProgramError("cannot find %s (looked in %s and on PATH): build cslf (./cslf setup) "
                       "and set the add-on's preference 'cslf programs' to its build/bin folder"
                       % (program, ", ".join(places)))


def pack_command(pack, capture_dir, codec, depth):
    if codec not in CODECS:
        raise ProgramError("codec must be one of %s, not %r" % (", ".join(CODECS), codec))
    if depth not in DEPTHS:
        raise ProgramError("depth must be one of %s, not %r" % (", ".join(DEPTHS), depth))
    out = os.path.join(capture_dir, PACKED_NAME)
    return [pack, "pack", capture_dir, "-o", out, "--codec", codec, "--depth", depth], out


class Packing:
    """cslf-pack running in the background: poll() until it returns the file, or raises
    ProgramError with the packer's own message."""

    def __init__(self, command, out):
        self.command, self.out = command, out
        self.proc = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                     text=True)

    def poll(self):
        """None while it runs; the packed file's path when it is done."""
        if self.proc.poll() is None:
            return None
        text = self.proc.stdout.read()
        if self.proc.returncode != 0:
            lines = [x for x in text.strip().splitlines() if x.strip()]
            raise ProgramError("packing failed (exit %d): %s" % (
                self.proc.returncode, lines[-1] if lines else " ".join(self.command)))
        return self.out

    def wait(self):
        self.proc.wait()
        return self.poll()

    def cancel(self):
        if self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait()


def play(play_program, packed, views_json=None, extra=()):
    """Starts the player on packed (from views_json's first view when given) and returns the
    process; $CSLF_PLAY_ARGS adds arguments (the tests: --frames 2 --screenshot FILE)."""
    if not os.path.isfile(packed):
        raise ProgramError("no light-field file %s: pack the capture first" % packed)
    cmd = [play_program, packed]
    if views_json:
        cmd += ["--path", views_json]
    cmd += list(extra) + os.environ.get("CSLF_PLAY_ARGS", "").split()
    return subprocess.Popen(cmd)
