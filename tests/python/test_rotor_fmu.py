"""The FMU of a rotor file (`rotorbed fmu --rotor FILE`), for two rotors
besides the paper's: fmpy validates it, its variables are named from the
file, simulated in fmpy with a speed input its outputs equal `rotorbed
simulate --rotor` on the same run, a saved state continues bit for bit, and
a parameter out of range is refused with its name."""

import csv
import pathlib
import subprocess

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave
from fmpy.validation import validate_fmu

from rotorbed_fmu import ROOT, RPM, TARGET

ROTORBED = TARGET / "release" / "rotorbed"
ROTORS = ["overhung", "three-bearing"]


@pytest.fixture(scope="module")
def fmus(tmp_path_factory):
    d = tmp_path_factory.mktemp("rotor-fmus")
    out = {}
    for rotor in ROTORS:
        for fmi in ("2", "3"):
            path = d / f"{rotor}-fmi{fmi}.fmu"
            subprocess.run([str(ROTORBED), "fmu", "--rotor", str(ROOT / "rotors" / f"{rotor}.toml"),
                            "--out", str(path), "--fmi", fmi], check=True, capture_output=True)
            out[rotor, fmi] = path
    return out


@pytest.mark.parametrize("rotor", ROTORS)
@pytest.mark.parametrize("fmi", ["2", "3"])
def test_fmpy_validates_the_fmu_of_a_rotor_file(fmus, rotor, fmi):
    assert validate_fmu(str(fmus[rotor, fmi])) == []


def rotor_file(rotor):
    import tomllib
    return tomllib.loads((ROOT / "rotors" / f"{rotor}.toml").read_text())


@pytest.mark.parametrize("rotor", ROTORS)
def test_variables_are_named_from_the_rotor_file(fmus, rotor):
    md = read_model_description(str(fmus[rotor, "2"]))
    v = {x.name: x for x in md.modelVariables}
    f = rotor_file(rotor)
    for probe in f.get("probe", []):
        for axis in probe.get("directions", ["x", "y"]):
            assert v[f"{probe['name']}.{axis}"].causality == "output"
    for rub in f.get("rub", []):
        assert v[f"{rub['name']}.normal_force"].unit == "N"
        assert v[f"{rub['name']}.contact"].type == "Boolean"
        assert float(v[f"{rub['name']}.clearance"].start) == rub["clearance"]
    for b in f["bearing"]:
        if b.get("type", "film") == "film":
            assert float(v[f"{b['name']}.clearance"].start) == b["clearance"]
            assert v[f"{b['name']}.clearance"].causality == "parameter"
        else:
            assert f"{b['name']}.clearance" not in v
    for p in f.get("pedestal", []):
        assert float(v[f"{p['name']}.mass"].start) == p["mass"]
        assert v[f"{p['name']}.loose"].type == "Boolean"
    assert md.modelName == f"rotorbed_rotor: {f['rotor']['name']}"


def simulate_cli(rotor, tmp_path, rpm, duration, rate, path=None):
    """`rotorbed simulate` of rotors/ROTOR.toml (or of `path`): its CSV rows."""
    out = tmp_path / f"sim-{rotor}"
    subprocess.run([str(ROTORBED), "simulate", "--rotor", str(path or ROOT / "rotors" / f"{rotor}.toml"),
                    "--speed-rpm", str(rpm), "--duration", str(duration), "--settle", "0",
                    "--sample-rate", str(rate), "--out", str(out)], check=True, capture_output=True)
    with open(out / "outputs.csv") as fh:
        rows = list(csv.DictReader(fh))
    return rows


RAW_FIELDS = {"x", "y", "normal_force", "contact"}


def raw(name):
    """Whether an output is one `simulate --rotor` writes (a displacement, a
    rub's force or contact, the angle, the torque), not the monitor's."""
    return name in ("rotor_angle", "drive.torque") or (name.count(".") == 1 and name.split(".")[1] in RAW_FIELDS)


