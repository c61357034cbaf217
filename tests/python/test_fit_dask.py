"""`rotorbed fit --scheduler`: the fit's evaluations on a two-worker Dask
LocalCluster (each worker given the binary and the fit's files, a record
among them) equal the fit on threads, evaluation for evaluation and bit for
bit; a scheduler that cannot be reached is an error, not a hang."""

import subprocess
import sys

from rotorbed_fmu import TARGET

ROTORBED = TARGET / "release" / "rotorbed"

OBSERVATIONS = """
[[free]]
name = "bearing.viscosity"
lower = 0.02
upper = 0.08
scale = "log"

[[free]]
name = "unbalance"
lower = 5e-5
upper = 5e-4
scale = "log"

[[feature]]
kind = "natural_frequency"
speed_rpm = 3000
value = 26.6
tolerance = 0.05

[[record]]
file = "data/steady.csv"
channels = ["disc2_y_m"]
angle_column = "rotor_angle_rad"
start_s = 0.1
faults = "none"

[search]
particles = 4
iterations = 2
local_iterations = 4
"""


def fit(tmp_path, name, *extra):
    out = tmp_path / name
    done = subprocess.run([str(ROTORBED), "fit", "--observations", str(tmp_path / "obs.toml"), "--out", str(out),
                           *extra], capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    return out


def test_a_fit_on_a_local_cluster_equals_the_fit_on_threads(tmp_path):
    (tmp_path / "data").mkdir()
    run = subprocess.run([str(ROTORBED), "simulate", "--speed-rpm", "2400", "--duration", "0.6", "--faults", "none",
                          "--out", str(tmp_path / "sim")], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    csv = next((tmp_path / "sim").glob("*.csv"))
    (tmp_path / "data" / "steady.csv").write_bytes(csv.read_bytes())
    (tmp_path / "obs.toml").write_text(OBSERVATIONS)
    threads = fit(tmp_path, "threads")
    dask = fit(tmp_path, "dask", "--scheduler", "local", "--python", sys.executable)
    for name in ("evaluations.csv", "params.toml", "residuals.csv", "sensitivity.csv"):
        assert (dask / name).read_bytes() == (threads / name).read_bytes(), name
    evaluations = (dask / "evaluations.csv").read_text().splitlines()
    assert len(evaluations) > 1 + 4 * 3, "the swarm, the simplex and the Jacobian all ran"


def test_an_unreachable_scheduler_is_an_error(tmp_path):
    (tmp_path / "obs.toml").write_text(OBSERVATIONS.split("[[record]]")[0])
    done = subprocess.run([str(ROTORBED), "fit", "--observations", str(tmp_path / "obs.toml"), "--out",
                           str(tmp_path / "out"), "--scheduler", "tcp://127.0.0.1:9", "--python", sys.executable],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 2
    assert "--scheduler" in done.stderr
    assert "panicked" not in done.stderr
