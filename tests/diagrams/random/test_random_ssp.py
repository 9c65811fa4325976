"""Random legal diagrams whose every block has equations (strategies.py: no Python-only block, no loop; clocks
of their own, each block being its own FMU), written with ``diagrams.ssp.export_ssp`` (every block a model-exchange
FMU, FMI 2.0 or 3.0, drawn) and read back with ``load_ssp``: the diagram read back runs as the diagram itself,
every signal within 1e-9 (1 + |value|) at every communication point (each block's C against its Python:
rounding only, as in test_random_exports.py). Few blocks (each one an FMU build): at most 3 per diagram.
"""

import tempfile
from pathlib import Path

import pytest
from hypothesis import given, strategies as st

from diagrams import simulate
from diagrams.ssp import export_ssp, load_ssp
from tests.diagrams.random.exported import assert_close, base, column
from tests.diagrams.random.known_defects import dodge
from tests.diagrams.random.profiles import drawn
from tests.diagrams.random.running import run, settle
from tests.diagrams.random.strategies import diagrams, runs, with_inputs, with_options

pytest.importorskip("fmpy")

OPTIONS = with_options(equations_only=True, loops=False, chattering=False, max_blocks=3, min_blocks=2, depth=1)
VERSIONS = st.sampled_from(["2.0", "3.0"])
SPECS = diagrams(OPTIONS).filter(with_inputs)  # (few draws: none of sources alone)
TOL = 1e-9


def check_ssp(spec, timing, version):
    d = spec.build()
    dodge("ssp", d)
    dt, t_end = timing.dt, timing.t_end
    (ref,) = settle(run(spec, t_end, dt, backend="python"))
    with tempfile.TemporaryDirectory(prefix="random-ssp-") as tmp:
        path = export_ssp(d, Path(tmp) / "drawn.ssp", dt=dt, t_end=t_end, plants="me", fmi_version=version,
                          work_dir=tmp)
        back = load_ssp(path)
        assert back.experiment == {"t0": 0.0, "t_end": t_end, "dt": dt}
        res = simulate(back, t_end, dt)
        assert len(res.time) == len(ref.time)
        seen = set()
        for full in res.names:
            block, name = full.split(".", 1)
            sig = f"{block}.{base(name)}"
            seen.add(sig)
            assert_close(res[full].ravel() if res[full].shape[1] == 1 else res[full], column(ref, sig, name),
                         f"SSP {version}: {full}", TOL)
        assert seen == set(ref.names)


PROPERTY = ({"spec": SPECS, "timing": runs(max_time=0.5), "version": VERSIONS}, check_ssp)


@pytest.mark.slow
@drawn(5)
@given(spec=SPECS, timing=runs(max_time=0.5), version=VERSIONS)
def test_the_diagram_through_ssp_runs_as_the_diagram(spec, timing, version):
    check_ssp(spec, timing, version)
