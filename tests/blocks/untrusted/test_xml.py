"""blocks.untrusted.xml: a document refused before any parser sees it when it is too large, not UTF-8, or
has a document type declaration (no entity can read a file or expand); a malformed one in one line."""

import os
import time

import pytest

from blocks.untrusted.xml import XmlError, check, parse, read

OK = b'<?xml version="1.0" encoding="UTF-8"?>\n<a b="1"/>'


def test_a_plain_document_passes():
    assert parse(OK, 1000).get("b") == "1"
    assert parse(b"\xef\xbb\xbf<a/>", 100).tag == "a"
    assert parse(b"<?xml version='1.0' encoding='us-ascii'?><a/>", 100).tag == "a"


@pytest.mark.parametrize("data, why", [
    (b'<!DOCTYPE a [<!ENTITY x SYSTEM "file:///etc/passwd">]><a>&x;</a>', "document type declaration"),
    (b'<?xml version="1.0"?><!doctype a><a/>', "document type declaration"),
    (b'<a><!ENTITY x "y"></a>', "document type declaration"),
    ("<a/>".encode("utf-16"), "not UTF-8"), (b"<\x00a\x00/\x00>\x00", "not UTF-8"),
    (b'<?xml version="1.0" encoding="ISO-8859-1"?><a/>', "its encoding is 'ISO-8859-1', not UTF-8"),
    (b'<?xml version="1.0" encoding="UTF-7"?><a/>', "not UTF-8"),
    (b"<a>" + b" " * 2000 + b"</a>", "more than the 1000 B an XML document may have")])
def test_what_could_make_a_parser_read_or_expand_is_refused(data, why):
    with pytest.raises(XmlError, match=why) as err:
        parse(data, 1000)
    assert "\n" not in str(err.value)


def test_billion_laughs_is_refused_at_once():
    lol = b'<!DOCTYPE l [<!ENTITY a "aaaaaaaaaa">' + b"".join(
        b'<!ENTITY %c "%s">' % (98 + i, (b"&%c;" % (97 + i)) * 10) for i in range(9)) + b"]><l>&j;</l>"
    t = time.perf_counter()
    with pytest.raises(XmlError, match="document type"):
        check(lol, 1 << 20)
    assert time.perf_counter() - t < 0.1


def test_a_malformed_document_is_one_line():
    with pytest.raises(XmlError, match=r"^malformed XML: (unclosed token|no element found): line \d+") as err:
        parse(b"<a>\n<b>\n", 100)
    assert "\n" not in str(err.value)


def test_read_takes_a_regular_file_within_the_limit_only(tmp_path):
    (tmp_path / "a.xml").write_bytes(OK)
    assert read(tmp_path / "a.xml", 100) == OK
    with pytest.raises(XmlError, match="more than the 10 B"):
        read(tmp_path / "a.xml", 10)
    os.symlink(tmp_path / "a.xml", tmp_path / "link.xml")
    with pytest.raises(XmlError, match="symbolic link"):
        read(tmp_path / "link.xml", 100)
    os.mkfifo(tmp_path / "fifo.xml")
    with pytest.raises(XmlError, match="not a regular file"):
        read(tmp_path / "fifo.xml", 100)  # never blocks
    with pytest.raises(FileNotFoundError):
        read(tmp_path / "none.xml", 100)
