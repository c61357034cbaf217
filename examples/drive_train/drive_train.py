"""The rotorbed drive train: one SSP, run by two co-simulation masters.

A DC motor with a PI speed controller (target/fmu/rotorbed_drive.fmu) runs the
faulted rotor (target/fmu/rotorbed.fmu) up through its first critical speed.
`SystemStructure.ssd` connects drive.speed -> rotorbed.speed and
rotorbed.drive.torque -> drive.load_torque and binds a few parameters. The
script packs it with both FMUs into one `.ssp`, runs it with

* fmpy (`fmpy.ssp.simulate_ssp`) and
* libcosim (`libcosimpy`: the Open Simulation Platform's engine,
  `CosimExecution.from_ssp_file`, times in integer nanoseconds),

writes each master's trace as CSV and draws speed, torque and the disc-2
orbit of both. What each master does, and why their traces differ by the
response to one step of load, is in docs/cosim.md ("The drive train").

    cargo xtask fmu
    .venv/bin/python examples/drive_train/drive_train.py [--stop-time 6] [--out out/drive_train]

Both masters step every FMU and then pass the values (Jacobi), with the SSD's
fixed step: each FMU sees the other's outputs one step late.
"""

import argparse
import csv
import os
import sys
import time
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
SSD = HERE / "SystemStructure.ssd"
FMUS = {"rotorbed": "rotorbed.fmu", "drive": "rotorbed_drive.fmu"}

NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
    "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations",
}

# The traces, per master: the value of each variable after each step, and
# the inputs each FMU used during that step.
COLUMNS = [
    "time",  # end of the step, s
    "drive.speed", "drive.angle", "drive.current", "drive.voltage", "drive.torque_mean", "drive.speed_setpoint",
    "drive.load_torque",  # the load the drive used during the step
    "rotorbed.speed",  # the speed the rotor was held at during the step
    "rotorbed.drive.torque", "rotorbed.disc2.x", "rotorbed.disc2.y", "rotorbed.rub.normal_force",
    "rotorbed.rotor_angle",
]


def fmu_dir():
    target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    return target / "fmu"


def build_ssp(path, fmus=None):
    """Packs SystemStructure.ssd and the two FMUs into the archive `path`
    (the FMUs from target/fmu unless `fmus` maps component names to files)."""
    fmus = fmus or {name: fmu_dir() / file for name, file in FMUS.items()}
    for f in fmus.values():
        if not Path(f).exists():
            sys.exit(f"{f} is missing: run `cargo xtask fmu` first")
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        z.write(SSD, "SystemStructure.ssd")
        for name, file in FMUS.items():
            z.write(fmus[name], f"resources/{file}")
    return path


def experiment(ssd=SSD):
    """The SSD's default experiment: (start, stop, step) in s, the step from
    its osp:FixedStepAlgorithm annotation."""
    root = ET.parse(ssd).getroot()
    e = root.find("ssd:DefaultExperiment", NS)
    step = e.find(".//osp:FixedStepAlgorithm", NS).get("baseStepSize")
    return float(e.get("startTime", "0")), float(e.get("stopTime")), float(step)


def bindings(ssd=SSD):
    """The SSD's parameter bindings: {component: {parameter: value}}, Reals
    as floats and Booleans as bools."""
    root = ET.parse(ssd).getroot()
    out = {}
    for comp in root.iter(f"{{{NS['ssd']}}}Component"):
        values = out.setdefault(comp.get("name"), {})
        for p in comp.iter(f"{{{NS['ssv']}}}Parameter"):
            if (r := p.find("ssv:Real", NS)) is not None:
                values[p.get("name")] = float(r.get("value"))
            elif (b := p.find("ssv:Boolean", NS)) is not None:
                values[p.get("name")] = b.get("value") in ("true", "1")
            else:
                raise ValueError(f"{comp.get('name')}.{p.get('name')}: only Real and Boolean bindings here")
    return out


def fmpy_parameter_set(ssd=SSD):
    """fmpy's simulate_ssp does not apply the SSD's parameter bindings: the
    same values as a parameter set, named `component.parameter`. Booleans go
    as 1.0/0.0 (fmpy sets a Boolean to `value != 0.0`, so the string "false"
    would be true)."""
    from fmpy.ssp.ssd import Parameter, ParameterSet

    ps = ParameterSet(name="bindings")
    for comp, values in bindings(ssd).items():
        for name, v in values.items():
            kind = "Boolean" if isinstance(v, bool) else "Real"
            ps.parameters.append(Parameter(name=f"{comp}.{name}", type=kind, value=float(v)))
    return ps


