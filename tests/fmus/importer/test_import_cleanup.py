"""The folder an FMU is unpacked into goes on every way out Python sees (#27): close(), the block no
longer used, a failed FmuBlock(), interpreter exit, SIGTERM while the FMU runs; and one that a killed
process left is removed by the next process that unpacks an FMU.

Reproduced first: a process sent SIGTERM while an FMU was started left its folder in the temporary folder.
"""

import gc
import os
import signal
import subprocess
import sys
import textwrap
import zipfile
from pathlib import Path

import pytest

from blocks import BlockError
from blocks.untrusted.scratch import PREFIX
from fmus import FmuBlock, FmuError
from tests.hostile_archives import tree

ROOT = Path(__file__).resolve().parents[3]


def test_the_folder_goes_with_close_and_with_the_block(fmu, tmp):
    blk = FmuBlock(fmu)
    blk.start(0.0)
    folder = blk.folder
    assert folder.parent == tmp and folder.name.startswith(f"{PREFIX}{os.getpid()}-fmu-Integrator")
    blk.close()
    assert not folder.exists()
    blk = FmuBlock(fmu)
    blk.start(0.0)
    folder = blk.folder
    del blk
    gc.collect()
    assert not folder.exists() and tree(tmp) == set()


def test_a_failed_construction_leaves_nothing(fmu, tmp_path, tmp):
    with pytest.raises(BlockError, match="has no variable 'nothing' to observe"):
        FmuBlock(fmu, observe=["nothing"])  # the user's mistake, after the FMU was unpacked
    broken = tmp_path / "broken.fmu"
    with zipfile.ZipFile(fmu) as zi, zipfile.ZipFile(broken, "w") as zo:
        for name in zi.namelist():
            zo.writestr(name, zi.read(name)[:100] if name == "modelDescription.xml" else zi.read(name))
    with pytest.raises(FmuError, match="malformed modelDescription.xml"):
        FmuBlock(broken)
    assert tree(tmp) == set()


def _run(code: str, tmp: Path):
    env = {**os.environ, "PYTHONPATH": str(ROOT), "TMPDIR": str(tmp)}
    return subprocess.Popen([sys.executable, "-c", textwrap.dedent(code)], env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)


STARTED = """
    import sys, time
    from fmus import FmuBlock
    blk = FmuBlock(sys.argv[1] if len(sys.argv) > 1 else {fmu!r})
    blk.start(0.0)
    blk.do_step(0.0, 0.1, ([1.0],))
    print(blk.folder, flush=True)
    time.sleep(60)
"""


def test_sigterm_while_an_fmu_runs_removes_its_folder(fmu, tmp):
    p = _run(STARTED.format(fmu=str(fmu)), tmp)
    folder = Path(p.stdout.readline().strip())
    assert folder.is_dir() and any(folder.rglob("*.so"))
    p.send_signal(signal.SIGTERM)
    out, err = p.communicate(timeout=60)
    assert p.returncode == 128 + signal.SIGTERM and "Traceback" not in err, err
    assert not folder.exists() and tree(tmp) == set()


def test_what_a_killed_process_left_goes_at_the_next_start(fmu, tmp):
    p = _run(STARTED.format(fmu=str(fmu)), tmp)
    folder = Path(p.stdout.readline().strip())
    p.kill()  # SIGKILL: no handler runs
    p.wait()
    assert folder.is_dir()
    q = _run(f"from fmus import FmuBlock; FmuBlock({str(fmu)!r}).start(0.0)", tmp)
    _, err = q.communicate(timeout=60)
    assert q.returncode == 0, err
    assert not folder.exists() and tree(tmp) == set()