def column(name):
    """The CSV column of `simulate --rotor` of an FMU output."""
    special = {"rotor_angle": "rotor_angle_rad", "drive.torque": "drive_torque_Nm"}
    if name in special:
        return special[name]
    element, field = name.rsplit(".", 1)
    return f"{element}_{field}" + {"normal_force": "_N", "contact": "", "x": "_m", "y": "_m"}[field]


def fmu_run(fmu, fmi, speed, steps, h):
    """The FMU at its start values but initial_speed, driven at `speed` in
    `steps` communication steps of exactly `h` seconds: every output after
    each step."""
    md = read_model_description(str(fmu))
    unzipped = extract(str(fmu))
    cls = FMU2Slave if fmi == "2" else FMU3Slave
    slave = cls(guid=md.guid if fmi == "2" else md.instantiationToken, unzipDirectory=unzipped,
                modelIdentifier=md.coSimulation.modelIdentifier, instanceName="rotor")
    vr = {v.name: v.valueReference for v in md.modelVariables}
    outputs = [v for v in md.modelVariables if v.causality == "output"]
    real = [v.name for v in outputs if v.type in ("Real", "Float64")]
    boolean = [v.name for v in outputs if v.type == "Boolean"]
    slave.instantiate()
    if fmi == "2":
        slave.setupExperiment(startTime=0.0)
        slave.setReal([vr["initial_speed"], vr["speed"]], [speed, speed])
    else:
        slave.setFloat64([vr["initial_speed"], vr["speed"]], [speed, speed])
    slave.enterInitializationMode()
    slave.exitInitializationMode()
    rows = []
    t = 0.0
    for _ in range(steps):
        slave.doStep(t, h)
        t += h
        get = slave.getReal if fmi == "2" else slave.getFloat64
        values = dict(zip(real, get([vr[n] for n in real])))
        values.update(zip(boolean, [float(b) for b in slave.getBoolean([vr[n] for n in boolean])]))
        rows.append(values)
    slave.terminate()
    slave.freeInstance()
    return rows


def fmu_equals_simulate(fmu, fmi, rotor, tmp_path, rpm, duration, rate, path=None):
    """`rotorbed simulate --rotor` of `rotor` (or `path`) at `rpm` and the
    FMU driven in steps of 1/`rate` from the same start: every raw output
    equal, bit for bit. The CSV rows, the FMU's rows and the outputs compared."""
    rows = simulate_cli(rotor, tmp_path, rpm, duration, rate, path=path)
    direct = fmu_run(fmu, fmi, rpm * RPM, len(rows), 1.0 / rate)
    names = [n for n in direct[0] if raw(n)]
    for name in names:
        cli = np.array([float(r[column(name)]) for r in rows])
        out = np.array([r[name] for r in direct])
        assert np.array_equal(cli, out), f"{rotor} {name}: worst {np.max(np.abs(cli - out))}"
    return rows, direct, names


@pytest.mark.parametrize("rotor", ROTORS)
@pytest.mark.parametrize("fmi", ["2", "3"])
def test_the_fmus_outputs_equal_simulate_rotor_on_the_same_run(fmus, rotor, fmi, tmp_path):
    """0.25 s at 3000 rpm from the static equilibrium at 3000 rpm, in
    communication steps of 1 ms: every output of the FMU as `rotorbed
    simulate --rotor` writes it (shortest round-trip decimals: the same
    doubles), bit for bit; and the same run in fmpy's simulate_fmu with the
    speed as its input, whose steps are the differences of its time grid
    (1 ms to within rounding), to 1e-9 of each output's range."""
    rpm, duration, rate = 3000.0, 0.25, 1000.0
    rows, direct, names = fmu_equals_simulate(fmus[rotor, fmi], fmi, rotor, tmp_path, rpm, duration, rate)
    assert len(names) >= 5
    speed = rpm * RPM
    signal = np.array([(0.0, speed), (duration, speed)], dtype=[("time", np.float64), ("speed", np.float64)])
    res = simulate_fmu(str(fmus[rotor, fmi]), stop_time=duration, output_interval=1.0 / rate, input=signal,
                       start_values={"initial_speed": speed})
    assert len(res) == len(rows) + 1
    for name in names:
        cli = np.array([float(r[column(name)]) for r in rows])
        fmu = np.asarray(res[name][1:], dtype=float)
        scale = max(np.max(np.abs(cli)), 1e-30)
        assert np.max(np.abs(cli - fmu)) <= 1e-9 * scale, f"{rotor} {name}"


