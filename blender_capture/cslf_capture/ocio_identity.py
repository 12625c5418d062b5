"""Which OpenColorIO config a capture's colour names come from, without OpenColorIO: the
config's own top-level name, description and profile version (read from its YAML text) and
the SHA-256 of its bytes. The player compares the hash with the config it loads
(docs/format.md, "Colour extension")."""

import hashlib
import re

_TOP_LEVEL = re.compile(r"^(name|description|ocio_profile_version):[ \t]*(.*?)[ \t]*$")


def _scalar(text):
    """A one-line YAML scalar: quotes removed; a block scalar ('|', '>') is left as ''."""
    if text[:1] in ('"', "'") and text[-1:] == text[:1]:
        return text[1:-1]
    return "" if text[:1] in ("|", ">") else text


def config_identity(path):
    """{name, description, profile_version, sha256} of the config at path; name and
    description are '' where the config has none (Blender's have no name)."""
    with open(path, "rb") as f:
        data = f.read()
    found = {}
    for line in data.decode("utf-8", errors="replace").splitlines():
        m = _TOP_LEVEL.match(line)
        if m and m.group(1) not in found:
            found[m.group(1)] = _scalar(m.group(2))
    return {"name": found.get("name", ""), "description": found.get("description", ""),
            "profile_version": found.get("ocio_profile_version", ""),
            "sha256": hashlib.sha256(data).hexdigest()}
