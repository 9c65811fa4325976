"""The cost of a plant imported as an FMU (a table of ``python -m diagrams bench``).

The closed loop of ``python -m diagrams bench`` (a unicycle tracking the unit
circle, T = 20 s, RK4, dt = 1 ms) with its plant as the native symbolic block
and as this project's exported unicycle imported back with :class:`FmuBlock`,
FMI 2.0 and 3.0, model exchange (integrated by the master: 4 FMU evaluations
per step) and co-simulation (one ``doStep`` per step, internal RK4 at 1 ms). Every case runs on
the Python backend, so the table compares the plant's forms, not the backends. It lives in
``diagrams`` (which may import ``fmus``), not in ``fmus`` (which must not import ``diagrams``).
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import numpy as np

__all__ = ["run", "print_table"]

T, DT = 20.0, 1e-3


def _diagram(plant):
    from blocks import Demux
    from blocks.robots.tracking import TrackingLaw
    from blocks.robots.trajectories import Circle
    from ..graph import Diagram

    d = Diagram("unicycle tracking")
    d.add("ref", Circle(radius=1.0, omega=1.0))
    d.add("law", TrackingLaw(kx=2.0, ky=5.0, kth=2.0))
    d.add("split", Demux([1, 1]))
    d.add("robot", plant)
    d.connect("ref.q", "law.q_r")
    d.connect("ref.U", "law.U_r")
    d.connect("robot.q", "law.q")
    d.connect("law.U", "split.u")
    d.connect("split.y1", "robot.v", check_units=False)
    d.connect("split.y2", "robot.w", check_units=False)
    return d


def run(t_end: float = T) -> list[tuple]:
    from blocks.symbolic import PlantBlock
    from blocks.robots.models import unicycle
    from fmus.export import export_fmu
    from fmus.importer import FmuBlock

    from ..engine import simulate

    q0 = {"x": 0.5, "y": -0.5, "theta": 0.0}
    rows, ref = [], None
    with tempfile.TemporaryDirectory() as tmp:
        cases = [("native PlantBlock", lambda: PlantBlock(unicycle(), x0=list(q0.values())))]
        for version in ("2.0", "3.0"):
            path = export_fmu("unicycle", Path(tmp) / f"u{version}.fmu", fmi_version=version, step_size=DT,
                              internal_step=DT)
            for itf in ("me", "cs"):
                cases.append((f"FMI {version} {itf.upper()}",
                              lambda p=path, i=itf: FmuBlock(p, interface=i, vectors=True, start=q0)))
        for label, make in cases:
            d = _diagram(make())
            t0 = time.perf_counter()
            res = simulate(d, t_end, DT, backend="python")
            wall = time.perf_counter() - t0
            q = res["robot.q"]
            ref = q if ref is None else ref
            rows.append((label, wall, 1e6 * wall / round(t_end / DT), float(np.abs(q - ref).max())))
    print(f"unicycle tracking loop, T = {t_end:g} s, RK4 at dt = {DT:g} s ({round(t_end / DT)} steps)")
    print(f"{'plant':22s} {'wall s':>8s} {'us/step':>9s} {'max |q - q_native|':>20s}")
    for label, wall, per, err in rows:
        print(f"{label:22s} {wall:8.3f} {per:9.1f} {err:20.2e}")
    return rows


def print_table() -> None:
    """Print the FMU-plant table."""
    run()
