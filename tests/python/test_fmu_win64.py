"""The Windows binaries, built from Linux with mingw-w64, run under wine64 by
a small C loader (tests/loader/fmu_loader.c, compiled with mingw): 1 s at
3000 rpm with both faults, outputs equal to the Linux binaries' bit for bit
(the same loader compiled for Linux); each DLL exports exactly its FMI
functions and imports no DLL beyond Windows' own.

Without mingw or wine the tests skip, unless ROTORBED_REQUIRE_WINE=1
(scripts/test sets it: there they must run)."""

import os
import pathlib
import shutil
import subprocess
import zipfile

import pytest
from fmpy import read_model_description

from rotorbed_fmu import FMU, FMU3, REAL_OUTPUTS, TARGET

HERE = pathlib.Path(__file__).resolve().parent
LOADER = HERE.parent / "loader"
MINGW = shutil.which("x86_64-w64-mingw32-gcc")
WINE = next((w for w in (shutil.which("wine64"), "/usr/lib/wine/wine64", shutil.which("wine"))
             if w and os.path.exists(w)), None)
if not (MINGW and WINE) and os.environ.get("ROTORBED_REQUIRE_WINE") == "1":
    raise RuntimeError("ROTORBED_REQUIRE_WINE=1 but mingw-w64 or wine64 is missing (run scripts/setup)")
pytestmark = pytest.mark.skipif(not (MINGW and WINE), reason="needs mingw-w64 and wine64 (scripts/setup)")

# Windows' own DLLs (and its API sets) that a binary may import.
SYSTEM_DLLS = {"kernel32.dll", "msvcrt.dll", "ntdll.dll", "userenv.dll", "ws2_32.dll", "advapi32.dll",
               "bcryptprimitives.dll", "api-ms-win-core-synch-l1-2-0.dll"}
CASES = [(FMU, "2", "linux64", "win64"), (FMU3, "3", "x86_64-linux", "x86_64-windows")]


@pytest.fixture(scope="module")
def build(tmp_path_factory):
    d = tmp_path_factory.mktemp("loader")
    subprocess.run(["cc", "-O2", "-o", str(d / "fmu_loader"), str(LOADER / "fmu_loader.c"), "-ldl"], check=True)
    subprocess.run([MINGW, "-O2", "-o", str(d / "fmu_loader.exe"), str(LOADER / "fmu_loader.c")], check=True)
    subprocess.run([MINGW, "-O2", "-shared", "-o", str(d / "bcryptprimitives.dll"),
                    str(LOADER / "bcryptprimitives.c"), "-ladvapi32"], check=True)
    return d


def args(fmu, version, contact="rub.contact", outputs=REAL_OUTPUTS):
    md = read_model_description(str(fmu))
    token = md.guid if version == "2" else md.instantiationToken
    vr = {v.name: v.valueReference for v in md.modelVariables}
    return [version, token, "1.0", "3000", str(vr["speed"]), str(vr[contact])] + [str(vr[n]) for n in outputs]


def extract(fmu, folder, name, d):
    with zipfile.ZipFile(fmu) as z:
        (d / name).write_bytes(z.read(f"binaries/{folder}/{name}"))
    return d / name


def run_linux(build, fmu, version, folder, name="rotorbed", arguments=None, env=None):
    (build / folder).mkdir(exist_ok=True)
    so = extract(fmu, folder, f"{name}.so", build / folder)
    out = subprocess.run([str(build / "fmu_loader"), str(so)] + (arguments or args(fmu, version)), capture_output=True,
                         text=True, check=True, env=dict(os.environ, **(env or {})))
    return out.stdout


def run_wine(build, fmu, version, folder, name="rotorbed", arguments=None, env=None):
    d = build / folder
    d.mkdir(exist_ok=True)
    dll = extract(fmu, folder, f"{name}.dll", d)
    for f in ("fmu_loader.exe", "bcryptprimitives.dll"):
        shutil.copy(build / f, d / f)
    env = dict(os.environ, WINEDEBUG="-all", WINEPREFIX=str(TARGET / "wine-prefix"), WINEDLLOVERRIDES="mscoree,mshtml=",
               **(env or {}))
    out = subprocess.run([WINE, str(d / "fmu_loader.exe"), dll.name] + (arguments or args(fmu, version)), cwd=d,
                         capture_output=True, text=True, env=env, timeout=600)
    assert out.returncode == 0, out.stderr
    return out.stdout


