"""Random legal diagrams whose every block has equations (strategies.py: no Python-only block, no loop, one
clock, every output exposed), composed with ``Diagram.as_system()`` and exported as one FMU (FMI 2.0 or 3.0,
drawn; co-simulation and model exchange in it): FMPy's co-simulation run equals the diagram's RK4 run, its
model-exchange run with Euler the diagram's Euler run, and the FMU back as an FmuBlock, co-simulation and
model exchange, the diagram's RK4 run.

The FMU's C evaluates the composed system's expressions (its common subexpressions over the whole system,
another association than the blocks' own) and its RK4 lands on each communication point with the master's
step: every value within 1e-9 (1 + |value|), rounding (1e-16 per operation, a few hundred steps of a
contracting system: 1e-13 at most seen) with room for an expanding one. Drawn without the static maps that
jump (Sign, Switch, Quantizer: a rounding apart can be a jump apart).
"""

import tempfile
from pathlib import Path

import pytest
from hypothesis import given, strategies as st

from diagrams import Diagram, simulate
from diagrams.graph import flatten
from tests.diagrams.random.exported import assert_close, base, column, on_grid
from tests.diagrams.random.known_defects import dodge
from tests.diagrams.random.profiles import drawn
from tests.diagrams.random.running import run, settle
from tests.diagrams.random.strategies import diagrams, runs, with_inputs, with_options

fmpy = pytest.importorskip("fmpy")

OPTIONS = with_options(equations_only=True, loops=False, single_clock=True, chattering=False, expose_outputs=True,
                       max_blocks=5, min_blocks=3)
VERSIONS = st.sampled_from(["2.0", "3.0"])
SPECS = diagrams(OPTIONS).filter(with_inputs)  # (few draws: none of sources alone)
TOL = 1e-9  # module docstring


def check_exports(spec, timing, version):
    from fmus import FmuBlock, export_fmu

    d = spec.build()
    dodge("exports", d)
    assert all(blk.as_symbolic() is not None for blk in flatten(d).blocks.values())
    dt, t_end = timing.dt, timing.t_end
    ref, ref_euler = settle(run(spec, t_end, dt, backend="python"), run(spec, t_end, dt, solver="euler",
                                                                        backend="python"))
    flat = flatten(d)
    signal = {name: ".".join(flat.inner_outputs.get(tuple(src.split(".", 1)), tuple(src.split(".", 1))))
              for name, src in spec.outputs}
    with tempfile.TemporaryDirectory(prefix="random-fmu-") as tmp:
        path = export_fmu(d, Path(tmp) / "drawn.fmu", fmi_version=version, interfaces=("cs", "me"), step_size=dt,
                          stop_time=t_end, internal_step=dt, work_dir=tmp)
        cs = fmpy.simulate_fmu(str(path), fmi_type="CoSimulation", stop_time=t_end, step_size=dt, output_interval=dt)
        me = fmpy.simulate_fmu(str(path), fmi_type="ModelExchange", stop_time=t_end, step_size=dt,
                               output_interval=dt, solver="Euler")
        me = on_grid(me, ref_euler.time)
        for name in cs.dtype.names[1:]:
            sig = signal[base(name)]
            assert_close(cs[name], column(ref, sig, name), f"FMPy CS {version}: {name}", TOL)
            assert_close(me[name], column(ref_euler, sig, name), f"FMPy ME Euler {version}: {name}", TOL)
        for interface in ("cs", "me"):
            back = Diagram("back")
            back.add("fmu", FmuBlock(path, interface=interface))
            res = simulate(back, t_end, dt)
            assert len(res.time) == len(ref.time)
            for full in res.names:
                name = full.split(".", 1)[1]
                assert_close(res[full].ravel(), column(ref, signal[base(name)], name), f"FmuBlock {interface} "
                             f"{version}: {name}", TOL)


PROPERTY = ({"spec": SPECS, "timing": runs(max_time=0.5), "version": VERSIONS}, check_exports)


@pytest.mark.slow
@drawn(10)
@given(spec=SPECS, timing=runs(max_time=0.5), version=VERSIONS)
def test_the_diagram_exported_as_an_fmu_runs_as_the_diagram(spec, timing, version):
    check_exports(spec, timing, version)
