"""Out-of-order calls, bad arguments and bad values: fmi2Error with a log
message naming the cause, never a crash; the process (and, after
fmi2Reset, the instance) lives on."""

import math

import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2Discard, fmi2Error, fmi2LastSuccessfulTime, fmi2Terminated

from rotorbed_fmu import REAL_OUTPUTS, RPM, Slave, model_description, vr


def refused(slave, call, *words):
    """`call` raises fmi2Error and logs one error naming every word."""
    n = len(slave.errors())
    with pytest.raises(FMICallException) as e:
        call()
    assert e.value.status == fmi2Error
    new = slave.errors()[n:]
    assert len(new) == 1, new
    for w in words:
        assert w in new[0], new[0]
    return new[0]


def lives_on(slave):
    """After fmi2Reset the instance simulates again."""
    slave.fmu.reset()
    slave.initialize()
    out = slave.step(1e-3, 1000 * RPM)
    assert all(math.isfinite(v) for v in out)


@pytest.fixture
def slave():
    s = Slave()
    yield s
    s.free()


def test_out_of_order_calls(slave):
    f = slave.fmu
    refused(slave, lambda: f.doStep(0.0, 1e-3), "fmi2DoStep", "Instantiated")
    lives_on(slave)
    f.reset()
    refused(slave, lambda: f.exitInitializationMode(), "fmi2ExitInitializationMode", "Instantiated")
    f.reset()
    refused(slave, lambda: f.getReal([vr("disc1.x")]), "fmi2GetReal", "Instantiated")
    f.reset()
    refused(slave, lambda: f.terminate(), "fmi2Terminate")
    f.reset()
    slave.initialize()
    refused(slave, lambda: f.setReal([vr("bearing.clearance")], [1e-3]), "bearing.clearance", "fixed parameter")
    # In the error mode, everything but reset/free/set-state is refused.
    refused(slave, lambda: f.doStep(0.0, 1e-3), "fmi2DoStep", "Error")
    f.reset()
    slave.initialize()
    refused(slave, lambda: f.setupExperiment(startTime=0.0), "fmi2SetupExperiment")
    f.reset()
    slave.initialize()
    f.terminate()
    refused(slave, lambda: f.doStep(0.0, 1e-3), "fmi2DoStep", "Terminated")
    lives_on(slave)


def test_wrong_communication_point_is_refused(slave):
    slave.initialize()
    slave.step(1e-3, 100.0)
    refused(slave, lambda: slave.fmu.doStep(0.5, 1e-3), "currentCommunicationPoint")
    lives_on(slave)


@pytest.mark.parametrize("h", [0.0, -1e-3, math.nan, math.inf])
def test_bad_communication_step_is_refused(slave, h):
    slave.initialize()
    refused(slave, lambda: slave.fmu.doStep(0.0, h), "fmi2DoStep", "communication step size")
    lives_on(slave)


@pytest.mark.parametrize("w", [math.nan, math.inf, -math.inf])
def test_bad_speed_is_refused(slave, w):
    slave.initialize()
    refused(slave, lambda: slave.fmu.setReal([vr("speed")], [w]), "speed", "not finite")
    lives_on(slave)


def test_outputs_and_unknown_references_cannot_be_set(slave):
    slave.initialize()
    refused(slave, lambda: slave.fmu.setReal([vr("disc1.x")], [0.0]), "disc1.x", "output")
    slave.fmu.reset()
    slave.initialize()
    refused(slave, lambda: slave.fmu.getReal([9999]), "value reference 9999")
    slave.fmu.reset()
    slave.initialize()
    refused(slave, lambda: slave.fmu.setBoolean([vr("rub.contact")], [True]), "rub.contact")
    lives_on(slave)


# A value each parameter refuses besides NaN (from the core's requirements).
SPECIFIC = {
    "unbalance": -1e-6, "bearing.length": 0.0, "bearing.diameter": -0.02, "bearing.clearance": 0.0,
    "bearing.viscosity": -0.04, "bearing.wall_stiffness": 0.0, "rub.clearance": -1e-4, "rub.stiffness": 0.0,
    "rub.friction": -0.1, "rub.tolerance": 0.0, "rub.casing_reference_speed": math.inf, "rub.casing_x": math.inf,
    "rub.casing_y": -math.inf, "looseness.foundation_stiffness": 0.0, "looseness.bolt_stiffness": -1.0,
    "looseness.gap": -1e-6, "pedestal.mass": -1.0, "pedestal.damping": -1.0, "rayleigh.xi1": 1.0,
    "rayleigh.xi2": -0.01, "gravity": math.inf, "initial_speed": math.nan, "solver.time_step": 0.0,
    "solver.newmark_beta": 0.2, "solver.newmark_gamma": 0.4,
    "monitor.window": 7.0, "alarm.delay": 0.0, "alarm.hysteresis": 1.0, "alarm.direct.alert": -1e-6,
    "alarm.direct.danger": -1e-6, "alarm.one_x.alert": math.inf, "alarm.one_x.danger": -1.0,
}


def real_parameters():
    return [v.name for v in model_description().modelVariables if v.causality == "parameter" and v.type == "Real"]


def test_every_real_parameter_is_covered():
    assert sorted(real_parameters()) == sorted(SPECIFIC)


@pytest.mark.parametrize("name", sorted(SPECIFIC))
def test_bad_parameter_value_is_refused_naming_it(slave, name):
    for bad in (math.nan, SPECIFIC[name]):
        f = slave.fmu
        f.setupExperiment(startTime=0.0)
        f.enterInitializationMode()
        f.setReal([vr(name)], [bad])  # accepted here, checked at exit
        msg = refused(slave, lambda: f.exitInitializationMode(), "fmi2ExitInitializationMode", f"`{name}`")
        assert "invalid" in msg
        f.reset()
    lives_on(slave)


