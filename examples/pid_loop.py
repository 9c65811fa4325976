"""A discrete PID speed loop on a DC motor, with its plots.

The motor is a transfer function from voltage to speed, w/V = K / ((J s + b)(L s + R) + K^2); the PID
(Tustin, sampled at 10 ms) drives it to 1 rad/s within +-12 V, once with back-calculation
anti-windup and once without. Writes ``pid_loop.png`` (setpoint, speeds, commands) in the working
folder and prints each run's overshoot and 2 % settling time.

    python examples/pid_loop.py
"""

import control
import matplotlib

matplotlib.use("Agg")  # files only; remove to show the figure in a window
import matplotlib.pyplot as plt
import numpy as np

from blocks import PID, Step, TransferFunction
from diagrams import Diagram, simulate

J, b, K, R, L = 0.01, 0.1, 0.01, 1.0, 0.5  # kg m2, N m s, V s, ohm, H
MOTOR = control.tf([K], [J * L, J * R + b * L, b * R + K * K])


def speed_loop(anti_windup: str) -> Diagram:
    """Setpoint -> PID -> motor, the measured speed fed back to the PID's second input."""
    d = Diagram(f"DC motor speed loop ({anti_windup})")
    d.add("ref", Step(t_step=0.0, after=1.0, unit="rad/s"))
    d.add("pid", PID(kp=100, ki=200, kd=10, tf=0.01, c=0.0, u_min=-12, u_max=12, anti_windup=anti_windup,
                     kb=5.0, sample_time=0.01, method="tustin", input_unit="rad/s", output_unit="V"))
    d.add("motor", TransferFunction(MOTOR, input_unit="V", output_unit="rad/s"))
    d.connect("ref.y", "pid.r")
    d.connect("motor.y", "pid.y")
    d.connect("pid.u", "motor.u")
    return d


def overshoot_and_settling(t, y, target=1.0, band=0.02):
    """Overshoot in % of the target and the time after which y stays within the band."""
    outside = np.flatnonzero(np.abs(y - target) > band * abs(target))
    settling = t[outside[-1] + 1] if outside.size and outside[-1] + 1 < len(t) else t[0]
    return 100.0 * max(0.0, (y.max() - target) / target), settling


def main():
    results = {aw: simulate(speed_loop(aw), t_end=5.0, dt=1e-3) for aw in ("back-calculation", "none")}
    print(speed_loop("none"))  # blocks, ports, units, connections, sample times
    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(7, 5))
    top.plot(results["none"].time, results["none"]["ref.y"][:, 0], "k--", label="setpoint")
    for aw, res in results.items():
        speed, command = res["motor.y"][:, 0], res["pid.u"][:, 0]
        over, settle = overshoot_and_settling(res.time, speed)
        print(f"anti-windup {aw:17s}: overshoot {over:5.1f} %, settling (2 %) {settle:.2f} s")
        top.plot(res.time, speed, label=f"speed, anti-windup {aw}")
        bottom.plot(res.time, command, label=aw)
    top.set_ylabel("speed [rad/s]")
    bottom.set_ylabel("command [V]")
    bottom.set_xlabel("t [s]")
    top.legend()
    bottom.legend()
    fig.savefig("pid_loop.png", dpi=100)
    print("wrote pid_loop.png")


if __name__ == "__main__":
    main()
