"""The FMUs load, validate and simulate in fmpy, and their outputs are the
core's, run directly from Rust on the same inputs."""

import pathlib
import subprocess
import sys

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from rotorbed_fmu import FMU, FMU3, REAL_OUTPUTS, RPM, Slave, held, model_description, ramp, reference, variables

FMPY = str(pathlib.Path(sys.executable).parent / "fmpy")


@pytest.mark.parametrize("fmu", [FMU, FMU3], ids=["fmi2", "fmi3"])
def test_fmpy_validate_finds_no_problem(fmu):
    assert validate_fmu(str(fmu)) == []
    out = subprocess.run([FMPY, "validate", str(fmu)], capture_output=True, text=True)
    assert "No problems found" in out.stdout, out.stdout + out.stderr


@pytest.mark.parametrize("fmu", [FMU, FMU3], ids=["fmi2", "fmi3"])
def test_fmpy_simulate_cli_runs(fmu):
    out = subprocess.run([FMPY, "simulate", str(fmu), "--stop-time", "0.2"], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr


def test_interface_is_the_documented_one():
    v = variables()
    assert v["speed"].causality == "input" and v["speed"].unit == "rad/s"
    assert v["speed"].declaredType is None and v["speed"].displayUnit == "rpm"
    assert v["time"].causality == "independent" and v["time"].valueReference == 0
    for name in REAL_OUTPUTS:
        assert v[name].causality == "output" and v[name].type == "Real"
    assert v["rub.contact"].type == "Boolean" and v["rub.contact"].causality == "output"
    assert v["rub.normal_force"].unit == "N" and v["rotor_angle"].unit == "rad"
    assert v["drive.torque"].unit == "N.m" and v["drive.torque"].valueReference == 15
    md = model_description()
    cs = md.coSimulation
    assert cs.canHandleVariableCommunicationStepSize and cs.canGetAndSetFMUstate and cs.canSerializeFMUstate
    assert cs.canInterpolateInputs and cs.maxOutputDerivativeOrder == 0
    assert float(md.defaultExperiment.stopTime) == 10.0
    assert [c.name for c in md.logCategories] == [
        "logEvents", "logStatusWarning", "logStatusDiscard", "logStatusError", "logStatusFatal", "logAll"]
    # Every parameter of the core's table (25 Real, 3 Boolean) is there, and
    # the monitor's 8 (docs/fmu.md).
    assert sum(1 for x in md.modelVariables if x.causality == "parameter") == 28 + 8
    assert v["monitor.window"].start == "8.0" and v["alarm.direct.iso"].start == "true"
    assert v["disc2.x.one_x.phase"].unit == "rad" and v["disc2.alert"].type == "Boolean"
    # FMI 3.0: the same variables, value references and start values; unique references.
    md3 = read_model_description(str(FMU3))
    same = [(x.name, x.valueReference, x.causality, x.variability, x.start) for x in md.modelVariables]
    assert [(x.name, x.valueReference, x.causality, x.variability, x.start) for x in md3.modelVariables] == same
    assert len({x.valueReference for x in md3.modelVariables}) == len(md3.modelVariables)
    assert md3.coSimulation.canGetAndSetFMUstate and not md3.coSimulation.providesIntermediateUpdate


def test_simulate_fmu_held_runup_is_the_core_stepped_at_held_speeds():
    """simulate_fmu with a 0 -> 10000 rpm ramp as input= (2 s, 1 ms steps):
    fmpy sets the speed at each communication point, the FMU holds it over
    the step; the core stepped at those held speeds gives the same bits."""
    top, stop = 10000 * RPM, 2.0
    signal = np.array([(0.0, 0.0), (stop, top)], dtype=[("time", np.float64), ("speed", np.float64)])
    res = simulate_fmu(str(FMU), stop_time=stop, output_interval=1e-3, input=signal,
                       output=REAL_OUTPUTS + ["rub.contact", "speed"])
    assert len(res) == 2001
    fmu = np.column_stack([res[n] for n in REAL_OUTPUTS] + [res["rub.contact"].astype(float)])
    assert np.all(np.isfinite(fmu))
    # Row k holds the outputs after the step from t[k-1] to t[k], held at the
    # speed fmpy set at t[k-1] (fmpy records it with the outputs, in row k).
    t, w = res["time"], res["speed"]
    assert w[0] == w[1] == 0.0 and 0.999 * top < w[-1] <= top
    steps = [(t[k] - t[k - 1], w[k], w[k]) for k in range(1, len(t))]
    ref = reference(steps)
    assert np.array_equal(fmu, ref), "same stepper: expected bit-identical outputs"
    # Both faults are active on the way up: the disc rubs somewhere.
    assert res["rub.contact"].any() and res["rub.normal_force"].max() > 0


def test_low_level_run_matches_the_core_with_other_parameters():
    params = {"unbalance": 200e-6, "rub.friction": 0.2, "pedestal.mass": 1.5}
    steps = ramp(1500, h=1e-3, duration=1.0) + [(2.5e-4, 10000 * RPM)] * 40 + [(3e-3, 9000 * RPM)] * 50
    s = Slave().initialize(reals=params, bools={"looseness.enabled": True})
    fmu = s.run(steps)
    s.free()
    ref = reference(held(steps), params=list(params.items()) + [("looseness.enabled", True)])
    assert np.array_equal(fmu, ref)
