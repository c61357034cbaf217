"""The archives (the rotorbed FMUs and the drive FMU): reference results
inside each FMU (fmi-ls-ref) reproduced by simulating it; each binary exports
exactly its FMI functions; the sizes, for docs/fmu.md."""

import io
import shutil
import subprocess
import zipfile

import numpy as np
import pytest
from fmpy import simulate_fmu

from rotorbed_fmu import FMU, FMU3, TARGET

LS = "extra/org.fmi-standard.fmi-ls-ref"
DRIVE = TARGET / "fmu" / "rotorbed_drive.fmu"


def read_csv(data):
    text = data.decode()
    header = text.splitlines()[0].split(",")
    rows = np.loadtxt(io.StringIO(text), delimiter=",", skiprows=1, ndmin=2)
    return header, rows


@pytest.mark.parametrize("fmu,model,inp", [(FMU, "rotorbed", "speed"), (FMU3, "rotorbed", "speed"),
                                           (DRIVE, "rotorbed_drive", "load_torque")],
                         ids=["fmi2", "fmi3", "drive"])
def test_reference_results_are_reproduced_by_simulating_the_fmu(fmu, model, inp):
    """fmpy simulates the experiment of the manifest from the stimuli; every
    output (of the model description) at every communication point equals
    the reference bit for bit."""
    from fmpy import read_model_description
    outputs = sum(v.causality == "output" for v in read_model_description(str(fmu)).modelVariables)
    with zipfile.ZipFile(fmu) as z:
        manifest = z.read(f"{LS}/fmi-ls-manifest.xml").decode()
        assert 'fmi-ls:fmi-ls-name="org.fmi-standard.fmi-ls-ref"' in manifest
        assert f'<Stimuli source="{model}_in.csv"/>' in manifest and f'<References source="{model}_ref.csv"/>' in manifest
        in_names, inputs = read_csv(z.read(f"{LS}/{model}_in.csv"))
        names, ref = read_csv(z.read(f"{LS}/{model}_ref.csv"))
        assert "fmi-ls-ref.html" in z.read("documentation/index.html").decode()
    assert in_names == ["time", inp] and names[0] == "time" and len(names) == 1 + outputs
    assert np.all(inputs[:, 1:] == inputs[0, 1:]), "constant stimuli"
    # The stimuli are constant: given one sample fmpy holds it exactly (given
    # two, its linear interpolation w0 v + (1 - w0) v rounds the constant by
    # an ulp at some points).
    signal = np.array([tuple(inputs[0])], dtype=[(n, np.float64) for n in in_names])
    stop, step = float(inputs[-1, 0]), float(ref[1, 0] - ref[0, 0])
    res = simulate_fmu(str(fmu), stop_time=stop, output_interval=step, input=signal, output=names[1:])
    assert len(res) == len(ref) == 1001
    for i, n in enumerate(names):
        assert np.array_equal(res[n].astype(float), ref[:, i]), n
    if model == "rotorbed":
        assert ref[:, names.index("rub.normal_force")].max() > 0, "the reference run rubs"


def exported(binary):
    out = subprocess.run(["nm", "-D", "--defined-only", str(binary)], capture_output=True, text=True, check=True)
    return sorted(line.split()[-1] for line in out.stdout.splitlines())


def header_functions(version):
    """The functions of the standard's header (fmi-sys's copy), by name."""
    import glob
    import re
    paths = glob.glob(str(TARGET / "release/build/fmi-sys-*/out" / f"fmi{version}_bindings.rs"))
    text = open(paths[0]).read()
    return sorted(set(re.findall(rf"pub type (fmi{version}\w+)TYPE", text)))


@pytest.mark.skipif(shutil.which("nm") is None, reason="needs binutils' nm")
@pytest.mark.parametrize("fmu,folder,version,model", [(FMU, "linux64", 2, "rotorbed"), (FMU3, "x86_64-linux", 3, "rotorbed"),
                                                      (DRIVE, "linux64", 2, "rotorbed_drive")],
                         ids=["fmi2", "fmi3", "drive"])
def test_the_binary_exports_exactly_the_fmi_functions_and_is_stripped(fmu, folder, version, model, tmp_path):
    with zipfile.ZipFile(fmu) as z:
        so = tmp_path / f"{model}.so"
        so.write_bytes(z.read(f"binaries/{folder}/{model}.so"))
    names = exported(so)
    header = header_functions(version)
    if version == 3:
        assert names == header  # every function of fmi3Functions.h (fmpy loads them all)
    else:
        # the common and Co-Simulation functions of fmi2Functions.h (no Model Exchange)
        me = {"fmi2EnterEventMode", "fmi2NewDiscreteStates", "fmi2EnterContinuousTimeMode",
              "fmi2CompletedIntegratorStep", "fmi2SetTime", "fmi2SetContinuousStates", "fmi2GetDerivatives",
              "fmi2GetEventIndicators", "fmi2GetContinuousStates", "fmi2GetNominalsOfContinuousStates"}
        assert names == sorted(set(header) - me)
    sections = subprocess.run(["readelf", "-S", str(so)], capture_output=True, text=True, check=True).stdout
    assert ".debug_info" not in sections and ".symtab" not in sections
    print(f"{fmu.name}: binaries/{folder}/{model}.so {so.stat().st_size} bytes, archive {fmu.stat().st_size} bytes")
