"""blocks.untrusted.scratch: a private folder removed on every way out Python sees (remove, garbage
collection, exit, an uncaught exception, SIGTERM) and, for a process that died without one, by the next
process's first Scratch; a program's own SIGTERM handler is kept, a fork removes nothing of its parent's."""

import gc
import os
import signal
import subprocess
import sys
import tempfile
import textwrap
from pathlib import Path

import pytest

from blocks.untrusted import scratch as module
from blocks.untrusted.scratch import PREFIX, Scratch, remove_stale

ROOT = Path(__file__).resolve().parents[3]


@pytest.fixture
def tmp(tmp_path, monkeypatch):
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    return tmp_path


def test_a_scratch_is_private_named_by_its_pid_and_removed_when_unused(tmp):
    s = Scratch("a b/../c")
    assert s.path.parent == tmp and s.path.name.startswith(f"{PREFIX}{os.getpid()}-a_b_.._c-")
    assert oct(s.path.stat().st_mode & 0o777) == "0o700"
    (s.path / "f").write_text("x")
    path = s.path
    assert path in module.live_folders()
    del s
    gc.collect()
    assert not path.exists() and path not in module.live_folders()
    t = Scratch()
    t.remove()
    t.remove()
    assert t.removed and not t.path.exists()


def _python(code: str, tmp: Path, **kw):
    env = {**os.environ, "PYTHONPATH": str(ROOT), "TMPDIR": str(tmp)}
    return subprocess.Popen([sys.executable, "-c", textwrap.dedent(code)], env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, **kw)


def _folders(tmp: Path) -> list[Path]:
    return sorted(p for p in tmp.iterdir() if p.name.startswith(PREFIX))


@pytest.mark.parametrize("ending", ["exit", "exception", "sys.exit"])
def test_the_folder_goes_when_the_interpreter_exits(tmp, ending):
    end = {"exit": "", "exception": "raise RuntimeError('boom')", "sys.exit": "import sys; sys.exit(3)"}[ending]
    p = _python(f"""
        from blocks.untrusted.scratch import Scratch
        s = Scratch('exit')
        (s.path / 'f').write_text('x')
        print(s.path, flush=True)
        {end}
        """, tmp)
    out, err = p.communicate(timeout=60)
    assert Path(out.strip()).name.startswith(PREFIX) and not Path(out.strip()).exists(), err
    assert _folders(tmp) == []


def test_sigterm_is_a_clean_exit_that_removes_the_folders(tmp):
    p = _python("""
        import time
        from blocks.untrusted.scratch import Scratch
        s = Scratch('term')
        try:
            print(s.path, flush=True)
            time.sleep(60)
        finally:
            print('finally ran', flush=True)
        """, tmp)
    folder = Path(p.stdout.readline().strip())
    assert folder.is_dir()
    p.send_signal(signal.SIGTERM)
    out, err = p.communicate(timeout=60)
    assert p.returncode == 128 + signal.SIGTERM and "finally ran" in out and "Traceback" not in err, err
    assert not folder.exists() and _folders(tmp) == []


def test_a_programs_own_sigterm_handler_is_kept(tmp):
    p = _python("""
        import signal, sys, time
        signal.signal(signal.SIGTERM, lambda *a: print('mine', flush=True))
        from blocks.untrusted.scratch import Scratch
        s = Scratch('own')
        print(s.path, flush=True)
        time.sleep(1.0)
        print('still here', flush=True)
        """, tmp)
    folder = Path(p.stdout.readline().strip())
    p.send_signal(signal.SIGTERM)
    out, err = p.communicate(timeout=60)
    assert p.returncode == 0 and "mine" in out and "still here" in out, err
    assert not folder.exists()  # removed at the exit the program chose


def test_stale_folders_of_dead_processes_only_are_removed(tmp):
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True,
                          text=True, check=True)
    dead_pid = int(dead.stdout)
    live = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
    try:
        stale = tmp / f"{PREFIX}{dead_pid}-x-abc"
        (stale / "binaries").mkdir(parents=True)
        kept = [tmp / f"{PREFIX}{live.pid}-x-abc", tmp / f"{PREFIX}{os.getpid()}-x-abc", tmp / "other-123-x"]
        for k in kept:
            k.mkdir()
        file_like = tmp / f"{PREFIX}{dead_pid}-file"
        file_like.write_text("not a folder")
        link = tmp / f"{PREFIX}{dead_pid}-link"
        link.symlink_to(tmp / "other-123-x")
        assert remove_stale(tmp) == [stale]
        assert not stale.exists() and all(k.exists() for k in kept) and file_like.exists() and link.is_symlink()
    finally:
        live.kill()
        live.wait()


def test_the_next_process_removes_what_a_killed_one_left(tmp):
    p = _python("""
        import time
        from blocks.untrusted.scratch import Scratch
        s = Scratch('killed')
        print(s.path, flush=True)
        time.sleep(60)
        """, tmp)
    folder = Path(p.stdout.readline().strip())
    p.kill()  # SIGKILL: nothing runs
    p.wait()
    assert folder.is_dir()
    q = _python("from blocks.untrusted.scratch import Scratch; Scratch('next')", tmp)
    q.communicate(timeout=60)
    assert not folder.exists() and _folders(tmp) == []


def test_a_fork_removes_nothing_of_its_parents(tmp):
    p = _python("""
        import os, signal, sys, time
        from blocks.untrusted.scratch import Scratch
        s = Scratch('parent')
        pid = os.fork()
        if pid == 0:
            sys.exit(0)  # the child's exit runs atexit and the finalizers: they must leave s alone
        os.waitpid(pid, 0)
        print(s.path.is_dir(), flush=True)
        pid = os.fork()
        if pid == 0:
            time.sleep(30)
            sys.exit(0)
        time.sleep(0.5)  # (a signal between fork and CPython's after-fork hook is dropped by CPython)
        os.kill(pid, signal.SIGTERM)  # the inherited handler acts as the default action in the child
        _, status = os.waitpid(pid, 0)
        print(os.WIFSIGNALED(status) and os.WTERMSIG(status) == signal.SIGTERM, s.path.is_dir(), flush=True)
        """, tmp)
    out, err = p.communicate(timeout=60)
    assert out.split() == ["True", "True", "True"], err
    assert _folders(tmp) == []
