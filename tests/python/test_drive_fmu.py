"""The drive FMU (target/fmu/rotorbed_drive.fmu: the rotorbed-drive crate
over the generic FMI 2.0 shell): fmpy's validation, its interface, the load
input held or ramped with its derivative (the drive's momentum balance over
every step, from its outputs), a bad parameter named, and the speed
following the set-point ramp with the closed loop's lag."""

import pathlib
import subprocess
import sys

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave

from rotorbed_fmu import RPM, TARGET

DRIVE = TARGET / "fmu" / "rotorbed_drive.fmu"
FMPY = str(pathlib.Path(sys.executable).parent / "fmpy")


def variables():
    return {v.name: v for v in read_model_description(str(DRIVE)).modelVariables}


def slave(**parameters):
    md = read_model_description(str(DRIVE))
    f = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(DRIVE)), modelIdentifier="rotorbed_drive",
                  instanceName="drive")
    f.instantiate()
    f.setupExperiment(startTime=0.0)
    v = variables()
    for name, value in parameters.items():
        f.setReal([v[name].valueReference], [value])
    return f


def test_fmpy_validate_finds_no_problem():
    out = subprocess.run([FMPY, "validate", str(DRIVE)], capture_output=True, text=True)
    assert out.returncode == 0 and "No problems found" in out.stdout, out.stdout + out.stderr


def test_interface():
    v = variables()
    md = read_model_description(str(DRIVE))
    assert md.coSimulation.modelIdentifier == "rotorbed_drive" and md.coSimulation.canInterpolateInputs
    assert v["load_torque"].causality == "input" and v["load_torque"].unit == "N.m" and v["load_torque"].start == "0.0"
    outputs = {"speed": "rad/s", "angle": "rad", "current": "A", "voltage": "V", "torque": "N.m",
               "torque_mean": "N.m", "speed_setpoint": "rad/s"}
    for name, unit in outputs.items():
        assert v[name].causality == "output" and v[name].unit == unit, name
    assert v["voltage_limited"].type == "Boolean" and v["voltage_limited"].causality == "output"
    parameters = [n for n, x in v.items() if x.causality == "parameter"]
    assert parameters == ["motor.inertia", "motor.friction", "motor.resistance", "motor.inductance",
                          "motor.constant", "controller.kp", "controller.ki", "supply.voltage", "setpoint.initial",
                          "setpoint.final", "setpoint.start_time", "setpoint.ramp_time", "solver.time_step"]
    assert float(v["motor.inertia"].start) == 1.5e-3 and float(v["supply.voltage"].start) == 48.0


def test_the_momentum_balances_over_held_and_ramped_loads():
    """J Δω = (torque_mean − mean load) h − b Δθ over every step, the load
    held (mean L) or ramped with its derivative (mean L + L̇ h/2), through the
    voltage limit of a fast set-point."""
    f = slave(**{"setpoint.ramp_time": 0.05})
    f.enterInitializationMode()
    f.exitInitializationMode()
    v = variables()
    vr = lambda n: v[n].valueReference  # noqa: E731
    J, b = float(v["motor.inertia"].start), float(v["motor.friction"].start)
    rng = np.random.default_rng(12)
    t, limited = 0.0, 0
    w0, th0 = f.getReal([vr("speed"), vr("angle")])
    for k in range(400):
        h = float(rng.choice([1e-4, 5e-4, 1.3e-3]))
        load, rate = float(rng.uniform(-0.05, 0.3)), float(rng.uniform(-20, 20)) if k % 2 else 0.0
        f.setReal([vr("load_torque")], [load])
        f.setRealInputDerivatives([vr("load_torque")], [1], [rate])
        f.doStep(t, h)
        t += h
        w1, th1, tm = f.getReal([vr("speed"), vr("angle"), vr("torque_mean")])
        limited += f.getBoolean([vr("voltage_limited")])[0]
        lhs, rhs = J * (w1 - w0), (tm - (load + 0.5 * rate * h)) * h - b * (th1 - th0)
        # To the rounding of the speed and angle the difference is taken of.
        scale = J * abs(w1) + b * abs(th1) + (abs(tm) + abs(load)) * h
        assert abs(lhs - rhs) < 1e-13 * scale, (k, lhs, rhs)
        w0, th0 = w1, th1
    assert limited > 10  # the supply limit was met
    f.terminate()
    f.freeInstance()


def test_a_bad_parameter_is_named():
    f = slave(**{"motor.inertia": -1.0})
    f.enterInitializationMode()
    with pytest.raises(FMICallException):
        f.exitInitializationMode()
    f.freeInstance()


def test_the_speed_follows_the_setpoint_ramp_with_the_loops_lag():
    """The default ramp (1047 rad/s in 10 s) without load: after the start
    the speed trails the set-point by α τ, τ = 20 ms the closed loop's time
    constant, to the armature's 1 ms (L/R) on top."""
    r = simulate_fmu(str(DRIVE), stop_time=0.5, output_interval=1e-3, output=["speed", "speed_setpoint"])
    alpha, tau = 10000 * RPM / 10.0, 0.02
    lag = (r["speed_setpoint"] - r["speed"])[r["time"] > 0.3]
    assert np.all(np.abs(lag - alpha * tau) < 0.06 * alpha * tau), (lag.min(), lag.max(), alpha * tau)
