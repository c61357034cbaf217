#!/usr/bin/env python3
"""Fault-signature sweep of the rotorbed FMU on a Dask cluster: a grid of
runs (speed x unbalance x rub clearance), each at constant speed from its
static equilibrium, and one table with a row of 1/2X, 1X and 2X amplitudes
per case (the data set a diagnosis engineer trains on).

    cargo xtask fmu
    .venv/bin/python examples/dask_sweep.py                      # LocalCluster, 2 workers
    .venv/bin/python examples/dask_sweep.py --scheduler tcp://host:8786
    .venv/bin/python examples/dask_sweep.py --serial             # no Dask, same numbers

Every worker gets the FMU's bytes once (a worker plugin) and extracts them
into a directory of its own, so workers on other machines need no shared
file system, only the same Python packages. The FMU is addressed by variable
names alone. A case is deterministic: the Dask table equals the serial one
bit for bit.
"""

import argparse
import csv
import itertools
import pathlib
import shutil
import tempfile

import numpy as np
from fmpy import extract, simulate_fmu

ROOT = pathlib.Path(__file__).resolve().parents[1]
RPM = np.pi / 30.0
PLUGIN = "rotorbed-fmu"

#: Signals whose orders are taken, and the orders (multiples of the speed).
SIGNALS = ("disc2.x", "disc2.y", "pedestal.y")
ORDERS = ((0.5, "half"), (1.0, "1x"), (2.0, "2x"))
CASE_COLUMNS = ("speed_rpm", "unbalance", "rub_clearance")
FEATURE_COLUMNS = tuple(f"{s}.{o}" for s in SIGNALS for _, o in ORDERS) + ("rub.contact_fraction",
                                                                            "rub.normal_force_max")
UNITS = {"speed_rpm": "rpm", "unbalance": "kg.m", "rub_clearance": "m", "rub.contact_fraction": "1",
         "rub.normal_force_max": "N"}


def grid(speeds_rpm, unbalances, clearances):
    """Every combination, as dicts of the case columns."""
    return [dict(zip(CASE_COLUMNS, c)) for c in itertools.product(speeds_rpm, unbalances, clearances)]


def order_amplitudes(x, samples_per_rev):
    """Amplitudes (half peak-to-peak of a sinusoid) of orders 1/2, 1, 2 of a
    signal sampled `samples_per_rev` times a revolution over an even number
    of revolutions: every order is then a DFT bin, so the projection
    `(2/N) |sum x_n exp(-i q 2 pi n / M)|` has no leakage."""
    n = len(x)
    assert n % (2 * samples_per_rev) == 0, "an even number of whole revolutions"
    k = np.arange(n)
    return [2.0 / n * abs(np.dot(x, np.exp(-2j * np.pi * q * k / samples_per_rev))) for q, _ in ORDERS]


def run_case(fmu_dir, case, settle=1.0, revolutions=32, samples_per_rev=64):
    """One run: the rotor starts in its static equilibrium at the case's speed
    and turns at that speed; after `settle` seconds the last `revolutions`
    (even) revolutions give the features. Returns the case's row."""
    speed = case["speed_rpm"] * RPM
    h = 2.0 * np.pi / speed / samples_per_rev
    n_window = revolutions * samples_per_rev
    n_total = int(np.ceil(settle / h)) + n_window
    res = simulate_fmu(
        str(fmu_dir),
        start_values={"speed": speed, "initial_speed": speed, "unbalance": case["unbalance"],
                      "rub.clearance": case["rub_clearance"]},
        stop_time=n_total * h,
        step_size=h,
        output_interval=h,
        output=list(SIGNALS) + ["rub.normal_force", "rub.contact"],
    )
    if len(res) < n_window + 1:
        raise RuntimeError(f"case {case}: {len(res)} output rows, expected more than {n_window}")
    window = res[-n_window:]
    row = dict(case)
    for s in SIGNALS:
        for (q, o), a in zip(ORDERS, order_amplitudes(window[s], samples_per_rev)):
            row[f"{s}.{o}"] = a
    row["rub.contact_fraction"] = float(np.mean(window["rub.contact"]))
    row["rub.normal_force_max"] = float(np.max(window["rub.normal_force"]))
    return row


