"""Hypothesis strategies of hostile archives for the fuzz tests: zip entries whose names, sizes, methods,
CRCs and modes lie (:func:`entries`), and XML documents with attributes set to hostile values
(:func:`mutated_xml`); :func:`check_outcome` holds what every reader must do with them."""

from __future__ import annotations

import gc
import stat
import zipfile
import zlib
from xml.etree import ElementTree as ET

from hypothesis import strategies as st

from tests.hostile_archives import Raw, deflated, replace, stored, tree

__all__ = ["entries", "mutated_xml", "check_outcome", "HOSTILE_VALUES"]

_PARTS = ["a", "..", ".", "", "binaries", "linux64", "x86_64-linux", "resources", "modelDescription.xml",
          "SystemStructure.ssd", "C:", "\\", "a\\..\\..", "\x00", "x" * 300, "résumé", "A", "CON", " ", "~",
          "MODELDESCRIPTION.XML"]
_PRINTABLE = st.characters(blacklist_categories=("Cs", "Cc"))
#: attribute values that have broken readers: not numbers, not finite, huge, tiny, negative, paths, markup
HOSTILE_VALUES = ["", " ", "abc", "1e999", "-1e999", "1e300", "1e-300", "-1", "0", "-0", "NaN", "INF", "-INF", "+INF",
                  "9" * 40, "1_0", "0x10", "true", "false", "1 2 3", "../../../x", "/etc/passwd", "file:///etc/passwd",
                  "http://example.com/x", "resources/../../x.fmu", "é", "a" * 5000, "&amp;", "<", "2147483648",
                  "-2147483649", "18446744073709551616", "1.5", "3", "1000000000", "CoSimulation", "input",
                  "output", "parameter", "local", "independent", "constant", "fixed", "continuous", "discrete",
                  "exact", "approx", "calculated", "structured", "flat", "2.0", "3.0", "1.0"]


@st.composite
def _name(draw, real: list[str]):
    kind = draw(st.integers(0, 3))
    if kind == 0 and real:
        return draw(st.sampled_from(real))  # a name the archive has already: a duplicate
    if kind == 1:
        return "/".join(draw(st.lists(st.sampled_from(_PARTS), min_size=1, max_size=5)))
    if kind == 2:
        return ("/" if draw(st.booleans()) else "") + draw(st.text(min_size=1, max_size=40))
    return draw(st.sampled_from(real + ["resources/x.bin", "documentation/index.html"])) if real else "x"


@st.composite
def entries(draw, real: list[str], nested: bytes | None = None, max_size: int = 8):
    """A list of hostile :class:`Raw` entries; ``real``: names the archive holds (duplicated at times);
    ``nested``: a zip to put inside now and then (an FMU in an SSP)."""
    out = []
    for _ in range(draw(st.integers(0, max_size))):
        name = draw(_name(real))
        if nested is not None and draw(st.integers(0, 4)) == 0:
            content = nested
        else:
            content = draw(st.binary(max_size=300))
        e = deflated(name, content) if draw(st.booleans()) else stored(name, content)
        lie = draw(st.integers(0, 9))
        if lie == 1:
            e = replace(e, size=max(0, e.size + draw(st.integers(-50, 50))))
        elif lie == 2:
            e = replace(e, size=draw(st.sampled_from([1 << 31, (1 << 32) + 5, 3 << 30, 10 ** 12])))
        elif lie == 3:
            e = replace(e, crc=e.crc ^ draw(st.integers(1, 0xFFFFFFFF)))
        elif lie == 4:
            e = replace(e, method=draw(st.sampled_from([1, 9, 12, 14, 99])))
        elif lie == 5:
            e = replace(e, flags=e.flags | 0x1)
        elif lie == 6:
            e = replace(e, mode=stat.S_IFLNK | 0o777)
        elif lie == 7:
            e = replace(e, local_name=e.name + "x")
        elif lie == 8:
            e = replace(e, csize=draw(st.integers(0, 1 << 20)))
        out.append(e)
    return out


@st.composite
def mutated_xml(draw, xml: bytes, attributes: list[str], max_changes: int = 6) -> bytes:
    """``xml`` with some attributes of some elements set to :data:`HOSTILE_VALUES` (or removed), named
    from ``attributes`` (the ones readers look at) or the element's own."""
    root = ET.fromstring(xml)
    elements = list(root.iter())
    for _ in range(draw(st.integers(1, max_changes))):
        el = draw(st.sampled_from(elements))
        names = sorted(set(attributes) | set(el.attrib))
        name = draw(st.sampled_from(sorted(el.attrib)) if el.attrib and draw(st.booleans()) else st.sampled_from(names))
        if draw(st.integers(0, 5)) == 0 and name in el.attrib:
            del el.attrib[name]
        else:
            el.set(name, draw(st.sampled_from(HOSTILE_VALUES) | st.text(_PRINTABLE, max_size=20)))
    try:
        return ET.tostring(root, encoding="utf-8", xml_declaration=True)
    except ValueError:  # a value ElementTree cannot write
        return xml


def check_outcome(run, allowed: tuple, root, tmp, close=None) -> str:
    """Run ``run()`` (which returns what it made, to be dropped; ``close(made)`` first if given): it either
    works or raises one of ``allowed`` in one line; afterwards nothing under ``root`` but what was there
    before, and the temporary folder ``tmp`` empty. Returns "ok" or the error's class name."""
    before = tree(root)
    outcome = "ok"
    try:
        made = run()
        if close is not None:
            close(made)
        del made  # what was made goes when no longer used (at once, unless it sits in a reference cycle)
        if any(tmp.iterdir()):
            gc.collect()
    except allowed as exc:  # (what failed removed what it made before raising)
        text = str(exc)
        assert text and "\n" not in text and len(text) < 3000, repr(text)
        outcome = type(exc).__name__
    assert tree(root) == before, sorted(tree(root) ^ before)
    assert list(tmp.iterdir()) == [], list(tmp.iterdir())
    return outcome


def zip_bytes(entries_: list[Raw]) -> bytes:
    """(For building nested archives) the bytes of a zip of ``entries_`` written by zipfile."""
    import io

    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w") as z:
        for e in entries_:
            data = e.payload if e.method == zipfile.ZIP_STORED else zlib.decompress(e.payload, -15)
            z.writestr(e.name, data)
    return buf.getvalue()
