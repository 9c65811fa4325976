"""Non-finite output derivatives or slopes are not passed on: the input is held, and the log says so once."""

import logging
import math

import pytest

from blocks import Block, Port
from diagrams import Diagram, simulate

H = 0.1


class Source(Block):
    """A co-simulation ramp y = t whose output derivatives are NaN (an FMU's at its first step, say)."""

    outputs = (Port("y", depends_on=()),)
    cosim, sample_time, output_derivative_order = True, H, 1

    def start(self, t0):
        self.t = t0

    def compute_outputs(self, t, x, u):
        return ([self.t],)

    def do_step(self, t, h, u, slopes=None):
        self.t = t + h

    def output_derivatives(self, port):
        return [math.nan]


class Receiver(Block):
    """Takes input slopes and records them."""

    inputs = (Port("u"),)
    outputs = (Port("y", depends_on=()),)
    cosim, sample_time, accepts_input_slopes = True, H, True

    def start(self, t0):
        self.slopes = []

    def compute_outputs(self, t, x, u):
        return ([0.0],)

    def do_step(self, t, h, u, slopes=None):
        self.slopes.append(slopes)


def _linear(source, caplog):
    """The source feeding a receiver, linear extrapolation (Jacobi: the extrapolated end values are used)."""
    d = Diagram()
    d.add("src", source)
    rec = d.add("rec", Receiver())
    d.connect("src.y", "rec.u")
    with caplog.at_level(logging.WARNING, logger="diagrams.engine.cosim"):
        return rec, simulate(d, 0.5, H, extrapolation="linear", coupling="jacobi")


def test_nan_output_derivatives_make_the_receiver_hold_that_input_and_are_said_once(caplog):
    rec, res = _linear(Source(), caplog)
    assert rec.slopes == [[None]] * 5  # held, never NaN
    said = [r.getMessage() for r in caplog.records]
    assert len(said) == 2  # once per run each, over five steps
    assert said[0] == ("Source 'src': output derivatives of 'y' at t = 0 s are not finite ([nan]); the inputs fed "
                       "from them are held over that step (said once per run)")
    assert said[1] == ("Receiver 'rec': the slope of input 'u' over the step from t = 0 s is not finite ([nan]); "
                       "that input is held over the step (said once per run)")
    assert all(r.levelno == logging.WARNING for r in caplog.records)
    assert res["src.y"][-1, 0] == pytest.approx(0.5)


class Ramp(Source):
    """Finite output derivatives: the receiver gets them as slopes."""

    def output_derivatives(self, port):
        return [1.0]


def test_finite_output_derivatives_are_passed_on_and_nothing_is_said(caplog):
    rec, _ = _linear(Ramp(), caplog)
    assert [s[0][0] for s in rec.slopes] == pytest.approx([1.0] * 5)
    assert not caplog.records
