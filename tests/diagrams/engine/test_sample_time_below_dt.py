"""A sampled block whose sample time rounds to zero master steps (1e-300 s at dt = 1 ms) must be refused
before the run, like any sample time that is not a multiple of dt.

Found by #27 (``--set sample_time=1e-300``): ``diagrams.engine.compile._steps`` rounds 1e-300 / 1e-3 to
0 steps and accepts it (|0 * dt - 1e-300| is within its tolerance), so the Python backend fails in the
first step with ``ZeroDivisionError: integer modulo by zero`` (a SimulationError naming no block) and
the C backend dies of SIGFPE, taking the whole process with it. The scenarios now refuse such a value
(``Scenario.check``: a sample time at least dt), and ``simulate`` itself: a sample time is at least one
master step (``_steps``).
"""

import subprocess
import sys
from pathlib import Path

import pytest

from blocks import UniformNoise
from diagrams import Diagram, DiagramError, simulate

ROOT = Path(__file__).resolve().parents[3]


def _diagram():
    d = Diagram("noise sampled at 1e-300 s")
    d.add("n", UniformNoise(-1.0, 1.0, seed=0, sample_time=1e-300))
    return d


def test_python_backend_refuses_a_sample_time_of_zero_steps():
    with pytest.raises(DiagramError, match=r"sample time of block 'n' = 1e-300 s"):
        simulate(_diagram(), t_end=0.01, dt=1e-3, backend="python")


@pytest.mark.slow
def test_c_backend_refuses_a_sample_time_of_zero_steps_instead_of_dying():
    code = ("from blocks import UniformNoise\nfrom diagrams import Diagram, DiagramError, simulate\n"
            "d = Diagram('x'); d.add('n', UniformNoise(-1.0, 1.0, seed=0, sample_time=1e-300))\n"
            "try:\n    simulate(d, t_end=0.01, dt=1e-3, backend='c')\n"
            "except DiagramError as e:\n    print('refused:', e)\n")
    run = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert run.returncode == 0 and run.stdout.startswith("refused: sample time of block 'n'"), \
        (run.returncode, run.stderr[-300:])
