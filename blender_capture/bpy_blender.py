"""The `blender` command line, for Blender built as a Python module (the official `bpy` wheels).

The official builds on the Python package index are Blender as a module: `import bpy` in a
Python 3.11 interpreter, with no executable. cslf runs every Blender through the same command
line (capture, truth, the example builders and the tests), so this script accepts the part of
Blender's own command line that cslf uses and does what Blender would:

  python bpy_blender.py [-b] [--factory-startup] [FILE.blend] [--python-exit-code N]
                        [--python SCRIPT | --python-expr EXPR]... [-- ARGS...]
  python bpy_blender.py --version
  python bpy_blender.py -b --command extension ARGS...

Arguments are handled in order, as Blender does: a .blend is opened when it is reached, a
script runs as __main__ with sys.argv holding the whole command line (so `--` and what follows
reach it, as in Blender). `./cslf setup --blender 4.5` puts a `blender` shell wrapper around
this script into the module's virtual environment.
"""

import os
import runpy
import sys
import traceback


def fail(message):
    print("bpy_blender: error: %s" % message, file=sys.stderr)
    sys.exit(2)


def run_script(action, exit_code):
    """Runs one --python file or --python-expr text; on an exception, exits with exit_code
    (Blender's --python-exit-code; 0, Blender's default, carries on)."""
    kind, text = action
    try:
        if kind == "file":
            runpy.run_path(text, run_name="__main__")
        else:
            exec(compile(text, "<string>", "exec"), {"__name__": "__main__"})
    except SystemExit:
        raise
    except BaseException:  # noqa: BLE001 - as Blender: report, then the exit code decides
        traceback.print_exc()
        if exit_code:
            sys.exit(exit_code)


def run_command(args):
    """--command NAME ARGS: the command-line commands of Blender's own add-ons (only
    `extension`, from the bundled extensions add-on, is needed here)."""
    if not args:
        fail("--command needs a command name")
    name, rest = args[0], args[1:]
    if name != "extension":
        fail("--command %s: only the 'extension' command is available in the bpy module" % name)
    import bl_pkg  # Blender's bundled extensions add-on (scripts/addons_core)
    sys.exit(bl_pkg.cli_extension(rest) or 0)


def main(argv):
    # Blender puts no script's folder on sys.path; this one's would shadow the add-ons Blender
    # enables (the checkout's cslf_capture over the one in the add-on folder)
    here = os.path.dirname(os.path.abspath(__file__))
    sys.path[:] = [p for p in sys.path if os.path.abspath(p or os.curdir) != here]
    import bpy

    own = argv[:argv.index("--")] if "--" in argv else argv
    if "--version" in own:
        print("Blender %s (bpy module)" % bpy.app.version_string)
        print("\tbuild hash: %s" % bpy.app.build_hash.decode())
        return 0
    exit_code = 0
    k = 0
    while k < len(argv):
        a = argv[k]
        k += 1
        if a == "--":
            break
        if a in ("-b", "--background", "-noaudio"):
            continue
        if a == "--factory-startup":
            bpy.ops.wm.read_factory_settings(use_empty=False)
        elif a == "--python-exit-code":
            if k >= len(argv):
                fail("--python-exit-code needs a number")
            exit_code = int(argv[k])
            k += 1
        elif a in ("--python", "-P", "--python-expr"):
            if k >= len(argv):
                fail("%s needs an argument" % a)
            run_script(("expr" if a == "--python-expr" else "file", argv[k]), exit_code)
            k += 1
        elif a == "--command":
            run_command(argv[k:argv.index("--", k)] if "--" in argv[k:] else argv[k:])
        elif a.endswith(".blend"):
            if not os.path.isfile(a):
                fail("cannot open '%s': no such file" % a)
            bpy.ops.wm.open_mainfile(filepath=os.path.abspath(a))
        else:
            fail("unknown or unsupported argument '%s' (Blender as a Python module takes -b, "
                 "--factory-startup, FILE.blend, --python-exit-code, --python, --python-expr, "
                 "--command extension, --version and --)" % a)
    return 0


if __name__ == "__main__":
    # the script's own path first, then Blender's arguments, exactly as Blender's sys.argv
    sys.exit(main(sys.argv[1:]))
