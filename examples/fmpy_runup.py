#!/usr/bin/env python3
"""Run-up of the rotorbed FMU in fmpy: 0 -> 10000 rpm in 10 s with both
faults, then a waterfall of disc 2's horizontal response and an orbit of
disc 2 at the top speed, saved as PNG.

The speed set before each step is the speed at the step's start (FMI 2.0);
with its derivative (fmi2SetRealInputDerivatives, order 1) the FMU ramps it
over the step, so the run-up is a true linear ramp at any communication
step. fmpy's simulate_fmu holds inputs over a step, so this example drives
the FMU with fmpy's low-level API.

    cargo xtask fmu
    .venv/bin/python examples/fmpy_runup.py [--fmu target/fmu/rotorbed.fmu] [--out out/]
"""

import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from fmpy import extract, read_model_description  # noqa: E402
from fmpy.fmi2 import FMU2Slave  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]
RPM = np.pi / 30.0


def run(fmu, duration, dwell, top, h):
    """The FMU stepped by h from 0 to duration + dwell: at each communication
    point the speed of the ramp 0 -> top over `duration` and its slope."""
    md = read_model_description(fmu)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    names = ["disc2.x", "disc2.y", "rub.normal_force"]
    slave = FMU2Slave(guid=md.guid, unzipDirectory=extract(fmu), modelIdentifier=md.coSimulation.modelIdentifier,
                      instanceName="runup")
    slave.instantiate()
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    slave.exitInitializationMode()
    n = int(round((duration + dwell) / h))
    rows = []
    rate = top / duration
    for k in range(n + 1):
        t = k * h
        speed, slope = (rate * t, rate) if t < duration else (top, 0.0)
        rows.append([t, speed] + slave.getReal([vr[m] for m in names]) + [float(slave.getBoolean([vr["rub.contact"]])[0])])
        if k == n:
            break
        slave.setReal([vr["speed"]], [speed])
        slave.setRealInputDerivatives([vr["speed"]], [1], [slope])
        slave.doStep(currentCommunicationPoint=t, communicationStepSize=h)
    slave.terminate()
    slave.freeInstance()
    data = np.array(rows)
    return {name: data[:, i] for i, name in enumerate(["time", "speed"] + names + ["rub.contact"])}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fmu", default=str(ROOT / "target" / "fmu" / "rotorbed.fmu"))
    ap.add_argument("--out", default=str(ROOT / "out"))
    ap.add_argument("--duration", type=float, default=10.0, help="run-up time, s")
    ap.add_argument("--top", type=float, default=10000.0, help="final speed, rpm")
    ap.add_argument("--dwell", type=float, default=0.5, help="time at the final speed, s")
    ap.add_argument("--interval", type=float, default=2.5e-4, help="communication step, s")
    a = ap.parse_args()
    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)

    res = run(a.fmu, a.duration, a.dwell, a.top * RPM, a.interval)
    t, w, x, y = res["time"], res["speed"], res["disc2.x"], res["disc2.y"]
    print(f"{len(t)} points, max rub force {res['rub.normal_force'].max():.3g} N, "
          f"in contact {100 * res['rub.contact'].mean():.1f} % of the time")

    # Waterfall: spectra of disc 2's x over half-overlapping windows of the run-up.
    n = int(round(0.2 / a.interval))  # 0.2 s windows: 5 Hz resolution
    starts = range(0, int(np.searchsorted(t, a.duration)) - n, n // 2)
    freqs = np.fft.rfftfreq(n, a.interval)
    keep = freqs <= 600.0
    fig = plt.figure(figsize=(9, 7))
    ax = fig.add_subplot(projection="3d")
    for s in starts:
        seg = x[s:s + n] - x[s:s + n].mean()
        amp = 2.0 * np.abs(np.fft.rfft(seg * np.hanning(n))) / (0.5 * n)
        rpm = w[s + n // 2] / RPM
        ax.plot(freqs[keep], np.full(keep.sum(), rpm), amp[keep] * 1e6, lw=0.7, color="tab:blue")
    ax.set_xlabel("frequency, Hz")
    ax.set_ylabel("speed, rpm")
    ax.set_zlabel("disc 2 x amplitude, µm")
    ax.set_title("Run-up waterfall of disc 2 (rub and looseness)")
    fig.tight_layout()
    fig.savefig(out / "fmpy_waterfall.png", dpi=120)
    plt.close(fig)

    # Orbit of disc 2 over the second half of the dwell at the top speed.
    m = t >= a.duration + 0.5 * a.dwell
    fig, ax = plt.subplots(figsize=(6, 6))
    ax.plot(x[m] * 1e6, y[m] * 1e6, lw=0.8)
    ax.set_aspect("equal")
    ax.set_xlabel("disc 2 x, µm")
    ax.set_ylabel("disc 2 y, µm")
    ax.set_title(f"Orbit of disc 2 at {a.top:.0f} rpm")
    fig.tight_layout()
    fig.savefig(out / "fmpy_orbit.png", dpi=120)
    plt.close(fig)
    print(f"wrote {out / 'fmpy_waterfall.png'} and {out / 'fmpy_orbit.png'}")


if __name__ == "__main__":
    main()
