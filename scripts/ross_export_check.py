"""The export round trip with ROSS: rotorbed writes a rotor as ROSS saves
one (`rotorbed export-ross`), ROSS loads it (`Rotor.load`) and computes its
damped modes (`run_modal`), and they must be rotorbed's own (`rotorbed modes
--model full --json`) at the same speeds: the first eight oscillating ones
(damping ratio below 0.5, in order of frequency), frequencies and damping
ratios within 1e-4 relative (or 1e-4 absolute for a damping ratio).

Run by `scripts/ross-fixtures --export-check` in .venv-ross (ROSS 3.1.0);
prints one line a rotor and speed, exits 1 on a miss. Needs the rotorbed
binary: target/release/rotorbed (cargo build --release --bin rotorbed).
"""
import json
import math
import os
import pathlib
import subprocess
import sys
import tempfile
import warnings

import ross as rs

ROOT = pathlib.Path(__file__).resolve().parents[1]
ROTORBED = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target")) / "release" / "rotorbed"
RPM = math.pi / 30.0
# A film rotor (its films linearised over the export's speed table; its rub
# and unbalance not in ROSS's linear rotor), ROSS's own example, both ways,
# and rotors on pedestals (written as point masses on supports, the bearings
# linked to them): films on two pedestals (one bolt loose: left out, the
# pedestal on its linear support) and the imported ROSS pedestal fixture;
# a section of two layers (written as two elements at one n); elements
# with damping pairs of their own that differ (written element by element).
ROTORS = [ROOT / "rotors" / "overhung.toml", ROOT / "rotors" / "ross-example.toml",
          ROOT / "tests" / "fixtures" / "ross" / "rotor_example.toml", ROOT / "rotors" / "loose-left.toml",
          ROOT / "tests" / "fixtures" / "ross" / "pedestal_support.toml",
          ROOT / "tests" / "fixtures" / "ross" / "sleeved_shaft.toml",
          ROOT / "tests" / "fixtures" / "ross" / "element_damping_varied.toml"]
SPEEDS_RPM = [1000.0, 3000.0, 6000.0]


def rotorbed_modes(path, rpm):
    out = subprocess.run([str(ROTORBED), "modes", "--rotor", str(path), "--model", "full", "--speed-rpm", repr(rpm),
                          "--json", "--max-hz", "5000"], check=True, capture_output=True, text=True).stdout
    return [(2 * math.pi * m["frequency_hz"], m["damping_ratio"]) for m in json.loads(out)["modes"]][:8]


def main():
    misses = 0
    with tempfile.TemporaryDirectory() as tmp:
        for rotor in ROTORS:
            exported = pathlib.Path(tmp) / f"{rotor.stem}-ross.toml"
            subprocess.run([str(ROTORBED), "export-ross", str(rotor), "--out", str(exported)], check=True,
                           capture_output=True)
            ross_rotor = rs.Rotor.load(str(exported))
            for rpm in SPEEDS_RPM:
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore")
                    modal = ross_rotor.run_modal(rpm * RPM, num_modes=40)
                # ROSS's nodes have 6 DoF: its lateral modes only (rotorbed's are all lateral).
                theirs = [(float(modal.wd[i]), float(modal.damping_ratio[i])) for i in range(len(modal.wd))
                          if modal.shapes[i].mode_type == "Lateral" and modal.damping_ratio[i] < 0.5][:8]
                ours = rotorbed_modes(rotor, rpm)
                df = max(abs(a[0] - b[0]) / b[0] for a, b in zip(ours, theirs))
                dz = max(abs(a[1] - b[1]) / max(abs(b[1]), 1.0) for a, b in zip(ours, theirs))
                ok = len(ours) == len(theirs) == 8 and df <= 1e-4 and dz <= 1e-4
                misses += not ok
                print(f"{rotor.relative_to(ROOT)} at {rpm:.0f} rpm: ROSS's modes of the export against rotorbed's: "
                      f"frequencies within {df:.1e}, damping ratios within {dz:.1e} {'ok' if ok else 'MISS'}")
    sys.exit(1 if misses else 0)


if __name__ == "__main__":
    main()