def run_fmpy(ssp, stop_time, step):
    """fmpy's master: the traces (COLUMNS) as arrays. fmpy labels each row
    with the step's start time though it holds the values after the step: the
    time here is the step's end. Its connections start at 0, so the drive's
    first step sees no load. It adds the step to its time, so the number of
    steps is that of its loop `while time < stop_time`."""
    from fmpy.ssp.simulation import simulate_ssp

    r = simulate_ssp(str(ssp), stop_time=stop_time, step_size=step, parameter_set=fmpy_parameter_set())
    n = len(r)
    out = {c: np.asarray(r[c], dtype=float) for c in COLUMNS if c in r.dtype.names}
    out["time"] = np.asarray(r["time"]) + step
    # Row k holds the connections after step k: the inputs of step k + 1.
    for used, source in [("drive.load_torque", "rotorbed.drive.torque"), ("rotorbed.speed", "drive.speed")]:
        out[used] = np.concatenate([[0.0], np.asarray(r[source])[: n - 1]])
    return out


def run_libcosim(ssp, stop_time, step):
    """libcosim's master (fixed step, from the SSD's annotation): the traces
    (COLUMNS) as arrays, read after every step with a last-value observer.
    Its time is integer nanoseconds; it initialises the connections with the
    outputs after the initialisation, so the drive's first step sees the
    rotor's torque at rest."""
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    # The FMI Library bundled with libcosimpy 0.0.6 reports an error for an
    # `independent` variable without a start value, which FMI 2.0 requires
    # (modelon-community/fmi-library#21, fixed upstream in 2024); loading goes
    # on. Quiet while loading, warnings after.
    log_output_level(CosimLogLevel.FATAL)
    ex = CosimExecution.from_ssp_file(str(ssp))
    log_output_level(CosimLogLevel.WARNING)
    observer = CosimObserver.create_last_value()
    ex.add_observer(observer)
    index = {name: ex.slave_index_from_instance_name(name) for name in FMUS}
    refs = {name: {v.name.decode(): v.reference for v in ex.slave_variables(i)} for name, i in index.items()}
    columns = [c for c in COLUMNS if c != "time"]
    where = {}
    for c in columns:
        comp, var = c.split(".", 1)
        where.setdefault(comp, []).append((c, refs[comp][var]))
    step_ns = round(step * 1e9)
    n = round(stop_time * 1e9) // step_ns
    out = {c: np.empty(n) for c in COLUMNS}
    for k in range(n):
        assert ex.step(), f"libcosim failed at step {k + 1}"
        out["time"][k] = ex.status().current_time * 1e-9
        for comp, cols in where.items():
            values = observer.last_real_values(index[comp], [r for _, r in cols])
            for (c, _), v in zip(cols, values):
                out[c][k] = v
    return out


def write_csv(path, trace):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(COLUMNS)
        for row in zip(*(trace[c] for c in COLUMNS)):
            w.writerow([repr(float(x)) for x in row])


def drive_balance(trace, step, inertia, friction):
    """The drive's angular-momentum balance over the run, from its outputs:
    J Δω against Σ (torque_mean − load) h − b Δθ, with the load each step
    used. Returns (J Δω, right-hand side, scale of the terms), N·m·s."""
    w, th = trace["drive.speed"], trace["drive.angle"]
    # The drive starts at rest (speed 0, angle 0: its set-point starts at 0).
    impulse = np.sum((trace["drive.torque_mean"] - trace["drive.load_torque"]) * step)
    lhs, rhs = inertia * w[-1], impulse - friction * th[-1]
    scale = np.sum(np.abs(trace["drive.torque_mean"]) + np.abs(trace["drive.load_torque"])) * step
    return lhs, rhs, scale


