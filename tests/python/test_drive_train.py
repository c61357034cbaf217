"""examples/drive_train: the drive FMU and the rotorbed FMU in one SSP, run
for 1 s of the run-up (to 1500 rpm, into the first rubs) by fmpy and by
libcosim. Checks (docs/cosim.md, "The drive train"):

* each master is a Jacobi coupling with a delay of one step, reproduced bit
  for bit by a loop of our own over the two FMUs: fmpy with its connections
  starting at 0 and a constant step; libcosim with its connections starting
  at the outputs after the initialisation and its steps the differences of
  its nanosecond time points;
* so the two masters' traces differ by the response to the first step's
  load alone: the drive speeds by at most T_0 h / J, at the first step;
* the drive's angular-momentum balance over the run from its outputs, in
  both masters, and the delay: the load of each step is the rotor's
  torque of the step before;
* the SSD's parameter bindings reach the FMUs in both masters.
"""

import sys

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

from rotorbed_fmu import ROOT, RPM

sys.path.insert(0, str(ROOT / "examples" / "drive_train"))
import drive_train  # noqa: E402

STOP = 1.0


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    ssp = drive_train.build_ssp(tmp_path_factory.mktemp("ssp") / "drive_train.ssp")
    _, _, h = drive_train.experiment()
    return h, drive_train.run_fmpy(ssp, STOP, h), drive_train.run_libcosim(ssp, STOP, h)


def jacobi(n, h, libcosim):
    """Our own master over the two FMUs (fmpy's low-level FMU2Slave): the
    SSD's bindings, then n steps in which both FMUs step from the values the
    other passed at the step's start. As libcosim: the connections start at
    the outputs after the initialisation and the step sizes are the
    differences of the time points k·h in integer nanoseconds; as fmpy: they
    start at 0 and every step is h."""
    fmus = {}
    for name, file in drive_train.FMUS.items():
        path = str(drive_train.fmu_dir() / file)
        md = read_model_description(path)
        vr = {v.name: v.valueReference for v in md.modelVariables}
        f = FMU2Slave(guid=md.guid, unzipDirectory=extract(path), modelIdentifier=md.coSimulation.modelIdentifier,
                      instanceName=name)
        f.instantiate()
        f.setupExperiment(startTime=0.0)
        for p, v in drive_train.bindings()[name].items():
            (f.setBoolean if isinstance(v, bool) else f.setReal)([vr[p]], [v])
        f.enterInitializationMode()
        f.exitInitializationMode()
        fmus[name] = (f, vr)
    (d, dv), (r, rv) = fmus["drive"], fmus["rotorbed"]
    get = lambda f, vr, name: f.getReal([vr[name]])[0]  # noqa: E731
    load = get(r, rv, "drive.torque") if libcosim else 0.0
    speed = get(d, dv, "speed")
    h_ns = round(h * 1e9)
    out = np.empty((n, 3))
    for k in range(n):
        d.setReal([dv["load_torque"]], [load])
        r.setReal([rv["speed"]], [speed])
        t, step = (k * h_ns / 1e9, (k + 1) * h_ns / 1e9 - k * h_ns / 1e9) if libcosim else (k * h, h)
        d.doStep(t, step)
        r.doStep(t, step)
        speed, load = get(d, dv, "speed"), get(r, rv, "drive.torque")
        out[k] = speed, load, get(r, rv, "disc2.x")
    for f, _ in fmus.values():
        f.terminate()
        f.freeInstance()
    return out


def test_each_master_is_a_jacobi_coupling_reproduced_bit_for_bit(run):
    h, fm, lc = run
    n = round(STOP / h)
    assert len(lc["time"]) == n and len(fm["time"]) >= n
    np.testing.assert_allclose(fm["time"][:n], lc["time"], rtol=0, atol=1e-9)
    for trace, libcosim in [(fm, False), (lc, True)]:
        ours = jacobi(n, h, libcosim)
        for j, name in enumerate(["drive.speed", "rotorbed.drive.torque", "rotorbed.disc2.x"]):
            assert np.array_equal(trace[name][:n], ours[:, j]), f"{'libcosim' if libcosim else 'fmpy'}: {name}"