@pytest.mark.parametrize("fmu,version,linux,windows", CASES, ids=["fmi2", "fmi3"])
def test_win64_outputs_equal_linux64_bit_for_bit(build, fmu, version, linux, windows):
    a = run_linux(build, fmu, version, linux)
    b = run_wine(build, fmu, version, windows)
    rows = a.splitlines()
    assert len(rows) == 11 and len(rows[0].split()) == 1 + len(REAL_OUTPUTS) + 1
    assert b == a
    print(f"{fmu.name}: {windows} = {linux}, last row {rows[-1][:60]}...")


def test_fmi3_binaries_equal_the_fmi2_ones_on_the_same_input(build):
    assert run_linux(build, FMU3, "3", "x86_64-linux") == run_linux(build, FMU, "2", "linux64")


def objdump(dll):
    return subprocess.run(["x86_64-w64-mingw32-objdump", "-p", str(dll)], capture_output=True, text=True,
                          check=True).stdout


@pytest.mark.parametrize("fmu,version,linux,windows", CASES, ids=["fmi2", "fmi3"])
def test_dll_exports_exactly_the_fmi_functions_and_imports_only_windows_dlls(build, fmu, version, linux, windows,
                                                                           tmp_path):
    dll = extract(fmu, windows, "rotorbed.dll", tmp_path)
    text = objdump(dll)
    table = text.split("[Ordinal/Name Pointer] Table")[1].split("\n\n")[0]
    exports = sorted(line.split("]")[1].strip() for line in table.strip().splitlines())
    so = extract(fmu, linux, "rotorbed.so", tmp_path)
    nm = subprocess.run(["nm", "-D", "--defined-only", str(so)], capture_output=True, text=True, check=True).stdout
    assert exports == sorted(line.split()[-1] for line in nm.splitlines())
    assert all(e.startswith(f"fmi{version}") for e in exports) and len(exports) == (34 if version == "2" else 75)
    imports = {line.split(":")[1].strip().lower() for line in text.splitlines() if "DLL Name:" in line}
    assert imports <= SYSTEM_DLLS, imports - SYSTEM_DLLS
    print(f"{fmu.name}: {windows}/rotorbed.dll {dll.stat().st_size} bytes, imports {sorted(imports)}")


@pytest.mark.parametrize("version,linux,windows", [("2", "linux64", "win64"), ("3", "x86_64-linux", "x86_64-windows")],
                         ids=["fmi2", "fmi3"])
def test_a_rotor_files_fmu_on_win64_equals_linux64_bit_for_bit(build, version, linux, windows, tmp_path):
    """The FMU of rotors/overhung.toml (`rotorbed fmu`): its one binary for
    any rotor reads the rotor from resources/ on Windows as on Linux, and
    gives the same outputs to the bit over 1 s at 3000 rpm."""
    fmu = tmp_path / "overhung.fmu"
    rotorbed = TARGET / "release" / "rotorbed"
    subprocess.run([str(rotorbed), "fmu", "--rotor", str(HERE.parents[1] / "rotors" / "overhung.toml"), "--out",
                    str(fmu), "--fmi", version], check=True, capture_output=True)
    unzipped = tmp_path / "unzipped"
    zipfile.ZipFile(fmu).extractall(unzipped)
    resources = unzipped / "resources"
    md = read_model_description(str(fmu))
    outputs = [v.name for v in md.modelVariables if v.causality == "output" and v.type != "Boolean"]
    arguments = args(fmu, version, contact="wear_ring.contact", outputs=outputs)
    # FMI 2.0 takes a file URI, FMI 3.0 a path; wine maps Z: to the root.
    windows_path = "Z:" + str(resources).replace("/", "\\") + "\\"
    linux_env = {"FMU_RESOURCES": resources.as_uri() if version == "2" else str(resources) + "/"}
    wine_env = {"FMU_RESOURCES": "file:///" + windows_path.replace("\\", "/") if version == "2" else windows_path}
    a = run_linux(build, fmu, version, linux, "rotorbed_rotor", arguments, linux_env)
    b = run_wine(build, fmu, version, windows, "rotorbed_rotor", arguments, wine_env)
    rows = a.splitlines()
    assert len(rows) == 11 and len(rows[0].split()) == 1 + len(outputs) + 1
    assert b == a
    print(f"overhung FMI {version}: {windows} = {linux}, last row {rows[-1][:60]}...")