def _worker_case(case, options):
    """A task: the case on this worker's own extracted FMU."""
    from distributed import get_worker

    return run_case(get_worker().plugins[PLUGIN].unzipdir, case, **options)


def _fmu_plugin(fmu_bytes):
    from distributed.diagnostics.plugin import WorkerPlugin

    class FmuOnWorker(WorkerPlugin):
        """Writes the FMU into a temporary directory of the worker's and
        extracts it there; removes both when the worker closes."""

        idempotent = True

        def __init__(self, data):
            self.data = data
            self.tmp = self.unzipdir = None

        def setup(self, worker):
            self.tmp = tempfile.mkdtemp(prefix="rotorbed-fmu-")
            path = pathlib.Path(self.tmp) / "rotorbed.fmu"
            path.write_bytes(self.data)
            self.unzipdir = extract(str(path), unzipdir=str(pathlib.Path(self.tmp) / "fmu"))

        def teardown(self, worker):
            if self.tmp:
                shutil.rmtree(self.tmp, ignore_errors=True)

    return FmuOnWorker(fmu_bytes)


def sweep_dask(client, fmu, cases, **options):
    """The cases on the cluster of `client`, in the order given."""
    client.upload_file(__file__)  # workers import this module's functions by name
    client.register_plugin(_fmu_plugin(pathlib.Path(fmu).read_bytes()), name=PLUGIN)
    futures = client.map(_worker_case, cases, options=options, pure=False)
    return client.gather(futures)


def sweep_serial(fmu, cases, **options):
    """The same cases one after the other in this process."""
    tmp = tempfile.mkdtemp(prefix="rotorbed-fmu-")
    try:
        unzipdir = extract(str(fmu), unzipdir=str(pathlib.Path(tmp) / "fmu"))
        return [run_case(unzipdir, c, **options) for c in cases]
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def write_table(rows, path):
    """One CSV row per case; numbers as Python's shortest round-trip repr,
    so the file holds every bit."""
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    columns = CASE_COLUMNS + FEATURE_COLUMNS
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(columns)
        w.writerow([UNITS.get(c, "m") for c in columns])
        for r in rows:
            w.writerow([repr(float(r[c])) for c in columns])


def floats(text):
    return [float(v) for v in text.split(",")]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fmu", default=str(ROOT / "target" / "fmu" / "rotorbed.fmu"))
    ap.add_argument("--out", default=str(ROOT / "out" / "dask_sweep.csv"))
    ap.add_argument("--speeds", type=floats, default=[2000, 3000, 4500, 6000, 8000], help="rpm, comma separated")
    ap.add_argument("--unbalances", type=floats, default=[100e-6, 156e-6, 250e-6], help="kg.m, comma separated")
    ap.add_argument("--clearances", type=floats, default=[150e-6, 200e-6, 300e-6], help="m, comma separated")
    ap.add_argument("--settle", type=float, default=1.0, help="time before the analysis window, s")
    ap.add_argument("--revolutions", type=int, default=32, help="revolutions analysed (even)")
    ap.add_argument("--samples-per-rev", type=int, default=64)
    ap.add_argument("--scheduler", help="address of a Dask scheduler (default: a LocalCluster)")
    ap.add_argument("--workers", type=int, default=2, help="LocalCluster workers")
    ap.add_argument("--serial", action="store_true", help="run in this process, without Dask")
    a = ap.parse_args()
    if a.revolutions % 2:
        ap.error("--revolutions must be even (1/2X is then a DFT bin)")
    cases = grid(a.speeds, a.unbalances, a.clearances)
    options = dict(settle=a.settle, revolutions=a.revolutions, samples_per_rev=a.samples_per_rev)
    if a.serial:
        rows = sweep_serial(a.fmu, cases, **options)
    else:
        from distributed import Client, LocalCluster

        if a.scheduler:
            with Client(a.scheduler) as client:
                rows = sweep_dask(client, a.fmu, cases, **options)
        else:
            with LocalCluster(n_workers=a.workers, threads_per_worker=1, processes=True) as cluster, \
                    Client(cluster) as client:
                print(f"dashboard: {client.dashboard_link}")
                rows = sweep_dask(client, a.fmu, cases, **options)
    write_table(rows, a.out)
    print(f"{len(rows)} cases -> {a.out}")


if __name__ == "__main__":
    main()