def test_unsupported_functions_return_error_and_say_why(slave):
    slave.initialize()
    f = slave.fmu
    calls = [
        (lambda: f.getDirectionalDerivative([vr("disc1.x")], [vr("speed")], [1.0]), "fmi2GetDirectionalDerivative"),
        (lambda: f.getRealOutputDerivatives([vr("disc1.x")], [1]), "fmi2GetRealOutputDerivatives"),
        (lambda: f.cancelStep(), "fmi2CancelStep"),
        (lambda: f.getStatus(0), "fmi2GetStatus"),
        (lambda: f.getIntegerStatus(0), "fmi2GetIntegerStatus"),
        (lambda: f.getStringStatus(0), "fmi2GetStringStatus"),
        (lambda: f.getInteger([0]), "fmi2GetInteger"),
        (lambda: f.setString([0], ["x"]), "fmi2SetString"),
    ]
    for call, name in calls:
        f.reset()
        slave.initialize()
        refused(slave, call, name)
    lives_on(slave)


def test_unknown_log_category_is_refused(slave):
    refused(slave, lambda: slave.fmu.setDebugLogging(True, ["noSuchCategory"]), "noSuchCategory", "logEvents")
    lives_on(slave)


def test_logging_follows_categories():
    s = Slave(logging_on=True)
    s.initialize()
    assert any(c == "logEvents" and "fmi2ExitInitializationMode" in m for _, c, m in s.log)
    s.fmu.setDebugLogging(False, [])
    n = len(s.log)
    s.fmu.reset()
    s.initialize()
    assert len(s.log) == n  # events off
    s.fmu.setDebugLogging(True, ["logEvents"])
    s.fmu.terminate()
    assert s.log[-1][1] == "logEvents" and "fmi2Terminate" in s.log[-1][2]
    s.free()


def test_wrong_guid_is_refused_with_a_message():
    from fmpy.fmi2 import FMU2Slave

    from rotorbed_fmu import unzipped

    s = Slave()  # only for its logger callbacks
    other = FMU2Slave(guid="{not-this-one}", unzipDirectory=unzipped(), modelIdentifier="rotorbed", instanceName="x")
    with pytest.raises(Exception, match="Failed to instantiate"):
        other.instantiate(callbacks=s._callbacks)
    assert any("GUID" in m for m in s.errors())
    s.free()


def test_initial_outputs_in_initialization_mode(slave):
    f = slave.fmu
    f.setupExperiment(startTime=0.0)
    f.enterInitializationMode()
    x = f.getReal([vr(n) for n in REAL_OUTPUTS])
    f.exitInitializationMode()
    assert x == f.getReal([vr(n) for n in REAL_OUTPUTS])


def test_solver_failure_discards_the_step_and_keeps_the_state(slave):
    """A speed the solver cannot follow (a jump from 1000 rpm to 1e9 rad/s)
    gives fmi2Discard, not fmi2Error, with the reason logged
    under logStatusDiscard; time, outputs and state stay as they were. The
    instance is then in StepFailed (FMI 2.0): a further step is refused
    until a saved state is restored; the retried step continues bit for bit
    as if the failed one had never been asked for."""
    slave.initialize()
    before = slave.step(1e-3, 1000 * RPM)
    saved = slave.fmu.getFMUstate()
    t = slave.time
    slave.fmu.setReal([vr("speed")], [1e9])
    with pytest.raises(FMICallException) as e:
        slave.fmu.doStep(t, 1e-3)
    assert e.value.status == fmi2Discard
    discards = [(c, m) for s, c, m in slave.log if s == fmi2Discard]
    assert len(discards) == 1, slave.log
    assert discards[0][0] == "logStatusDiscard" and "solver failed" in discards[0][1], discards
    assert slave.errors() == []
    assert slave.fmu.getRealStatus(fmi2LastSuccessfulTime) == t
    assert not slave.fmu.getBooleanStatus(fmi2Terminated)
    assert slave.outputs() == before
    refused(slave, lambda: slave.fmu.doStep(t, 1e-3), "fmi2DoStep", "StepFailed")
    slave.fmu.setFMUstate(saved)
    slave.fmu.freeFMUstate(saved)
    after = slave.step(1e-3, 1000 * RPM)
    ref = Slave().initialize()
    ref.step(1e-3, 1000 * RPM)
    expected = ref.step(1e-3, 1000 * RPM)
    ref.free()
    assert after == expected


def test_tiny_and_huge_steps_and_speeds_give_a_status_never_a_nan():
    """Steps of 1e-300 s or 1e6 s, speeds of 1e300 rad/s: each step either
    succeeds with finite outputs, is discarded, or is refused."""
    for h, w in [(1e-300, 100.0), (5e-324, 100.0), (1e6, 100.0), (1e-3, 1e300), (1e-3, -1e300), (1e-3, 1e12)]:
        s = Slave().initialize()
        s.fmu.setReal([vr("speed")], [w])
        try:
            s.fmu.doStep(0.0, h)
            status = 0
        except FMICallException as e:
            status = e.status
        assert status in (0, 2, 3), (h, w, status)
        out = s.fmu.getReal([vr(n) for n in REAL_OUTPUTS])
        assert all(math.isfinite(x) for x in out), (h, w, out)
        if status:
            assert s.log and s.log[-1][0] == status, (h, w, s.log)
        s.free()
