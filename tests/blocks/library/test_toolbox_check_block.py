"""Every block of the control toolbox passes check_block, in each of its forms."""

import pytest

from blocks import (PID, Abs, Chirp, DeadZone, Function, Lookup1D, Lookup2D, MinMax, Pulse, Quantizer, Ramp,
                    RateLimiter, Relay, Sign, Switch, TransportDelay, WhiteNoise)
from blocks.testing import check_block

BLOCKS = {
    "PID": lambda: PID(2.0, 1.0, 0.5), "PID limits clamping": lambda: PID(2, 1, 0.5, u_min=-1, u_max=1,
                                                                          anti_windup="clamping"),
    "PID I only": lambda: PID(0.0, 1.0),
    "PID discrete tustin": lambda: PID(2, 1, 0.5, sample_time=0.1, method="tustin", anti_windup="back-calculation",
                                       u_max=1.0),
    "PID discrete backward I": lambda: PID(0.0, 1.0, sample_time=0.1, method="backward"),
    "RateLimiter": RateLimiter, "RateLimiter discrete": lambda: RateLimiter(sample_time=0.1, size=2),
    "DeadZone": DeadZone, "Quantizer": Quantizer, "Abs": lambda: Abs(2), "Sign": Sign, "Switch": Switch,
    "MinMax": MinMax, "MinMax one input": lambda: MinMax("max", 1, size=3), "Relay": Relay,
    "Lookup1D": lambda: Lookup1D([0, 1, 2], [0, 1, 4]), "Lookup2D": Lookup2D,
    "Lookup1D nearest": lambda: Lookup1D([-1, 0, 1], [[0, 1], [1, 2], [4, 5]], method="nearest"),
    "TransportDelay": lambda: TransportDelay(0.5), "Ramp": Ramp, "Pulse": Pulse, "Chirp": Chirp,
    "WhiteNoise": lambda: WhiteNoise(size=2), "Function": lambda: Function(lambda u: [u[0] ** 2]),
}


@pytest.mark.parametrize("make", BLOCKS.values(), ids=BLOCKS.keys())
def test_every_toolbox_block_passes_check_block(make):
    report = check_block(make())
    assert "contract" in report.ran and "reset" in report.ran
