"""The capture's error type (no bpy): every failure the capture reports to its user.

The CLI prints its message after 'cslf capture: error:', the add-on in its report. Modules
with errors of their own kind (the manifest, the budget, the programs the add-on runs)
derive theirs from it.
"""


class CaptureError(Exception):
    pass


class DiskFullError(CaptureError):
    """A write failed on a full file system (the message names the folder and its free space)."""