def fmi2_callbacks(log):
    """fmpy's FMI 2.0 callbacks with a logger that appends each message to `log`."""
    from fmpy.fmi2 import fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, fmi2CallbackAllocateMemoryTYPE, \
        fmi2CallbackFreeMemoryTYPE, fmi2StepFinishedTYPE, calloc, free
    cb = fmi2CallbackFunctions()
    cb.logger = fmi2CallbackLoggerTYPE(lambda env, instance, status, category, message: log.append(message.decode()))
    cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    cb.stepFinished = fmi2StepFinishedTYPE()
    cb.componentEnvironment = None
    return cb


def slave(fmu, fmi, log):
    md = read_model_description(str(fmu))
    cls = FMU2Slave if fmi == "2" else FMU3Slave
    s = cls(guid=md.guid if fmi == "2" else md.instantiationToken, unzipDirectory=extract(str(fmu)),
            modelIdentifier=md.coSimulation.modelIdentifier, instanceName="rotor")
    if fmi == "2":
        s._keep = fmi2_callbacks(log)
        s.instantiate(callbacks=s._keep)
        s.setupExperiment(startTime=0.0)
    else:
        s.instantiate(logMessage=lambda env, status, category, message: log.append(message.decode()))
    return s, {v.name: v.valueReference for v in md.modelVariables}


@pytest.mark.parametrize("rotor", ROTORS)
@pytest.mark.parametrize("fmi", ["2", "3"])
def test_a_serialized_state_continues_bit_for_bit_in_another_instance(fmus, rotor, fmi):
    log = []
    a, vr = slave(fmus[rotor, fmi], fmi, log)
    b, _ = slave(fmus[rotor, fmi], fmi, log)
    probe = rotor_file(rotor)["probe"][0]["name"]
    # (and the monitor's: its window and alarms are part of the state)
    real = [vr[f"{probe}.x"], vr[f"{probe}.y"], vr["drive.torque"], vr[f"{probe}.x.one_x.amplitude"],
            vr[f"{probe}.y.half_x.phase"], vr[f"{probe}.smax"], vr["monitor.revolutions"], vr["monitor.speed"]]
    set_, get = (a.setReal, a.getReal) if fmi == "2" else (a.setFloat64, a.getFloat64)
    for s in (a, b):
        s.enterInitializationMode()
        s.exitInitializationMode()

    def run(s, set_speed, get_values, start, rpm):
        """40 steps of 1 ms from `start` s at `rpm`: the values read after each."""
        rows = []
        for k in range(40):
            set_speed([vr["speed"]], [rpm * RPM])
            s.doStep(start + k * 1e-3, 1e-3)
            rows.append(get_values(real))
        return rows

    run(a, set_, get, 0.0, 2000)
    bytes_ = a.serializeFMUState(a.getFMUState()) if fmi == "3" else a.serializeFMUstate(a.getFMUstate())
    rows_a = run(a, set_, get, 40e-3, 2500)
    if fmi == "2":
        b.setFMUstate(b.deSerializeFMUstate(bytes_))
        rows_b = run(b, b.setReal, b.getReal, 40e-3, 2500)
    else:
        b.setFMUState(b.deserializeFMUState(bytes_))
        rows_b = run(b, b.setFloat64, b.getFloat64, 40e-3, 2500)
    assert rows_a == rows_b
    assert all(np.isfinite(rows_a).ravel())
    for s in (a, b):
        s.terminate()
        s.freeInstance()


