"""The FMU loads, validates and simulates in fmpy, and its outputs are the
core's, run directly from Rust on the same inputs."""

import subprocess
import sys

import numpy as np
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

from rotorbed_fmu import FMU, REAL_OUTPUTS, RPM, Slave, model_description, ramp, reference, variables


def test_fmpy_validate_finds_no_problem():
    assert validate_fmu(str(FMU)) == []
    out = subprocess.run([sys.executable, "-m", "fmpy.command_line", "validate", str(FMU)],
                         capture_output=True, text=True)
    if out.returncode != 0 or "No problems found" not in out.stdout:
        # Older fmpy has no `fmpy.command_line`: use the console script.
        out = subprocess.run([str(__import__("pathlib").Path(sys.executable).parent / "fmpy"), "validate", str(FMU)],
                             capture_output=True, text=True)
    assert "No problems found" in out.stdout, out.stdout + out.stderr


def test_interface_is_spec_section_8():
    v = variables()
    assert v["speed"].causality == "input" and v["speed"].unit == "rad/s"
    assert v["speed"].declaredType is None and v["speed"].displayUnit == "rpm"
    for name in REAL_OUTPUTS:
        assert v[name].causality == "output" and v[name].type == "Real"
    assert v["rub.contact"].type == "Boolean" and v["rub.contact"].causality == "output"
    assert v["rub.normal_force"].unit == "N" and v["rotor_angle"].unit == "rad"
    md = model_description()
    cs = md.coSimulation
    assert cs.canHandleVariableCommunicationStepSize and cs.canGetAndSetFMUstate and cs.canSerializeFMUstate
    assert float(md.defaultExperiment.stopTime) == 10.0
    assert [c.name for c in md.logCategories] == [
        "logEvents", "logStatusWarning", "logStatusDiscard", "logStatusError", "logStatusFatal", "logAll"]
    # Every parameter of the core's table (25 Real, 3 Boolean) is there.
    assert sum(1 for x in md.modelVariables if x.causality == "parameter") == 28


def test_fmpy_simulate_cli_runs():
    out = subprocess.run([str(__import__("pathlib").Path(sys.executable).parent / "fmpy"), "simulate", str(FMU),
                          "--stop-time", "1"], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr


def test_simulate_fmu_runup_matches_the_core():
    """simulate_fmu with a 0 -> 10000 rpm ramp as input= (2 s, 1 ms steps),
    against the core stepped directly with the same (interval, speed)s."""
    top, stop = 10000 * RPM, 2.0
    signal = np.array([(0.0, 0.0), (stop, top)], dtype=[("time", np.float64), ("speed", np.float64)])
    res = simulate_fmu(str(FMU), stop_time=stop, output_interval=1e-3, input=signal,
                       output=REAL_OUTPUTS + ["rub.contact", "speed"])
    assert len(res) == 2001
    fmu = np.column_stack([res[n] for n in REAL_OUTPUTS] + [res["rub.contact"].astype(float)])
    assert np.all(np.isfinite(fmu))
    assert 0.999 * top < res["speed"][-1] <= top  # the input at the last communication point
    # Row k holds the outputs after the step from t[k-1] to t[k], whose
    # target speed was the input fmpy set at t[k-1] (recorded in row k).
    t, w = res["time"], res["speed"]
    steps = [(t[k] - t[k - 1], w[k]) for k in range(1, len(t))]
    ref = reference(steps)
    np.testing.assert_allclose(fmu, ref, rtol=1e-12, atol=0)
    assert np.array_equal(fmu, ref), "same stepper: expected bit-identical outputs"
    # Both faults are active on the way up: the disc rubs somewhere.
    assert res["rub.contact"].any() and res["rub.normal_force"].max() > 0


def test_low_level_run_matches_the_core_with_other_parameters():
    params = {"unbalance": 200e-6, "rub.friction": 0.2, "pedestal.mass": 1.5}
    steps = ramp(1500, h=1e-3, duration=1.0) + [(2.5e-4, 10000 * RPM)] * 40 + [(3e-3, 9000 * RPM)] * 50
    s = Slave().initialize(reals=params, bools={"looseness.enabled": True})
    fmu = s.run(steps)
    s.free()
    ref = reference(steps, params=list(params.items()) + [("looseness.enabled", True)])
    assert np.array_equal(fmu, ref)
