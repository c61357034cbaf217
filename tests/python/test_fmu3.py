"""The FMI 3.0 FMU: simulated by fmpy, equal to the FMI 2.0 FMU bit for bit
on the same input (held over each step, as FMI 3.0 defines it), with FMU
states, modes and errors of FMI 3.0."""

from ctypes import c_double, c_uint32

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi3 import FMU3Slave, fmi3Discard, fmi3Error

from rotorbed_fmu import FMU, FMU3, REAL_OUTPUTS, RPM, Slave, ramp

OUTPUTS = REAL_OUTPUTS + ["rub.contact"]
_md3 = read_model_description(str(FMU3))
_dir3 = extract(str(FMU3))
VR = {v.name: v.valueReference for v in _md3.modelVariables}


class Slave3:
    """An FMI 3.0 instance whose log messages are collected in `self.log`."""

    def __init__(self, name="rotorbed3", logging_on=False):
        self.log = []

        def log_message(env, status, category, message):
            self.log.append((status, category.decode(), message.decode()))

        self.fmu = FMU3Slave(guid=_md3.instantiationToken, unzipDirectory=_dir3,
                             modelIdentifier=_md3.coSimulation.modelIdentifier, instanceName=name)
        self.fmu.instantiate(loggingOn=logging_on, logMessage=log_message)
        self.time = 0.0

    def initialize(self):
        self.fmu.enterInitializationMode(startTime=0.0)
        self.fmu.exitInitializationMode()
        return self

    def outputs(self):
        return self.fmu.getFloat64([VR[n] for n in REAL_OUTPUTS]) + [float(self.fmu.getBoolean([VR["rub.contact"]])[0])]

    def step(self, h, speed):
        self.fmu.setFloat64([VR["speed"]], [speed])
        _, _, _, last = self.fmu.doStep(self.time, h)
        self.time += h
        assert last == self.time
        return self.outputs()

    def run(self, steps):
        return np.array([self.outputs()] + [self.step(h, w) for h, w in steps])

    def errors(self):
        return [m for s, c, m in self.log if s >= fmi3Error]

    def free(self):
        self.fmu.freeInstance()


def test_simulate_fmu_gives_the_fmi2_fmus_outputs_bit_for_bit():
    top, stop = 8000 * RPM, 1.5
    signal = np.array([(0.0, 0.0), (stop, top)], dtype=[("time", np.float64), ("speed", np.float64)])
    r2, r3 = (simulate_fmu(str(f), stop_time=stop, output_interval=1e-3, input=signal, output=OUTPUTS + ["speed"])
              for f in (FMU, FMU3))
    assert len(r3) == 1501
    for name in OUTPUTS + ["speed", "time"]:
        assert np.array_equal(r2[name], r3[name]), name
    assert r3["rub.contact"].any()


def test_low_level_runs_equal_the_fmi2_fmu_and_states_continue_bit_for_bit():
    steps = ramp(500, h=1e-3, duration=0.5) + [(7e-4, 9000 * RPM)] * 100
    a = Slave3().initialize()
    first = a.run(steps[:300])
    state = a.fmu.getFMUState()
    data = a.fmu.serializeFMUState(state)
    t0 = a.time
    rest = a.run(steps[300:])
    a.fmu.setFMUState(state)
    a.time = t0
    assert np.array_equal(a.run(steps[300:]), rest)
    a.fmu.freeFMUState(state)
    a.free()
    two = Slave().initialize()
    assert np.array_equal(np.vstack([first, rest[1:]]), two.run(steps))
    two.free()
    # The serialized state continues in another instance, and in the FMI 2.0
    # FMU (one state format for both versions).
    for other, load, put in [(Slave3, "deserializeFMUState", "setFMUState"), (Slave, "deSerializeFMUstate", "setFMUstate")]:
        b = other("b").initialize()
        getattr(b.fmu, put)(getattr(b.fmu, load)(data))
        b.time = t0
        assert np.array_equal(b.run(steps[300:]), rest), other.__name__
        b.free()


def refused(slave, call, *words):
    n = len(slave.errors())
    with pytest.raises(FMICallException) as e:
        call()
    assert e.value.status == fmi3Error
    new = slave.errors()[n:]
    assert len(new) == 1, new
    for w in words:
        assert w in new[0], new[0]


def test_errors_name_their_cause_and_reset_recovers():
    s = Slave3()
    f = s.fmu
    refused(s, lambda: f.doStep(0.0, 1e-3), "fmi3DoStep", "not allowed in Instantiated (only in StepMode)")
    calls = [
        (lambda: f.fmi3GetFloat64(f.component, (c_uint32 * 1)(VR["disc1.x"]), 1, (c_double * 2)(), 2), "nValues = 2"),
        (lambda: f.setFloat64([VR["speed"]], [float("nan")]), "`speed` = NaN is not finite"),
        (lambda: f.setFloat64([9999], [1.0]), "value reference 9999"),
        (lambda: f.setFloat64([VR["bearing.clearance"]], [1e-3]), "fixed parameter"),
        (lambda: f.enterEventMode(), "fmi3EnterEventMode: never allowed"),
        (lambda: f.doStep(0.5, 1e-3), "currentCommunicationPoint"),
    ]
    for call, words in calls:
        f.reset()
        s.initialize()
        refused(s, call, words)
    f.reset()
    s.initialize()
    assert len(s.step(1e-3, 100.0)) == 14
    s.free()


def test_a_discarded_step_enters_step_discarded_and_a_restored_state_retries_it():
    s = Slave3().initialize()
    before = s.step(1e-3, 1000 * RPM)
    saved = s.fmu.getFMUState()
    s.fmu.setFloat64([VR["speed"]], [1e6])
    with pytest.raises(FMICallException) as e:
        s.fmu.doStep(s.time, 1e-3)
    assert e.value.status == fmi3Discard
    assert [c for st, c, _ in s.log if st == fmi3Discard] == ["logStatusDiscard"]
    assert s.outputs() == before
    refused(s, lambda: s.fmu.doStep(s.time, 1e-3), "fmi3DoStep", "StepDiscarded")
    s.fmu.setFMUState(saved)
    s.fmu.freeFMUState(saved)
    after = s.step(1e-3, 1000 * RPM)
    ref = Slave3().initialize()
    ref.step(1e-3, 1000 * RPM)
    assert after == ref.step(1e-3, 1000 * RPM)
    ref.free()
    s.free()


def test_instantiation_refuses_a_wrong_token_and_the_event_mode_with_a_message():
    for kwargs, words in [({"guid": "{not-this-one}"}, "instantiationToken"), ({}, "event mode")]:
        log = []
        fmu = FMU3Slave(guid=kwargs.get("guid", _md3.instantiationToken), unzipDirectory=_dir3,
                        modelIdentifier="rotorbed", instanceName="x")
        with pytest.raises(Exception):
            fmu.instantiate(eventModeUsed="guid" not in kwargs,
                            logMessage=lambda env, st, cat, msg: log.append(msg.decode()))
        assert any(words in m for m in log), log