@pytest.mark.parametrize("fmi", ["2", "3"])
def test_an_element_parameter_out_of_range_is_refused_with_its_name(fmus, fmi):
    log = []
    s, vr = slave(fmus["overhung", fmi], fmi, log)
    (s.setReal if fmi == "2" else s.setFloat64)([vr["bearing_pump.clearance"]], [-6e-5])
    s.enterInitializationMode()
    with pytest.raises(Exception):
        s.exitInitializationMode()
    assert any("bearing_pump.clearance" in m and "positive" in m for m in log), log
    s.freeInstance()


def test_instantiation_without_the_image_is_refused_with_why(fmus, tmp_path):
    """An FMU whose resources lost the image, or hold a broken one:
    fmi2Instantiate returns NULL and logs which file and why."""
    import shutil
    md = read_model_description(str(fmus["overhung", "2"]))
    for damage, expected in [("missing", "model.img"), ("cut", "ends inside")]:
        d = pathlib.Path(extract(str(fmus["overhung", "2"])))
        image = d / "resources" / "model.img"
        if damage == "missing":
            image.unlink()
        else:
            image.write_bytes(image.read_bytes()[:1000])
        log = []
        cb = fmi2_callbacks(log)
        s = FMU2Slave(guid=md.guid, unzipDirectory=str(d), modelIdentifier="rotorbed_rotor", instanceName="x")
        with pytest.raises(Exception):
            s.instantiate(callbacks=cb)
        assert any(expected in m for m in log), (damage, log)
        shutil.rmtree(d, ignore_errors=True)


def test_the_fmu_of_a_rotor_ross_saved_validates_and_runs(tmp_path):
    """`rotorbed fmu --rotor` on the file ROSS's `Rotor.save` wrote for its
    `rotor_example()` (tests/fixtures/ross): fmpy validates it and runs it
    at 3000 rpm; its outputs are the probes the import puts at the discs
    and bearings, finite, and with no unbalance in the file the disc
    hangs at its static sag on the bearings."""
    fmu = tmp_path / "ross.fmu"
    subprocess.run([str(ROTORBED), "fmu", "--rotor", str(ROOT / "tests" / "fixtures" / "ross" / "rotor_example.toml"),
                    "--out", str(fmu)], check=True, capture_output=True)
    assert validate_fmu(str(fmu)) == []
    md = read_model_description(str(fmu))
    names = [v.name for v in md.modelVariables if v.causality == "output"]
    assert {"Disk_0.x", "Disk_1.y", "Bearing_0.x", "Bearing_1.y"} <= set(names), names
    res = simulate_fmu(str(fmu), stop_time=0.1, output_interval=1e-3, start_values={"speed": 3000 * RPM})
    for n in names:
        assert np.all(np.isfinite(np.asarray(res[n], dtype=float))), n
    # The weight on 1e6 N/m bearings: a sag of the order of 88 kg g / 2e6 N/m.
    assert -2e-3 < float(res["Disk_0.y"][-1]) < -1e-4


def test_the_fmu_of_a_rotor_with_its_elements_own_damping_equals_simulate(tmp_path):
    """A rotor whose shaft elements have their own, differing damping (ROSS's
    element_damping_varied fixture, imported, an unbalance added): its FMU
    validates, and 0.25 s at 3000 rpm in steps of 1 ms give every output
    `rotorbed simulate --rotor` writes, bit for bit (the image's C_e and the
    step's term of it)."""
    rotor = tmp_path / "damped.toml"
    subprocess.run([str(ROTORBED), "import-ross", str(ROOT / "tests" / "fixtures" / "ross" / "element_damping_varied.toml"),
                    "--out", str(rotor)], check=True, capture_output=True)
    rotor.write_text(rotor.read_text() + "\n[[unbalance]]\nnode = 2\nmagnitude = 1e-4\n")
    fmu = tmp_path / "damped.fmu"
    subprocess.run([str(ROTORBED), "fmu", "--rotor", str(rotor), "--out", str(fmu)], check=True, capture_output=True)
    assert validate_fmu(str(fmu)) == []
    _, direct, names = fmu_equals_simulate(fmu, "2", "damped", tmp_path, 3000.0, 0.25, 1000.0, path=rotor)
    assert len(names) >= 8
    assert np.ptp([r["Disk_0.x"] for r in direct]) > 1e-7, "the unbalance moves the disc"


