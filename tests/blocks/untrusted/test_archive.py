"""blocks.untrusted.archive: a zip archive checked from its central directory before anything is written,
unpacked within the budget counting the bytes written, and references resolved inside its folder."""

import os
import time
import zipfile

import pytest

from blocks.untrusted.archive import Archive, ArchiveError, resolve
from blocks.untrusted.limits import Budget
from tests.hostile_archives import Raw, deflated, replace, stored, symlink, tree, write_zip, zeros


def _unpack(tmp_path, entries, budget=None, **kw):
    path = write_zip(tmp_path / "a.zip", entries, **kw)
    out = tmp_path / "out"
    out.mkdir()
    with Archive(path, budget) as archive:
        archive.unpack(out)
    return out


def _refused(tmp_path, entries, match, budget=None, **kw):
    path = write_zip(tmp_path / "a.zip", entries, **kw)
    out = tmp_path / "out"
    out.mkdir(exist_ok=True)
    with pytest.raises(ArchiveError, match=match) as err:
        with Archive(path, budget) as archive:
            archive.unpack(out)
    assert "\n" not in str(err.value)
    return out


def test_an_archive_unpacks_and_is_charged_to_its_budget(tmp_path):
    budget = Budget()
    out = _unpack(tmp_path, [stored("a.txt", b"hello"), deflated("b/c.txt", b"x" * 5000), stored("d/", b""),
                             stored("e/f/ /", b"")], budget)
    assert (out / "a.txt").read_bytes() == b"hello" and (out / "b" / "c.txt").read_bytes() == b"x" * 5000
    assert (out / "d").is_dir() and (out / "e" / "f" / " ").is_dir()
    assert budget.bytes == 5005 and budget.entries == 4
    assert oct((out / "a.txt").stat().st_mode & 0o777) == "0o600"


@pytest.mark.parametrize("name, why", [
    ("../x", r"'\.\.' in its path"), ("a/../../x", r"'\.\.' in its path"), ("/etc/x", "absolute path"),
    ("C:x", "absolute path"), ("a\\b", "backslash"), ("a\x00b", "NUL"), ("a" * 1100, "1100 characters"),
    ("d/" + "b" * 300, "more than 255 bytes"), (".", "names no file")])
def test_a_name_that_leaves_the_folder_or_says_two_things_is_refused(tmp_path, name, why):
    out = _refused(tmp_path, [stored("ok.txt", b"1"), stored(name, b"2")], why)
    assert list(out.iterdir()) == []  # checked before anything is written


@pytest.mark.parametrize("first, second", [("a.txt", "a.txt"), ("a.txt", "A.TXT"), ("a.txt", "./a.txt"),
                                           ("d/a.txt", "d//a.txt"), ("d/", "d"), ("d", "d/")])
def test_an_entry_twice_holding_other_bytes_is_refused_naming_it(tmp_path, first, second):
    _refused(tmp_path, [stored(first, b"1"), stored(second, b"2")], rf"entry {second!r} appears .*two things")


def test_an_entry_twice_with_the_same_bytes_says_one_thing(tmp_path):
    """The Reference FMUs' CMake writes their extra/ tree twice: the copies are the same bytes."""
    out = _unpack(tmp_path, [stored("extra/", b""), deflated("extra/a.csv", b"t,x\n0,1\n" * 50), stored("extra/", b""),
                             deflated("extra/a.csv", b"t,x\n0,1\n" * 50), stored("B.txt", b"same"),
                             stored("b.txt", b"same")])
    assert (out / "extra" / "a.csv").read_bytes() == b"t,x\n0,1\n" * 50
    assert (out / "B.txt").read_bytes() == (out / "b.txt").read_bytes() == b"same"  # both names, one content


def test_a_copy_that_only_claims_the_same_bytes_is_refused(tmp_path):
    one = stored("a.bin", b"abcd")
    forged = replace(stored("a.bin", b"abce"), crc=one.crc)  # same size and CRC in the header, other bytes
    (tmp_path / "1").mkdir()
    (tmp_path / "2").mkdir()
    _refused(tmp_path / "1", [one, forged],
             r"entry 'a.bin' (cannot be unpacked \(Bad CRC|appears again, holding other)")
    _refused(tmp_path / "2", [one, replace(forged, name="A.BIN")],
             r"entry 'A.BIN' (cannot be unpacked|appears as 'a.bin')")


def test_an_entry_that_is_a_file_and_a_folder_is_refused(tmp_path):
    _refused(tmp_path, [stored("a", b"1"), stored("a/b", b"2")], r"entry 'a' is a file and a folder")


def test_links_encryption_and_other_methods_are_refused(tmp_path):
    _refused(tmp_path, [symlink("lib.so", "/etc/passwd")], r"entry 'lib.so' is a symbolic link")
    _refused(tmp_path, [replace(stored("a", b"1"), flags=0x801)], r"entry 'a' is encrypted")
    _refused(tmp_path, [replace(stored("a", b"1"), method=12)], r"entry 'a' is compressed with method 12")


def test_a_zip_bomb_is_refused_from_the_directory_before_anything_is_written(tmp_path):
    bomb = zeros("bomb.bin", 2 << 30, exact=False)
    assert len(bomb.payload) < 3 << 20
    t = time.perf_counter()
    out = _refused(tmp_path, [stored("a.txt", b"1"), bomb], r"entry 'bomb.bin' would unpack to 2 GiB from 2.0\d* MiB, "
                   r"more than 200 times its compressed size.*limits=\{'ratio': \.\.\.\} or DIAGRAMS_MAX_RATIO")
    assert time.perf_counter() - t < 2 and list(out.iterdir()) == []
    _refused(tmp_path, [bomb], r"it would unpack to 2 GiB, more than the 1 GiB left of the limit of 1 GiB",
             Budget({"ratio": 1e6}))


