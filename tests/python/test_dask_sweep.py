"""examples/dask_sweep.py: its order analysis against a synthetic signal, and
a 6-case grid on a 2-worker LocalCluster equal to a serial run bit for bit."""

import csv
import struct
import sys

import numpy as np
import pytest

from rotorbed_fmu import FMU, ROOT

sys.path.insert(0, str(ROOT / "examples"))
import dask_sweep  # noqa: E402


def test_order_amplitudes_of_a_synthetic_signal():
    """Orders 1/2, 1, 2 of a sum of sinusoids with a DC part and a 3X that
    must not leak into them."""
    m, revs = 64, 8
    phi = 2 * np.pi * np.arange(m * revs) / m
    x = (3e-6 + 2e-6 * np.cos(0.5 * phi + 0.3) + 5e-5 * np.sin(phi - 1.0) + 7e-6 * np.cos(2 * phi)
         + 4e-6 * np.cos(3 * phi + 0.2))
    half, one, two = dask_sweep.order_amplitudes(x, m)
    np.testing.assert_allclose([half, one, two], [2e-6, 5e-5, 7e-6], rtol=1e-12)
    with pytest.raises(AssertionError):
        dask_sweep.order_amplitudes(x[:m * 3], m)  # an odd number of revolutions


def bits(rows):
    return [[struct.pack("<d", float(r[c])) for c in dask_sweep.CASE_COLUMNS + dask_sweep.FEATURE_COLUMNS]
            for r in rows]


def test_six_cases_on_a_two_worker_local_cluster_equal_a_serial_run(tmp_path):
    from distributed import Client, LocalCluster

    cases = dask_sweep.grid([3000.0, 8000.0], [156e-6], [150e-6, 200e-6, 300e-6])
    assert len(cases) == 6
    options = dict(settle=0.3, revolutions=8, samples_per_rev=64)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        rows = dask_sweep.sweep_dask(client, FMU, cases, **options)
        # Both workers took cases, each from its own extracted FMU.
        dirs = client.run(lambda dask_worker: dask_worker.plugins[dask_sweep.PLUGIN].unzipdir)
    assert len(set(dirs.values())) == 2
    serial = dask_sweep.sweep_serial(FMU, cases, **options)
    assert bits(rows) == bits(serial)

    for r, c in zip(rows, cases):
        assert all(r[k] == c[k] for k in dask_sweep.CASE_COLUMNS)
        assert all(np.isfinite(r[k]) and r[k] >= 0 for k in dask_sweep.FEATURE_COLUMNS)
        assert 0.0 <= r["rub.contact_fraction"] <= 1.0
    # The grid spans the fault: at 3000 rpm the tightest casing is touched
    # all round, the widest hardly; a clear disc has no rub force.
    by = {(r["speed_rpm"], r["rub_clearance"]): r for r in rows}
    assert by[(3000.0, 150e-6)]["rub.contact_fraction"] == 1.0
    assert by[(3000.0, 300e-6)]["rub.contact_fraction"] < 0.1
    assert all((r["rub.normal_force_max"] > 0) == (r["rub.contact_fraction"] > 0) for r in rows)

    out = tmp_path / "sweep.csv"
    dask_sweep.write_table(rows, out)
    with open(out) as f:
        table = list(csv.reader(f))
    assert table[0] == list(dask_sweep.CASE_COLUMNS + dask_sweep.FEATURE_COLUMNS)
    back = [dict(zip(table[0], map(float, line))) for line in table[2:]]
    assert bits(back) == bits(rows), "the CSV holds every bit"
