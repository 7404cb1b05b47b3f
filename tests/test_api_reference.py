"""The API reference page documents every public name of ``hypoid_mbs`` (a name added to
``hm.__all__`` without its entry would be missing from the docs site without a warning)."""

from __future__ import annotations

import re
from pathlib import Path

import hypoid_mbs as hm

API = Path(__file__).resolve().parents[1] / "docs" / "reference" / "api.rst"


def _entries() -> list[tuple[str, str]]:
    """(module, name) of every autofunction / autoclass directive."""
    text = API.read_text(encoding="utf-8")
    return [tuple(m.group(1).rsplit(".", 1))
            for m in re.finditer(r"^\.\. auto(?:function|class):: (\S+)", text, re.M)]


def test_every_public_name_is_in_the_api_reference():
    assert sorted(set(hm.__all__) - {name for _, name in _entries()}) == []


def test_each_entry_names_the_object_the_package_exports():
    """The documented path is where the public name comes from (not a stale module)."""
    entries = _entries()
    assert len(entries) > 30
    for module, name in entries:
        if name in hm.__all__:
            assert getattr(hm, name).__module__ == module, name