def test_the_budget_is_shared_and_its_entries_counted(tmp_path):
    budget = Budget({"unpacked": 3000, "entries": 4})
    _unpack(tmp_path, [stored("a", bytes(1000)), stored("b", bytes(1000))], budget)
    assert (budget.bytes, budget.entries) == (2000, 2)
    (tmp_path / "out").rename(tmp_path / "first")
    _refused(tmp_path, [stored("c", bytes(1500))], r"more than the 1000 B left of the limit of 2.93 KiB", budget)
    _refused(tmp_path, [stored(f"e{i}", b"") for i in range(3)], r"it declares 3 entries, more than the 2 left",
             budget)


def test_an_end_record_that_lies_about_the_count_is_refused(tmp_path):
    many = [stored(f"e{i}", b"") for i in range(2000)]
    _refused(tmp_path, many, r"it has 2000 entries, more than the 100 left", Budget({"entries": 100}), count=1)
    _refused(tmp_path, many, r"its central directory is .* for 1 entries: it hides more entries",
             Budget({"entries": 2}), count=1)


def test_a_header_that_lies_about_the_size_is_refused_while_written(tmp_path):
    data = b"y" * 100_000
    small = replace(deflated("a.bin", data), size=10)  # the data holds more than the header says
    _refused(tmp_path, [small], r"entry 'a.bin' cannot be unpacked \(Bad CRC-32")
    large = replace(deflated("b.bin", data), size=200_000)
    _refused(tmp_path, [large], r"entry 'b.bin' (cannot be unpacked|holds 100000 bytes, not the 200000)")
    _refused(tmp_path, [replace(stored("c.bin", b"abc"), crc=1)], r"entry 'c.bin' cannot be unpacked \(Bad CRC-32")
    _refused(tmp_path, [replace(stored("d.bin", b"abc"), local_name="e.bin")], r"entry 'd.bin' cannot be unpacked")


def test_entries_whose_data_overlap_are_refused(tmp_path):
    one = stored("a.bin", bytes(5000))
    _refused(tmp_path, [one, replace(one, name="b.bin", at=0)], r"entry 'a.bin' overlaps entry 'b.bin'")


def test_not_a_zip_and_a_damaged_directory_are_refused(tmp_path):
    (tmp_path / "t.zip").write_bytes(b"not a zip at all")
    with pytest.raises(ArchiveError, match="not a zip archive"):
        Archive(tmp_path / "t.zip")
    good = write_zip(tmp_path / "g.zip", [stored("a", b"1")]).read_bytes()
    cut = good.replace(b"PK\x01\x02", b"PK\x01\x03")
    (tmp_path / "d.zip").write_bytes(cut)
    with pytest.raises(ArchiveError, match="zip directory is damaged"):
        Archive(tmp_path / "d.zip")


def test_python_zipfile_archives_pass(tmp_path):
    path = tmp_path / "z.zip"
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr("modelDescription.xml", "<a/>")
        z.writestr("binaries/linux64/x.so", b"\x7fELF" + bytes(100))
        z.writestr("documentation/", "")
    out = tmp_path / "out"
    out.mkdir()
    with Archive(path) as a:
        assert set(a.files) == {"modelDescription.xml", "binaries/linux64/x.so"}
        assert a.unpack(out) == 108
    assert tree(out) == {"modelDescription.xml", "binaries", "binaries/linux64", "binaries/linux64/x.so",
                         "documentation"}


@pytest.mark.parametrize("ref, inside", [
    ("resources/a.fmu", True), ("./resources/a.fmu", True), ("resources/../resources/a.fmu", True),
    ("file:resources/a.fmu", True), ("resources//a.fmu", True), ("../a.fmu", False), ("/etc/passwd", False),
    ("file:///etc/passwd", False), ("file://localhost/etc/passwd", False), ("resources/../../a.fmu", False),
    ("file:%2e%2e/a.fmu", False)])
def test_a_reference_resolves_inside_the_folder_or_is_refused(tmp_path, ref, inside):
    root = tmp_path / "root"
    root.mkdir()
    if inside:
        assert resolve(root, ref) == root / "resources" / "a.fmu"
    else:
        with pytest.raises(ArchiveError, match=r"points outside the archive$"):
            resolve(root, ref)
        assert resolve(root, ref, outside=True).is_absolute()


def test_other_schemes_hosts_and_links_out_are_refused(tmp_path):
    root = tmp_path / "root"
    root.mkdir()
    for ref, why in (("http://example.com/a.fmu", "a http: URI"), ("file://host/a.fmu", "on another host"),
                     ("", "names no file"), ("a\x00b", "NUL")):
        with pytest.raises(ArchiveError, match=why):
            resolve(root, ref, outside=True)
    os.symlink(tmp_path, root / "out")
    with pytest.raises(ArchiveError, match="points outside"):
        resolve(root, "out/x.fmu")
    os.symlink(root / "real", root / "in")
    assert resolve(root, "in/x.fmu") == root / "in" / "x.fmu"  # a link that stays inside


def test_raw_entries_round_trip_through_zipfile(tmp_path):
    path = write_zip(tmp_path / "r.zip", [stored("a", b"1"), Raw("b", b"", size=0), deflated("c", b"abc" * 99)])
    with zipfile.ZipFile(path) as z:
        assert z.testzip() is None and z.read("c") == b"abc" * 99
