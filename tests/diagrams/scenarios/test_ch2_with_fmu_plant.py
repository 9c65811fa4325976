"""Chapter 2's comparison with its plant swapped for the plant's own exported FMU (model exchange)."""

import pytest

pytest.importorskip("fmpy")

from diagrams import simulate  # noqa: E402
from diagrams.scenarios import get  # noqa: E402
from diagrams.scenarios.thesis.ch2 import build_comparison, follower_metrics  # noqa: E402
from fmus import FmuBlock  # noqa: E402


def _flat(metrics, prefix=""):
    for k, v in metrics.items():
        if isinstance(v, dict):
            yield from _flat(v, f"{prefix}{k}.")
        elif isinstance(v, list):
            for i, x in enumerate(v):
                yield f"{prefix}{k}[{i}]", x
        else:
            yield f"{prefix}{k}", v


@pytest.mark.parametrize("version, variants", [("2.0", ("ISM", "FISM")), ("3.0", ("ISMC",))])
def test_chapter_2_indices_are_the_same_with_the_plant_as_an_fmu(exported_fmus, version, variants):
    """Table 2.2's indices (IAE, ITAE per error, torque variation, final errors, peak torque) of every
    variant, with the differential-drive robot as a PlantBlock and as the FMU exported from the same
    symbolic plant, imported with FmuBlock and integrated by the master's RK4: the same to the bit, as
    README says. Three variants are split over the two FMI versions for time (FFOISM only changes the
    torque law, not the plant)."""
    sc = get("thesis.ch2.comparison")
    p = sc.params()
    for variant in variants:
        native = build_comparison(p, variant)
        ref = follower_metrics(simulate(native, **dict(t_end=p["t_end"], dt=p["dt"],
                                                      log_interval=p["log_interval"])))
        swapped = build_comparison(p, variant)
        plant_block = swapped.blocks["f1robot"]
        path = exported_fmus.get({variant: dict(plant=plant_block.plant, name=f"robot-{variant}-{version}",
                                                fmi_version=version, interfaces=("me",))})[variant]
        start = dict(zip(plant_block.plant.state_names, map(float, plant_block.x0)))
        swapped.replace("f1robot", FmuBlock(path, interface="me", vectors=True, start=start))
        got = follower_metrics(simulate(swapped, t_end=p["t_end"], dt=p["dt"], log_interval=p["log_interval"]))
        got, ref = dict(_flat(got)), dict(_flat(ref))
        assert list(got) == list(ref) and got, variant
        for name, b in ref.items():
            assert got[name] == b, f"{variant} {name}: {got[name]!r} != {b!r}"