def hann_vector(theta, signal, order, start, end):
    """The order's amplitude and phase lag (rad) of `signal` over the
    angles `theta` in [start, end]: a Hann window in angle, each sample
    weighted by the angle it covers (an offline reader independent of the
    monitor's rectangular synchronous sum; the two agree on a periodic
    motion over whole periods)."""
    inside = (theta >= start) & (theta <= end)
    t, x = theta[inside], signal[inside]
    span = np.gradient(t)
    w = 0.5 * (1.0 - np.cos(2.0 * np.pi * (t - start) / (end - start))) * span
    mean = np.sum(w * x) / np.sum(w)
    z = np.sum(w * (x - mean) * np.exp(-1j * order * t))
    return 2.0 * abs(z) / np.sum(w), np.angle(np.conj(z)) % (2.0 * np.pi), mean


@pytest.mark.parametrize("fmi", ["2", "3"])
def test_the_monitors_outputs_equal_the_offline_readings_of_the_same_run(fmus, fmi):
    """The overhung rotor at 3000 rpm: 2 s to settle, then 0.5 s recorded at
    3.2 kHz. After the run the monitor's outputs (a window of 8
    revolutions) equal the offline readings of the same run's displacement
    outputs over the same 8 revolutions: 1X amplitude within 0.5 % and
    phase within 0.5°, the gap within 0.5 % of the 1X, the direct within
    2 % (the monitor sees every internal step), for each probe direction."""
    rpm, rate, settle, record = 3000.0, 3200.0, 2.0, 0.5
    rows = fmu_run(fmus["overhung", fmi], fmi, rpm * RPM, int((settle + record) * rate), 1.0 / rate)
    last = rows[-1]
    assert last["monitor.ready"] == 1.0
    assert abs(last["monitor.speed"] - rpm * RPM) < 1e-6 * rpm * RPM
    recorded = rows[int(settle * rate):]
    theta = np.unwrap(np.array([r["rotor_angle"] for r in recorded]))
    end = 2.0 * np.pi * np.floor(theta[-1] / (2.0 * np.pi))
    start = end - 2.0 * np.pi * 8
    probes = [p for p in rotor_file("overhung")["probe"]]
    checked = 0
    for p in probes:
        for axis in p.get("directions", ["x", "y"]):
            name = f"{p['name']}.{axis}"
            x = np.array([r[name] for r in recorded])
            amplitude, phase, mean = hann_vector(theta, x, 1.0, start, end)
            online = last[f"{name}.one_x.amplitude"]
            assert abs(online - amplitude) <= 5e-3 * amplitude, (name, online, amplitude)
            lag = (last[f"{name}.one_x.phase"] - phase + np.pi) % (2.0 * np.pi) - np.pi
            assert abs(lag) <= np.radians(0.5), (name, last[f"{name}.one_x.phase"], phase)
            assert abs(last[f"{name}.gap"] - mean) <= 5e-3 * amplitude, (name, last[f"{name}.gap"], mean)
            inside = x[(theta >= start) & (theta <= end)]
            direct = inside.max() - inside.min()
            assert direct <= last[f"{name}.direct"] <= 1.02 * direct, (name, last[f"{name}.direct"], direct)
            checked += 1
    assert checked >= 4


@pytest.mark.parametrize("fmi", ["2", "3"])
def test_a_bad_monitor_window_is_refused_with_its_name(fmus, fmi):
    log = []
    s, vr = slave(fmus["overhung", fmi], fmi, log)
    (s.setReal if fmi == "2" else s.setFloat64)([vr["monitor.window"]], [7.0])
    s.enterInitializationMode()
    with pytest.raises(Exception):
        s.exitInitializationMode()
    assert any("monitor.window" in m and "even" in m for m in log), log
    s.freeInstance()