def test_the_masters_differ_by_the_response_to_the_first_load(run):
    h, fm, lc = run
    n = len(lc["time"])
    inertia = drive_train.bindings()["drive"].get("motor.inertia", 1.5e-3)
    t0 = lc["drive.load_torque"][0]
    # The rotor's torque at rest, 2 m e g = 3.06e-3 N·m (a little more: the
    # equilibrium's residual accelerations), in libcosim's first step; 0 in fmpy's.
    assert fm["drive.load_torque"][0] == 0.0 and abs(t0 - 3.06072e-3) < 1e-9
    dw = np.abs(fm["drive.speed"][:n] - lc["drive.speed"])
    bound = t0 * h / inertia
    assert dw.argmax() == 0 and dw.max() <= bound, (dw.max(), bound)
    assert dw[-1] < 0.1 * bound
    # The rotors too: the disc-2 orbits agree to 1e-4 of their size (the
    # rub begins at 0.8 s).
    x = fm["rotorbed.disc2.x"][:n], lc["rotorbed.disc2.x"]
    assert np.abs(x[0] - x[1]).max() < 1e-4 * np.ptp(x[1])
    assert lc["rotorbed.rub.normal_force"].max() > 0.0


@pytest.mark.parametrize("master", ["fmpy", "libcosim"])
def test_the_drive_balances_its_momentum_and_takes_the_load_a_step_late(run, master):
    h, fm, lc = run
    trace = fm if master == "fmpy" else lc
    md = {v.name: v for v in read_model_description(str(drive_train.fmu_dir() / "rotorbed_drive.fmu")).modelVariables}
    inertia, friction = (float(md[p].start) for p in ("motor.inertia", "motor.friction"))
    lhs, rhs, scale = drive_train.drive_balance(trace, h, inertia, friction)
    assert abs(lhs - rhs) < 1e-12 * scale, (lhs, rhs)
    # The delay of one step: the load of step k is the rotor's torque after
    # step k - 1 (the input libcosim holds is read back; fmpy's are its
    # connections, so for fmpy this is the balance above), and the speed the
    # rotor is held at is the drive's after step k - 1.
    assert np.array_equal(trace["drive.load_torque"][1:], trace["rotorbed.drive.torque"][:-1])
    assert np.array_equal(trace["rotorbed.speed"][1:], trace["drive.speed"][:-1])
    assert trace["rotorbed.speed"][0] == 0.0


def test_the_bindings_reach_the_fmus_in_both_masters(run, tmp_path):
    h, fm, lc = run
    b = drive_train.bindings()
    assert b["rotorbed"] == {"rub.clearance": 150e-6, "looseness.enabled": False}
    # The set-point ramp of the bindings, 0 -> 6000 rpm in 4 s (the drive's
    # default is 10000 rpm in 10 s), in both.
    final, ramp = b["drive"]["setpoint.final"], b["drive"]["setpoint.ramp_time"]
    assert abs(final - 6000 * RPM) < 1e-12
    for trace in (fm, lc):
        np.testing.assert_allclose(trace["drive.speed_setpoint"], final * trace["time"] / ramp, rtol=1e-12)
    # fmpy: Booleans as numbers (it sets `value != 0.0`).
    ps = {p.name: p.value for p in drive_train.fmpy_parameter_set().parameters}
    assert ps["rotorbed.looseness.enabled"] == 0.0 and ps["rotorbed.rub.clearance"] == 150e-6
    # libcosim: the values the rotorbed FMU holds.
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.FATAL)
    ex = CosimExecution.from_ssp_file(str(drive_train.build_ssp(tmp_path / "d.ssp")))
    obs = CosimObserver.create_last_value()
    ex.add_observer(obs)
    i = ex.slave_index_from_instance_name("rotorbed")
    vr = {v.name.decode(): v.reference for v in ex.slave_variables(i)}
    assert ex.step()
    assert obs.last_real_values(i, [vr["rub.clearance"]]) == [150e-6]
    assert obs.last_boolean_values(i, [vr["looseness.enabled"]]) == [False]


def test_the_script_writes_its_traces_and_picture(tmp_path, capsys):
    drive_train.main(["--stop-time", "0.02", "--out", str(tmp_path)])
    for f in ["drive_train.ssp", "fmpy.csv", "libcosim.csv", "drive_train.png"]:
        assert (tmp_path / f).stat().st_size > 0, f
    assert (tmp_path / "drive_train.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    out = capsys.readouterr().out
    assert "the masters' drive speeds differ by at most" in out and "drive momentum" in out