def plot(traces, path, rpm=30 / np.pi):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(1, 3, figsize=(16, 4.8), gridspec_kw={"width_ratios": [1.2, 1.2, 1]})
    styles = {"fmpy": dict(lw=1.6), "libcosim": dict(lw=0.8, ls="--")}
    for name, t in traces.items():
        s = styles.get(name, {})
        ax[0].plot(t["time"], t["drive.speed"] * rpm, label=f"drive.speed ({name})", **s)
        ax[1].plot(t["time"], t["rotorbed.drive.torque"] * 1e3, label=f"rotorbed.drive.torque ({name})", **s)
        ax[1].plot(t["time"], t["drive.torque_mean"] * 1e3, label=f"drive.torque_mean ({name})", alpha=0.7, **s)
        ax[2].plot(t["rotorbed.disc2.x"] * 1e6, t["rotorbed.disc2.y"] * 1e6, label=name, **s)
    first = next(iter(traces.values()))
    ax[0].plot(first["time"], first["drive.speed_setpoint"] * rpm, "k:", lw=1, label="set-point")
    ax[0].set(xlabel="time (s)", ylabel="speed (rpm)", title="Speed")
    ax[1].set(xlabel="time (s)", ylabel="torque (mN·m)", title="Torque: the rotor's need and the motor's")
    ax[2].set(xlabel="x (µm)", ylabel="y (µm)", title="Disc 2 orbit", aspect="equal")
    for a in ax:
        a.grid(alpha=0.3)
        a.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv=None):
    start, stop, step = experiment()
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--stop-time", type=float, default=stop, help=f"s (the SSD's: {stop})")
    ap.add_argument("--out", default=str(ROOT / "out" / "drive_train"), help="folder for the .ssp, CSVs and PNG")
    a = ap.parse_args(argv)
    out = Path(a.out)
    ssp = build_ssp(out / "drive_train.ssp")
    traces = {}
    for name, run in [("fmpy", run_fmpy), ("libcosim", run_libcosim)]:
        started = time.perf_counter()
        traces[name] = run(ssp, a.stop_time, step)
        print(f"{name}: {len(traces[name]['time'])} steps in {time.perf_counter() - started:.1f} s")
        write_csv(out / f"{name}.csv", traces[name])
    n = min(len(t["time"]) for t in traces.values())
    f, c = traces["fmpy"], traces["libcosim"]
    assert np.array_equal(f["time"][:n].round(9), c["time"][:n].round(9)), "the masters' steps differ"
    dw = np.abs(f["drive.speed"][:n] - c["drive.speed"][:n])
    print(f"{n} steps of {step} s; the masters' drive speeds differ by at most {dw.max():.3e} rad/s "
          f"(step {dw.argmax() + 1}: the first step's load, 0 in fmpy, {c['drive.load_torque'][0]:.6e} N·m in libcosim)")
    from fmpy import read_model_description

    md = {v.name: v for v in read_model_description(str(fmu_dir() / FMUS["drive"])).modelVariables}
    bound = bindings()["drive"]
    inertia, friction = (bound.get(p, float(md[p].start)) for p in ("motor.inertia", "motor.friction"))
    for name, t in traces.items():
        lhs, rhs, scale = drive_balance(t, step, inertia, friction)
        print(f"{name}: drive momentum J Δω = {lhs:.9e} N·m·s, ∫(k i − load) dt − b Δθ = {rhs:.9e} "
              f"(relative {abs(lhs - rhs) / scale:.1e})")
    rpm, t = 30 / np.pi, c
    touch = np.flatnonzero(t["rotorbed.rub.normal_force"] > 0)
    if len(touch):
        print(f"disc 2 first touches the casing at {t['time'][touch[0]]:.3f} s, "
              f"{t['drive.speed'][touch[0]] * rpm:.0f} rpm")
    supply = bindings()["drive"].get("supply.voltage", float(md["supply.voltage"].start))
    limited = np.flatnonzero(np.abs(t["drive.voltage"]) >= supply * (1 - 1e-12))
    if len(limited):
        print(f"the motor reaches its {supply:g} V supply at {t['time'][limited[0]]:.3f} s, "
              f"{t['drive.speed'][limited[0]] * rpm:.0f} rpm")
    print(f"at {t['time'][-1]:.3f} s: {t['drive.speed'][-1] * rpm:.0f} rpm (set-point "
          f"{t['drive.speed_setpoint'][-1] * rpm:.0f} rpm), the rotor takes {t['rotorbed.drive.torque'][-1]:.3f} N·m, "
          f"the motor {t['drive.current'][-1]:.1f} A")
    plot(traces, out / "drive_train.png")
    print(f"wrote {ssp}, {out / 'fmpy.csv'}, {out / 'libcosim.csv'}, {out / 'drive_train.png'}")


if __name__ == "__main__":
    main()
