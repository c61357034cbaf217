"""Where ROSS's and rotorbed's frequencies of the tapered, hollow fixture
rotor part: ROSS's with its mesh refined. Every shaft element of
tests/fixtures/ross/tapered_three_bearing.toml split into k (diameters
linear along it), k = 1, 2, 4, 8, the first eight oscillating lateral
damped frequencies at rest (rad/s). rotorbed's at k = 1 are printed beside
them (`rotorbed modes --rotor … --model full --speed-rpm 0 --json`).

Run by `scripts/ross-fixtures --mesh-check` in .venv-ross (ROSS 3.1.0).
"""
import json
import math
import os
import pathlib
import subprocess
import warnings

import ross as rs

ROOT = pathlib.Path(__file__).resolve().parents[1]
ROTORBED = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target")) / "release" / "rotorbed"
FIXTURE = ROOT / "tests" / "fixtures" / "ross" / "tapered_three_bearing.toml"


def refined(src, k):
    lerp = lambda l, r, t: l + (r - l) * t
    shafts = [
        rs.ShaftElement(L=e.L / k, idl=lerp(e.idl, e.idr, j / k), odl=lerp(e.odl, e.odr, j / k),
                        idr=lerp(e.idl, e.idr, (j + 1) / k), odr=lerp(e.odl, e.odr, (j + 1) / k),
                        material=e.material, n=e.n * k + j, shear_effects=True, rotary_inertia=True, gyroscopic=True)
        for e in src.shaft_elements for j in range(k)
    ]
    disks = [rs.DiskElement(n=d.n * k, m=d.m, Id=d.Id, Ip=d.Ip) for d in src.disk_elements]
    bearings = []
    for b in src.bearing_elements:
        moved = b.__class__.__new__(b.__class__)
        moved.__dict__.update(b.__dict__)
        moved.n, moved.n_l, moved.n_link = b.n * k, b.n * k, None
        bearings.append(moved)
    return rs.Rotor(shafts, disks, bearings)


def lateral(rotor):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        m = rotor.run_modal(0.0, num_modes=40)
    return [float(m.wd[i]) for i in range(len(m.wd))
            if m.shapes[i].mode_type == "Lateral" and m.damping_ratio[i] < 0.5][:8]


def main():
    src = rs.Rotor.load(str(FIXTURE))
    out = subprocess.run([str(ROTORBED), "modes", "--rotor", str(FIXTURE), "--model", "full", "--speed-rpm", "0",
                          "--json"], check=True, capture_output=True, text=True).stdout
    ours = [2 * math.pi * m["frequency_hz"] for m in json.loads(out)["modes"]][:8]
    print("rotorbed, k = 1:", " ".join(f"{w:.2f}" for w in ours))
    for k in (1, 2, 4, 8):
        theirs = lateral(refined(src, k))
        worst = max(abs(a - b) / a for a, b in zip(ours, theirs))
        print(f"ROSS, k = {k}:    ", " ".join(f"{w:.2f}" for w in theirs), f"  (from rotorbed's: {100 * worst:.3f} %)")


if __name__ == "__main__":
    main()
