"""An XML document from outside (a ``modelDescription.xml``, an SSD, SSV or SSM file), checked before any
parser sees it: bounded in size, UTF-8 (as FMI and SSP require), and without a document type declaration.

No ``<!DOCTYPE``, so no entity: an external entity (``<!ENTITY x SYSTEM "file:///etc/passwd">``) can
neither read a file nor fetch a URL, and an internal one cannot expand a kilobyte into gigabytes (the
"billion laughs"). Neither FMI nor SSP files have a use for a DTD; whichever parser reads the document
afterwards (ElementTree, lxml through FMPy) then sees only elements, attributes and text.

The encoding is checked so that the search for ``<!DOCTYPE`` sees the bytes the parser reads: no UTF-16
or UTF-32 byte order mark or layout, and an XML declaration's ``encoding`` of UTF-8 (or its subset
US-ASCII) only.
"""

from __future__ import annotations

import os
import re
import stat
from xml.etree import ElementTree as ET

from .limits import Budget, size
from .shown import one_line, shown

__all__ = ["XmlError", "check", "read", "parse"]


class XmlError(ValueError):
    """A document refused before or while it is parsed; the message says why in one line (the caller names
    the file)."""


_DECLARATION = re.compile(rb"\A(?:\xef\xbb\xbf)?\s*<\?xml[^>]*?\sencoding\s*=\s*[\"']([^\"']*)[\"']")
_DTD = re.compile(rb"<!\s*(DOCTYPE|ENTITY)", re.IGNORECASE)
_ENCODINGS = {"utf-8", "utf8", "us-ascii", "ascii"}
_WIDE = (b"\xff\xfe", b"\xfe\xff", b"\x00\x00\xfe\xff", b"<\x00", b"\x00<")


def _too_large(n: int, limit: int) -> XmlError:
    return XmlError(f"it is {size(n)}, more than the {size(limit)} an XML document may have "
                    f"({Budget.how_to_raise('xml')})")


def check(data: bytes, limit: int) -> None:
    """Raise :class:`XmlError` unless ``data`` is at most ``limit`` bytes, UTF-8 and free of a DTD."""
    if len(data) > limit:
        raise _too_large(len(data), limit)
    if data.startswith(_WIDE):
        raise XmlError("it is not UTF-8 (it starts as UTF-16 or UTF-32), as FMI and SSP require")
    declared = _DECLARATION.match(data)
    if declared and declared.group(1).decode("ascii", "replace").strip().lower() not in _ENCODINGS:
        raise XmlError(f"its encoding is {shown(declared.group(1).decode('ascii', 'replace'))}, not UTF-8, "
                       "as FMI and SSP require")
    dtd = _DTD.search(data)
    if dtd:
        raise XmlError(f"it has a document type declaration ({dtd.group(0).decode('ascii', 'replace')}...), which "
                       "could declare entities that read files or expand without bound: refused")


def read(path, limit: int) -> bytes:
    """The bytes of the regular file ``path`` (not a symbolic link, not a FIFO), checked by :func:`check`;
    ``FileNotFoundError`` if there is none, :class:`XmlError` otherwise."""
    flags = os.O_RDONLY | getattr(os, "O_NOFOLLOW", 0) | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_BINARY", 0)
    try:
        fd = os.open(path, flags)
    except FileNotFoundError:
        raise
    except OSError as exc:
        raise XmlError(f"it cannot be opened ({'a symbolic link' if os.path.islink(path) else exc.strerror})") \
            from None
    with os.fdopen(fd, "rb") as f:
        st = os.fstat(f.fileno())
        if not stat.S_ISREG(st.st_mode):
            raise XmlError("it is not a regular file")
        if st.st_size > limit:
            raise _too_large(st.st_size, limit)
        data = f.read(limit + 1)
    check(data, limit)
    return data


def parse(data: bytes, limit: int) -> ET.Element:
    """The root element of ``data``, checked by :func:`check` and parsed by ElementTree; :class:`XmlError`
    with the parser's message if it is not well-formed."""
    check(data, limit)
    try:
        return ET.fromstring(data)
    except ET.ParseError as exc:
        raise XmlError(f"malformed XML: {one_line(exc)}") from None
