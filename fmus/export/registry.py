"""The names ``python -m fmus export`` knows: the robot plants, the thesis' controllers and one closed
loop per chapter, each as ``module:function`` (imported only when exported, so listing imports nothing).

A target that is not a registered name may be written ``module:function`` itself: the function is
called without arguments and must return something :func:`fmus.export_fmu` takes (a
``SymbolicSystem``, a ``SymbolicPlant``, a block with equations, or a diagram of them).
"""

from __future__ import annotations

import importlib
import re

from blocks.symbolic.plant import as_identifier

__all__ = ["EXPORTABLES", "TargetFailed", "load", "identifier"]

#: name -> (module:function, one line)
EXPORTABLES = {
    "unicycle": ("blocks.robots.models:unicycle", "kinematic unicycle (2.1)-(2.2), (4.3)"),
    "differential_drive": ("blocks.robots.models:differential_drive",
                           "differential-drive robot, kinematics and dynamics (2.1)-(2.5)"),
    "dynamic_robot": ("blocks.robots.models:dynamic_robot", "chapter 3's dynamic robot (3.2)-(3.4)"),
    "thesis.ch2.ffoism_follower": ("diagrams.scenarios.thesis.exportables:ch2_ffoism_follower",
                                   "FFOISM follower controller: FormationError (2.6)-(2.15) and torque law (2.31), (2.39)"),
    "thesis.ch2.closed_loop": ("diagrams.scenarios.thesis.exportables:ch2_closed_loop",
                               "2.5.2's closed loop with FFOISM: leader, controller, robot, disturbances (2.40)-(2.41)"),
    "thesis.ch3.closed_loop": ("diagrams.scenarios.thesis.exportables:ch3_closed_loop",
                               "3.5's hexagon with ADFOFTSMC (3.18)-(3.25) at 1 ms, five dynamic robots, seeded uncertainty"),
    "thesis.ch4.dsm_controller": ("diagrams.scenarios.thesis.exportables:ch4_dsm_controller",
                                  "discrete sliding-mode formation controller DSM (4.17), T = 0.1 s"),
    "thesis.ch4.closed_loop": ("diagrams.scenarios.thesis.exportables:ch4_closed_loop",
                               "4.4.2's circle with DSM, disturbance (4.28) and the unicycle follower (4.3)"),
}

class TargetFailed(RuntimeError):
    """The function of an export target raised (not a bad target name: that is a ValueError)."""


_TARGET = re.compile(r"[A-Za-z_][\w.]*:[A-Za-z_]\w*\Z")


def identifier(target: str) -> str:
    """The default model identifier of a target: ``thesis.ch2.closed_loop`` -> ``thesis_ch2_closed_loop``,
    ``module:function`` -> ``function``."""
    return as_identifier(target.rpartition(":")[2])


def load(target: str):
    """What ``target`` (a registered name or ``module:function``) builds; ValueError if it is neither
    or cannot be imported, :class:`TargetFailed` if its function raises."""
    spec = EXPORTABLES[target][0] if target in EXPORTABLES else target
    if not _TARGET.match(spec):
        raise ValueError(f"unknown export target {target!r}: give a registered name ({', '.join(EXPORTABLES)}) "
                         "or module:function")
    module_name, _, function = spec.partition(":")
    try:
        module = importlib.import_module(module_name)
    except ImportError as error:
        raise ValueError(f"export target {target!r}: cannot import {module_name}: {error}") from None
    maker = getattr(module, function, None)
    if not callable(maker):
        raise ValueError(f"export target {target!r}: {module_name} has no function {function!r}")
    try:
        return maker()
    except Exception as exc:  # noqa: BLE001 - the target's own failure, not a bad name: said as such
        raise TargetFailed(f"export target {target!r} failed: {type(exc).__name__}: {exc}") from exc
