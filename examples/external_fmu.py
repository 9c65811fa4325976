"""An FMU made by another tool, coupled with native blocks in this master.

``WaterTank_TestSingleWaterTank.fmu`` was exported by OpenModelica 1.11 (FMI 2.0, model exchange and
co-simulation, linux64): a tank filled at 1 m3/s whose own on/off controller opens a drain valve
above 3 m and closes it below 1 m. Its variables are all locals, so the FmuBlock records the ones
we want as observed variables (``observe=``), and native blocks read them: the level's error
against 2 m and its integral (an IAE) run in the same master step as the FMU. The FMU breaks one
rule of the standard (its ModelStructure's InitialUnknowns omit the state derivatives), so it is
opened with ``validate=False``. The first second is compared with the tool's own result,
``_ref.csv``. Writes ``external_fmu.png``.

The FMU is test data that this repository does not ship: it is looked for as the tests look for it,
in ``$EXTERNAL_FMUS`` or ``shared/external-fmus`` beside the checkout or one of its parents (or of
the working folder's); without it the example says so and ends.

    python examples/external_fmu.py
"""

import csv

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from blocks import Abs, Constant, Integrator, Sum
from diagrams import Diagram, simulate
from diagrams.bench.reference_build import Unavailable, find_shared
from fmus import FmuBlock

NAME = "WaterTank_TestSingleWaterTank"


def find_fmu():
    """The FMU's folder, or None (with the reason printed) where the test data is not here."""
    try:
        folder = find_shared("external-fmus", "EXTERNAL_FMUS", "README.md") / "openmodelica-1.11-watertank"
    except Unavailable as exc:
        print(f"skipped: {exc}")
        return None
    if not (folder / f"{NAME}.fmu").is_file():
        print(f"skipped: no {NAME}.fmu in {folder}")
        return None
    return folder


def tank_loop(fmu_path) -> Diagram:
    d = Diagram("OpenModelica water tank with a native monitor")
    d.add("tank", FmuBlock(fmu_path, interface="me", observe=["tank.level", "control1.valve"], validate=False))
    d.add("target", Constant(2.0, unit="m"))
    d.add("error", Sum("+-"))
    d.add("abs", Abs())
    d.add("iae", Integrator())
    d.connect("tank.tank.level", "error.u1")  # block "tank", observed variable "tank.level"
    d.connect("target.y", "error.u2")
    d.connect("error.y", "abs.u")
    d.connect("abs.y", "iae.u")
    return d


def main():
    folder = find_fmu()
    if folder is None:
        return
    d = tank_loop(folder / f"{NAME}.fmu")
    print(d)
    res = simulate(d, t_end=6.0, dt=2e-3)  # fixed-step RK4; the FMU's events located in each step
    level, valve = res["tank.tank.level"][:, 0], res["tank.control1.valve"][:, 0]
    print(f"level between {level[res.time > 4].min():.3f} and {level.max():.3f} m after the first fill; "
          f"IAE against 2 m over 6 s: {res['iae.y'][-1, 0]:.3f} m.s")

    with open(folder / f"{NAME}_ref.csv", newline="") as f:
        rows = list(csv.reader(f))
    column = rows[0].index("tank.level")
    ref = np.array([[float(r[0]), float(r[column])] for r in rows[1:]])
    first = res.time <= 1.0
    mine = np.interp(ref[:, 0], res.time[first], level[first])
    print(f"tank.level against OpenModelica's own result over its 1 s: {np.abs(mine - ref[:, 1]).max():.1e} m")

    fig, ax = plt.subplots(figsize=(7, 3.5))
    ax.plot(res.time, level, label="tank.level [m]")
    ax.plot(res.time, valve, label="control1.valve")
    ax.set_xlabel("t [s]")
    ax.legend()
    fig.savefig("external_fmu.png", dpi=100)
    print("wrote external_fmu.png")


if __name__ == "__main__":
    main()
