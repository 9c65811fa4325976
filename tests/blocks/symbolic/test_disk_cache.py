"""The cache folder trusted only where it is the user's alone: made private, bypassed (nothing read, nothing
written) with one warning naming the folder where another user owns it or others can write it; a file in
it read only if it is the user's; a library stored with its manifest and checked against it."""

import hashlib
import json
import logging
import stat

import pytest
import sympy as sp

from blocks.symbolic import disk_cache
from blocks.symbolic.ccode import c_statements
from blocks.symbolic.derivation_cache import kept
from blocks.symbolic.disk_cache import cache_dir, library_damage, read_entry, store_library
from tests.hostile import NOBODY, compile_library, damaged, foreign

x = sp.Symbol("x", real=True)


@pytest.fixture
def root(tmp_path, monkeypatch):
    folder = tmp_path / "a" / "cache"
    monkeypatch.setenv("DIAGRAMS_CACHE", str(folder))
    return folder


def _use_every_part():
    """What reads and writes the cache: a derivation, C statements."""
    assert kept("t.trust", lambda: (x + 1,)) == (x + 1,)
    assert c_statements([sp.sin(x)], "y") == ["    y[0] = sin(x);"]


def test_folders_are_made_private(root):
    _use_every_part()
    for folder in (root, root / "derivations", root / "statements"):
        assert stat.S_IMODE(folder.stat().st_mode) == 0o700, folder
    assert all(stat.S_IMODE(f.stat().st_mode) == 0o600 for f in root.rglob("*") if f.is_file())


@pytest.mark.parametrize("where", ["root", "statements"])
@pytest.mark.parametrize("how", ["writable by all", "another user's"])
def test_a_folder_others_can_write_is_bypassed_with_one_warning(root, where, how, caplog):
    _use_every_part()
    folder = root if where == "root" else root / "statements"
    before = sorted(str(p) for p in root.rglob("*"))
    folder.chmod(0o777) if how == "writable by all" else foreign(folder)
    for entry in (root / "statements").glob("*.json"):
        entry.write_text(json.dumps(["    y[0] = 12345;"]))  # what another user would plant
    with caplog.at_level(logging.WARNING):
        for _ in range(3):
            assert c_statements([sp.sin(x)], "y") == ["    y[0] = sin(x);"]
            assert cache_dir("statements") is None
    assert sorted(str(p) for p in root.rglob("*")) == before  # nothing written
    (said,) = [r.getMessage() for r in caplog.records]  # once
    what = "writable by group and others (mode 777)" if how == "writable by all" else \
        f"owned by uid {NOBODY}, not by you"
    assert said.startswith(f"the cache folder {folder} is not safe: {what}") and "\n" not in said, said
    assert "DIAGRAMS_CACHE" in said  # what to do about it


def test_a_folder_that_cannot_be_made_is_bypassed(root, caplog):
    root.parent.mkdir(parents=True)
    root.write_text("a file where the folder should be")
    with caplog.at_level(logging.WARNING):
        _use_every_part()
    assert [r.getMessage() for r in caplog.records] == [
        f"the cache folder {root} is not safe: it is not a folder; nothing is read from it or written to it until it "
        "is yours alone (chown, chmod go-w) or DIAGRAMS_CACHE names a folder that is"]


@pytest.mark.parametrize("how", ["writable by all", "another user's", "a link", "a fifo"])
def test_an_entry_others_can_have_written_is_refused_and_made_anew(root, how, caplog, tmp_path):
    _use_every_part()
    (entry,) = (root / "statements").glob("*.json")
    entry.write_text(json.dumps(["    y[0] = 12345;"]))
    if how == "writable by all":
        entry.chmod(0o666)
    elif how == "another user's":
        foreign(entry)
    elif how == "a link":
        (tmp_path / "elsewhere.json").write_text(json.dumps(["    y[0] = 12345;"]))
        entry.unlink()
        entry.symlink_to(tmp_path / "elsewhere.json")
    else:
        entry.unlink()
        import os
        os.mkfifo(entry, 0o600)
    with caplog.at_level(logging.WARNING):
        assert c_statements([sp.sin(x)], "y") == ["    y[0] = sin(x);"]
    (said,) = [r.getMessage() for r in caplog.records]
    assert said.startswith(f"the cache entry {entry} is refused (it is ") and said.endswith("): derived again"), said
    assert read_entry(entry) is not None  # replaced by the user's own
    assert json.loads(entry.read_bytes()) == ["    y[0] = sin(x);"]


def test_an_entry_too_large_is_refused(root, monkeypatch, caplog):
    _use_every_part()
    monkeypatch.setitem(disk_cache.LIMITS, "entry", 10)
    with caplog.at_level(logging.WARNING):
        assert kept("t.trust", lambda: (x + 2,)) == (x + 2,)
    assert "more than the 10 an entry may have" in caplog.records[0].getMessage()


def test_a_library_is_checked_against_its_manifest_and_its_headers(root, tmp_path):
    good = compile_library(tmp_path).read_bytes()
    folder = cache_dir()
    target = folder / "k.so"
    assert library_damage(target) == "it has no manifest: made by an older version, or not by this program"
    store_library(target, good)
    assert json.loads((folder / "k.json").read_text()) == {"size": len(good),
                                                            "sha256": hashlib.sha256(good).hexdigest()}
    assert library_damage(target) is None
    target.write_bytes(good[:-1] + bytes([good[-1] ^ 1]))
    assert library_damage(target) == "its sha256 is not the one its manifest names"
    target.write_bytes(good[:4096])
    assert library_damage(target) == f"it is 4096 bytes, its manifest says {len(good)}"
    (folder / "k.json").write_text("{not json")
    assert library_damage(target).startswith("its manifest k.json is refused: ")
    (folder / "k.json").write_text('{"size": "13"}')
    assert library_damage(target) == "its manifest k.json is not a size and a sha256"
    store_library(target, good)
    target.chmod(0o666)
    assert library_damage(target) == "it is writable by group and others (mode 666)"
    store_library(target, damaged(good, "other machine"))  # a manifest that matches: the headers still count
    assert library_damage(target).startswith("it is built for ")
