"""``problem`` and ``open_private``: a folder or file only this user can have written passes; one another
user owns, or group or others can write, is named as such; a file is read only if it passes, is regular
(no link, no FIFO) and within its bound."""

import os

import pytest

from blocks.untrusted.ownership import open_private, problem
from tests.hostile import NOBODY, foreign


def test_the_users_own_private_folder_and_file_pass(tmp_path):
    f = tmp_path / "f"
    f.write_bytes(b"data")
    f.chmod(0o600)
    assert problem(os.stat(tmp_path)) is None and problem(os.stat(f)) is None
    f.chmod(0o644)
    assert problem(os.stat(f)) is None and open_private(f, 10) == b"data"


@pytest.mark.parametrize("mode, says", [(0o777, "writable by group and others (mode 777)"),
                                        (0o775, "writable by group (mode 775)"),
                                        (0o757, "writable by others (mode 757)")])
def test_writable_by_others_is_named(tmp_path, mode, says):
    tmp_path.chmod(mode)
    assert problem(os.stat(tmp_path)) == says


def test_another_users_is_named(tmp_path):
    f = tmp_path / "f"
    f.write_bytes(b"x")
    foreign(f)
    assert problem(os.stat(f)) == f"owned by uid {NOBODY}, not by you (uid {os.geteuid()})"
    with pytest.raises(ValueError, match=f"it is owned by uid {NOBODY}"):
        open_private(f, 10)


def test_open_private_refuses_what_is_not_a_private_regular_file(tmp_path):
    with pytest.raises(FileNotFoundError):
        open_private(tmp_path / "missing", 10)
    shared = tmp_path / "shared"
    shared.write_bytes(b"x")
    shared.chmod(0o666)
    with pytest.raises(ValueError, match=r"it is writable by group and others \(mode 666\)"):
        open_private(shared, 10)
    link = tmp_path / "link"
    link.symlink_to(tmp_path / "elsewhere")
    with pytest.raises(ValueError, match="it is a symbolic link"):
        open_private(link, 10)
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo, 0o600)
    with pytest.raises(ValueError, match="it is not a regular file"):
        open_private(fifo, 10)  # no writer: a blocking open would wait forever
    big = tmp_path / "big"
    big.write_bytes(b"x" * 11)
    with pytest.raises(ValueError, match="it is 11 bytes, more than the 10 an entry may have"):
        open_private(big, 10)
