"""Helpers of the FMU tests: paths, an fmpy slave with a log collector, the
core's reference run (the `rotorbed-reference` binary)."""
# An input set before doStep(t, h) is the speed at t (FMI 2.0): held over
# the step, or ramped with its first derivative.

import json
import os
import pathlib
import subprocess

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    fmi2StepFinishedTYPE,
)
from fmpy.fmi2 import calloc, free  # noqa: F401  (the C allocator fmpy uses)

ROOT = pathlib.Path(__file__).resolve().parents[2]
TARGET = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
FMU = TARGET / "fmu" / "rotorbed.fmu"
FMU3 = TARGET / "fmu" / "rotorbed-fmi3.fmu"
REFERENCE = TARGET / "release" / "rotorbed-reference"
RPM = np.pi / 30.0

_md = None
_unzipped = None


def model_description():
    global _md
    if _md is None:
        _md = read_model_description(str(FMU))
    return _md


def unzipped():
    global _unzipped
    if _unzipped is None:
        _unzipped = extract(str(FMU))
    return _unzipped


def variables():
    return {v.name: v for v in model_description().modelVariables}


def vr(name):
    return variables()[name].valueReference


REAL_OUTPUTS = [
    "disc1.x", "disc1.y", "disc2.x", "disc2.y",
    "journal_left.x", "journal_left.y", "journal_right.x", "journal_right.y",
    "pedestal.x", "pedestal.y", "rub.normal_force", "rotor_angle", "drive.torque",
]


class Slave:
    """An FMU instance whose log messages are collected in `self.log`."""

    def __init__(self, name="rotorbed", logging_on=False):
        md = model_description()
        self.log = []

        def logger(env, instance, status, category, message):
            self.log.append((status, category.decode(), message.decode()))

        self._callbacks = fmi2CallbackFunctions()
        self._callbacks.logger = fmi2CallbackLoggerTYPE(logger)
        self._callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        self._callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        self._callbacks.stepFinished = fmi2StepFinishedTYPE()
        self._callbacks.componentEnvironment = None
        self.fmu = FMU2Slave(
            guid=md.guid,
            unzipDirectory=unzipped(),
            modelIdentifier=md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self.fmu.instantiate(callbacks=self._callbacks, loggingOn=logging_on)
        self.out_vrs = [vr(n) for n in REAL_OUTPUTS]
        self.time = 0.0

    def initialize(self, reals=None, bools=None):
        f = self.fmu
        f.setupExperiment(startTime=0.0)
        f.enterInitializationMode()
        for n, v in (reals or {}).items():
            f.setReal([vr(n)], [v])
        for n, v in (bools or {}).items():
            f.setBoolean([vr(n)], [v])
        f.exitInitializationMode()
        self.time = 0.0
        return self

    def outputs(self):
        return self.fmu.getReal(self.out_vrs) + [float(self.fmu.getBoolean([vr("rub.contact")])[0])]

    def step(self, h, speed, rate=None):
        """One step from the speed `speed` (held, or ramped at `rate`, rad/s²)."""
        self.fmu.setReal([vr("speed")], [speed])
        if rate is not None:
            self.fmu.setRealInputDerivatives([vr("speed")], [1], [rate])
        self.fmu.doStep(self.time, h)
        self.time += h
        return self.outputs()

    def run(self, steps):
        """Outputs before and after each `(h, speed)` or `(h, speed, rate)` step."""
        rows = [self.outputs()]
        for step in steps:
            rows.append(self.step(*step))
        return np.array(rows)

    def free(self):
        self.fmu.freeInstance()

    def errors(self):
        return [m for s, c, m in self.log if s >= 3]


def reference(steps, params=()):
    """The core run directly by the Rust binary: each step `(h, end)` the
    core's ramp from its present speed to `end`, each `(h, end, start)` from
    the speed set to `start` (`start` = `end`: held)."""
    text = "".join(" ".join(repr(float(x)) for x in step) + "\n" for step in steps)
    args = [str(REFERENCE)] + [f"{k}={v!r}" if not isinstance(v, bool) else f"{k}={str(v).lower()}" for k, v in params]
    out = subprocess.run(args, input=text, capture_output=True, text=True, check=True).stdout
    return np.array([json.loads(line) for line in out.splitlines()])


def ramp(n, h=1e-3, top=10000 * RPM, duration=None):
    """n held steps of h, the speed at each communication point on a ramp to
    `top` over `duration` (n*h)."""
    duration = duration or n * h
    return [(h, top * min(1.0, k * h / duration)) for k in range(n)]


def held(steps):
    """The core's steps for held FMU steps `(h, speed)`."""
    return [(h, w, w) for h, w in steps]
