"""Writes the ROSS fixtures of tests/fixtures/ross/: rotors saved by ROSS and
ROSS's own modal results for them, for Rust tests that check rotorbed against
ROSS without ROSS installed.

How they were made: `scripts/ross-fixtures`, which makes the venv .venv-ross
(CPython >= 3.13) from the pins in scripts/ross-fixtures.requirements.txt
(ross-rotordynamics 3.1.0, numpy 2.5.5, scipy 1.18.1, ...) and runs this file
with PYTHONHASHSEED=0 and one BLAS thread. To remake them: run
`scripts/ross-fixtures` (`scripts/ross-fixtures --check` remakes them in a
temporary folder and diffs with the committed ones). Same pins, same
machine: same files, byte for byte (on another CPU or BLAS the last of the
10 digits of a modal result, or ROSS's whirl word where it is round-off, may
differ: see the notes in the .modal.json files).

Rotors (the <name> of each file):
  rotor_example               ROSS's rs.rotor_example()
  rotor_example_with_damping  ROSS's rs.rotor_example_with_damping()
  tapered_three_bearing       built below: 12 steel shaft elements (hollow,
                              tapered, both), two discs, three bearings (one
                              tabulated against `speed`, one against
                              `frequency`, cross-coupled and anisotropic, and
                              one constant)
  pedestal_support            built below: rotor_example()'s shaft and discs,
                              its left bearing (cross-coupled, against speed)
                              linked to a point mass on a spring-damper to
                              the ground (ROSS's model of a pedestal)
  sleeved_shaft               built below: rotor_example()'s shaft and discs
                              with an aluminium sleeve over two elements (a
                              second ShaftElement at each one's n: ROSS's
                              layers of one section)
  element_damping             built below: rotor_example() with each shaft
                              element's own damping (beta = 2e-4 s, alpha 0)
                              in place of a global pair
  element_damping_varied      built below: sleeved_shaft() with a damping
                              pair of its own on every element and sleeve,
                              differing from element to element (alpha up to
                              6 1/s, beta 5e-5 to 2e-4 s): non-proportional

Files, for each rotor:
  <name>.toml        rotor.save(path) exactly as ROSS writes it;
  <name>.modal.json  rotor.run_modal(speed, num_modes=40) at 0, 500 and
                     1000 rad/s: the first 12 modes as ROSS lists them (wd,
                     wn, log_dec, damping ratio, ROSS's whirl and mode type,
                     and a round-off-proof whirl) and the first 12 lateral
                     ones;
  <name>.info.json   ROSS's mass, nodes, each element's geometry, material,
                     shear coefficient and derived section data, discs,
                     bearings with their tables and the coefficients ROSS
                     evaluates at the modal speeds and beyond the table ends,
                     and the rules (ROSS's own, read in its source) behind
                     them.

Units are SI throughout (m, kg, N/m, N*s/m, kg*m^2, rad/s), as ROSS's.
"""

import contextlib
import io
import json
import math
import os
import platform
import sys
import warnings
from pathlib import Path


@contextlib.contextmanager
def quiet():
    """Silence stdout and stderr, Python's and the C libraries' (file descriptors 1, 2)."""
    sys.stdout.flush()
    sys.stderr.flush()
    saved = [os.dup(1), os.dup(2)]
    with open(os.devnull, "w") as null:
        os.dup2(null.fileno(), 1)
        os.dup2(null.fileno(), 2)
        try:
            with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore")
                    yield
        finally:
            sys.stdout.flush()
            sys.stderr.flush()
            os.dup2(saved[0], 1)
            os.dup2(saved[1], 2)
            os.close(saved[0])
            os.close(saved[1])


# ROSS imports ccp, which looks for the REFPROP library and prints about it.
with quiet():
    import ross as rs

import numpy as np
import scipy

SPEEDS = [0.0, 500.0, 1000.0]  # rad/s
N_MODES = 12
# Modes asked of run_modal (it returns num_modes // 2 of them): enough that
# the first 12 lateral ones are among them.
NUM_MODES_ARG = 40
SIG = 12  # significant digits kept for floats written by this script
# ... and for the modal results: ARPACK (run_modal's default solver) gives
# them to about 1e-11 relative, so 10 digits are the same on every run.
SIG_MODAL = 10
# A node's orbit whose |kappa| (minor/major axis, signed: + forward) is below
# this is a line as far as round-off can tell: its whirl is noise.
KAPPA_TOL = 1e-3
# Nodes whose orbit's major axis is below this fraction of the mode's largest
# stand still in that mode.
MOVING = 1e-6


# ---------------------------------------------------------------- rotors ---


def tapered_three_bearing():
    """12 steel elements over 1.5 m: solid, hollow, tapered (solid and hollow,
    outer and inner diameters both changing), a disc from geometry between the
    first two bearings and a lumped disc at the overhung end, three bearings."""
    steel = rs.materials.steel  # rho 7810, E 211e9, G_s 81.2e9
    # (L, idl, odl, idr, odr) in m
    geometry = [
        (0.10, 0.000, 0.060, 0.000, 0.060),  # 0  solid
        (0.12, 0.000, 0.060, 0.000, 0.080),  # 1  tapered solid
        (0.15, 0.030, 0.080, 0.030, 0.080),  # 2  hollow
        (0.15, 0.030, 0.080, 0.030, 0.080),  # 3  hollow
        (0.10, 0.030, 0.080, 0.020, 0.100),  # 4  tapered hollow (bore narrows, od grows)
        (0.10, 0.020, 0.100, 0.020, 0.100),  # 5  hollow
        (0.10, 0.020, 0.100, 0.030, 0.080),  # 6  tapered hollow (mirror of 4)
        (0.15, 0.030, 0.080, 0.030, 0.080),  # 7  hollow
        (0.15, 0.030, 0.080, 0.030, 0.080),  # 8  hollow
        (0.12, 0.030, 0.080, 0.020, 0.060),  # 9  tapered hollow (both shrink)
        (0.10, 0.020, 0.060, 0.020, 0.060),  # 10 hollow
        (0.16, 0.000, 0.060, 0.000, 0.050),  # 11 tapered solid, overhung
    ]
    shaft = [
        rs.ShaftElement(
            L=L,
            idl=idl,
            odl=odl,
            idr=idr,
            odr=odr,
            material=steel,
            shear_effects=True,
            rotary_inertia=True,
            gyroscopic=True,
        )
        for (L, idl, odl, idr, odr) in geometry
    ]
    disks = [
        rs.DiskElement.from_geometry(n=5, material=steel, width=0.08, i_d=0.10, o_d=0.40),
        rs.DiskElement(n=12, m=12.0, Id=0.06, Ip=0.11),
    ]

    # Bearing 0 (node 1): a fluid-film-like table against the rotor speed
    # (ROSS 3's `speed` axis), anisotropic and cross-coupled, 6 uneven points
    # so that 500 and 1000 rad/s fall between them.
    speed = [0.0, 150.0, 300.0, 600.0, 900.0, 1200.0]
    bearing0 = rs.BearingElement(
        n=1,
        kxx=[2.0e7, 1.9e7, 1.8e7, 1.6e7, 1.45e7, 1.35e7],
        kyy=[3.0e7, 2.9e7, 2.75e7, 2.5e7, 2.3e7, 2.15e7],
        kxy=[0.0, 2.0e6, 3.5e6, 5.5e6, 7.0e6, 8.0e6],
        kyx=[0.0, -2.5e6, -4.0e6, -6.5e6, -8.0e6, -9.0e6],
        cxx=[4.0e4, 3.6e4, 3.2e4, 2.6e4, 2.2e4, 2.0e4],
        cyy=[5.0e4, 4.6e4, 4.1e4, 3.4e4, 2.9e4, 2.6e4],
        cxy=[0.0, 1.0e3, 1.8e3, 2.9e3, 3.6e3, 4.0e3],
        cyx=[0.0, 1.2e3, 2.0e3, 3.2e3, 4.0e3, 4.5e3],
        speed=speed,
    )
    # Bearing 1 (node 9): the same kind of data against `frequency` (in
    # ROSS 3 a whirl-frequency axis; run_modal's default evaluates it at
    # frequency = rotor speed), 5 points, with linear interpolation.
    frequency = [0.0, 250.0, 500.0, 750.0, 1100.0]
    bearing1 = rs.BearingElement(
        n=9,
        kxx=[1.5e7, 1.45e7, 1.35e7, 1.25e7, 1.1e7],
        kyy=[1.2e7, 1.18e7, 1.12e7, 1.05e7, 0.95e7],
        kxy=[0.0, 1.5e6, 2.8e6, 3.8e6, 4.8e6],
        kyx=[0.0, -1.2e6, -2.4e6, -3.4e6, -4.4e6],
        cxx=[3.0e4, 2.8e4, 2.5e4, 2.2e4, 1.9e4],
        cyy=[2.5e4, 2.4e4, 2.2e4, 2.0e4, 1.7e4],
        cxy=[0.0, -500.0, -900.0, -1200.0, -1500.0],
        cyx=[0.0, 600.0, 1000.0, 1300.0, 1600.0],
        frequency=frequency,
        interpolation="linear",
    )
    # Bearing 2 (node 11): constant, anisotropic, damped.
    bearing2 = rs.BearingElement(n=11, kxx=8.0e6, kyy=1.0e7, cxx=1.5e3, cyy=2.0e3)

    return rs.Rotor(shaft, disks, [bearing0, bearing1, bearing2])


def pedestal_support():
    """ROSS's rotor_example() shaft and discs (6 steel elements of 50 mm, discs
    at nodes 2 and 4) with its left bearing on a support mass, as ROSS models a
    pedestal: the bearing (cross-coupled, against `speed`) at node 0 links
    (`n_link`) to a point mass at node 7, beyond the shaft's nodes 0-6, which
    stands on a constant anisotropic spring-damper to the ground; the right
    bearing at node 6 on the ground."""
    steel = rs.materials.steel
    shaft = [
        rs.ShaftElement(
            L=0.25, idl=0.0, odl=0.05, material=steel, shear_effects=True, rotary_inertia=True, gyroscopic=True
        )
        for _ in range(6)
    ]
    disks = [
        rs.DiskElement.from_geometry(n=2, material=steel, width=0.07, i_d=0.05, o_d=0.28),
        rs.DiskElement.from_geometry(n=4, material=steel, width=0.07, i_d=0.05, o_d=0.28),
    ]
    speed = [0.0, 300.0, 600.0, 900.0, 1200.0]
    journal = rs.BearingElement(
        n=0,
        n_link=7,
        kxx=[1.0e7, 0.95e7, 0.9e7, 0.85e7, 0.8e7],
        kyy=[1.4e7, 1.35e7, 1.3e7, 1.2e7, 1.1e7],
        kxy=[0.0, 1.0e6, 1.8e6, 2.4e6, 2.8e6],
        kyx=[0.0, -1.2e6, -2.0e6, -2.6e6, -3.0e6],
        cxx=[2.0e3, 1.9e3, 1.7e3, 1.5e3, 1.4e3],
        cyy=[2.5e3, 2.3e3, 2.1e3, 1.9e3, 1.7e3],
        speed=speed,
        tag="Journal 0",
    )
    support = rs.BearingElement(n=7, kxx=2.0e7, kyy=3.5e7, cxx=4.0e3, cyy=6.0e3, tag="Support 0")
    pedestal = rs.PointMass(n=7, m=12.0, tag="Pedestal 0")
    right = rs.BearingElement(n=6, kxx=1.0e6, kyy=0.8e6, cxx=50.0, cyy=40.0, tag="Bearing 1")
    return rs.Rotor(shaft, disks, [journal, support, right], point_mass_elements=[pedestal])


def sleeved_shaft():
    """ROSS's rotor_example() shaft and discs (6 steel elements of 50 mm, discs
    at nodes 2 and 4, bearings at nodes 0 and 6) with a sleeve of another
    material over elements 2 and 3: a hollow aluminium ShaftElement (50/70 mm)
    at the same n as the steel one under it, which ROSS adds in parallel as a
    layer of that section (each element with its own shear coefficient)."""
    steel = rs.materials.steel
    aluminium = rs.Material(name="Aluminium", rho=2700.0, E=70.0e9, G_s=26.3e9)
    flags = dict(shear_effects=True, rotary_inertia=True, gyroscopic=True)
    shaft = [rs.ShaftElement(n=i, L=0.25, idl=0.0, odl=0.05, material=steel, **flags) for i in range(6)]
    sleeve = [rs.ShaftElement(n=i, L=0.25, idl=0.05, odl=0.07, material=aluminium, **flags) for i in (2, 3)]
    disks = [
        rs.DiskElement.from_geometry(n=2, material=steel, width=0.07, i_d=0.05, o_d=0.28),
        rs.DiskElement.from_geometry(n=4, material=steel, width=0.07, i_d=0.05, o_d=0.28),
    ]
    bearings = [
        rs.BearingElement(n=0, kxx=1.0e6, kyy=8.0e5, cxx=2.0e3, cyy=1.5e3),
        rs.BearingElement(n=6, kxx=1.0e6, kyy=8.0e5, cxx=2.0e3, cyy=1.5e3),
    ]
    return rs.Rotor(shaft + sleeve, disks, bearings)


def element_damping():
    """ROSS's rotor_example() with each shaft element's own stiffness-
    proportional damping (beta = 2e-4 s, alpha = 0) in place of a global
    pair: ROSS sums the elements' alpha M_e + beta K_e."""
    rotor = rs.rotor_example()
    shaft = [
        rs.ShaftElement(n=e.n, L=e.L, idl=e.idl, odl=e.odl, idr=e.idr, odr=e.odr, material=e.material,
                        shear_effects=True, rotary_inertia=True, gyroscopic=True, alpha=0.0, beta=2.0e-4)
        for e in rotor.shaft_elements
    ]
    return rs.Rotor(shaft, rotor.disk_elements, rotor.bearing_elements)


def element_damping_varied():
    """sleeved_shaft() with each element's own (alpha, beta), differing
    from element to element and on the sleeves: ROSS sums alpha_e M_e +
    beta_e K_e over the shaft elements, its discs undamped, a damping no
    one Rayleigh pair of the rotor is."""
    rotor = sleeved_shaft()
    pairs = [(0.0, 5.0e-5), (3.0, 1.0e-4), (6.0, 2.0e-4), (0.0, 2.0e-4), (3.0, 5.0e-5), (6.0, 1.0e-4)]
    sleeve = {2: (0.0, 2.0e-4), 3: (6.0, 5.0e-5)}
    shaft = []
    for e in rotor.shaft_elements:
        alpha, beta = sleeve[e.n] if e.material.name == "Aluminium" else pairs[e.n]
        shaft.append(rs.ShaftElement(n=e.n, L=e.L, idl=e.idl, odl=e.odl, idr=e.idr, odr=e.odr,
                                     material=e.material, shear_effects=True, rotary_inertia=True,
                                     gyroscopic=True, alpha=alpha, beta=beta))
    return rs.Rotor(shaft, rotor.disk_elements, rotor.bearing_elements)


ROTORS = {
    "rotor_example": rs.rotor_example,
    "rotor_example_with_damping": rs.rotor_example_with_damping,
    "tapered_three_bearing": tapered_three_bearing,
    "pedestal_support": pedestal_support,
    "sleeved_shaft": sleeved_shaft,
    "element_damping": element_damping,
    "element_damping_varied": element_damping_varied,
}


# --------------------------------------------------------------- helpers ---


def num(x, sig=SIG):
    """A float rounded to `sig` significant digits (no -0.0, no numpy types)."""
    x = float(x)
    if not math.isfinite(x):
        return None if math.isnan(x) else x
    if x == 0.0:
        return 0.0
    return float(f"{x:.{sig}g}") + 0.0


def small(x, scale, sig=SIG):
    """`num`, with values below 1e-10 * scale (round-off) written as 0."""
    x = float(x)
    if math.isfinite(x) and abs(x) < 1e-10 * scale:
        return 0.0
    return num(x, sig)


def nums(xs, sig=SIG):
    return [num(x, sig) for x in np.ravel(xs)]


def versions():
    return {
        "ross": rs.__version__,
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "python": platform.python_version(),
    }


def counts(rotor):
    return {
        "nodes": len(rotor.nodes),
        "shaft_elements": len(rotor.shaft_elements),
        "disk_elements": len(rotor.disk_elements),
        "bearing_elements": len(rotor.bearing_elements),
        "elements": len(rotor.elements),
        "dof_per_node": int(rotor.number_dof),
        "ndof": int(rotor.ndof),
    }


def to_json(x, indent=0):
    """JSON with one item a line, except lists and dicts of scalars, on one line."""
    pad = " " * indent
    if isinstance(x, dict):
        if all(not isinstance(v, (dict, list)) for v in x.values()) and len(x) <= 12:
            return json.dumps(x, ensure_ascii=False)
        items = [f'{pad} {json.dumps(k)}: {to_json(v, indent + 1)}' for k, v in x.items()]
        return "{\n" + ",\n".join(items) + "\n" + pad + "}"
    if isinstance(x, list):
        if all(not isinstance(v, (dict, list)) for v in x):
            return "[" + ", ".join(json.dumps(v, ensure_ascii=False) for v in x) + "]"
        items = [pad + " " + to_json(v, indent + 1) for v in x]
        return "[\n" + ",\n".join(items) + "\n" + pad + "]"
    return json.dumps(x, ensure_ascii=False)


def write_json(path, data):
    text = to_json(data) + "\n"
    assert json.loads(text) == data
    path.write_text(text)


# ----------------------------------------------------------------- modal ---


def whirl_of_moving_nodes(orbits, speed):
    """The whirl of a mode from the nodes that move, and whether it is sure.

    ROSS classifies every node's orbit, including nodes that stand still in
    the mode (the middle node of an antisymmetric mode of a symmetric rotor,
    major axis ~1e-12 of the largest): their kappa is round-off and can make
    ROSS say 'Mixed' on one run and 'Backward' on the next."""
    major = np.array([o.major_axis for o in orbits])
    kappa = np.array([o.kappa for o in orbits])
    moving = kappa[major >= MOVING * major.max()]
    lo, hi = float(moving.min()), float(moving.max())
    if lo > 0:
        whirl = "Forward"
    elif hi <= 0:
        whirl = "Backward"
    else:
        whirl = "Mixed"
    robust = speed > 0 and (
        lo > KAPPA_TOL or hi < -KAPPA_TOL or (lo < -KAPPA_TOL and hi > KAPPA_TOL)
    )
    return {
        "kappa_min": round(lo, 3) + 0.0,
        "kappa_max": round(hi, 3) + 0.0,
        "whirl_moving": whirl,
        "whirl_robust": bool(robust),
    }


def modal(name, rotor):
    speeds = []
    for speed in SPEEDS:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            res = rotor.run_modal(speed, num_modes=NUM_MODES_ARG)
        whirl = list(res.whirl_direction())
        modes = []
        for i in range(len(res.wd)):
            shape = res.shapes[i]
            mode = {
                "index": i,
                "wd": num(res.wd[i], SIG_MODAL),
                "wn": num(res.wn[i], SIG_MODAL),
                "log_dec": small(res.log_dec[i], 1.0, SIG_MODAL),
                "damping_ratio": small(res.damping_ratio[i], 1.0, SIG_MODAL),
                "whirl": str(whirl[i]),
                "mode_type": shape.mode_type,
            }
            if shape.orbits:
                mode.update(whirl_of_moving_nodes(shape.orbits, speed))
            modes.append(mode)
        lateral = [m for m in modes if m["mode_type"] == "Lateral"]
        if len(lateral) < N_MODES or len(modes) < N_MODES:
            raise SystemExit(f"{name}: too few modes at {speed} rad/s; raise NUM_MODES_ARG")
        speeds.append(
            {
                "speed": num(speed),
                "modes": modes[:N_MODES],
                "lateral_modes": lateral[:N_MODES],
            }
        )
    return {
        "rotor": name,
        "versions": versions(),
        "counts": counts(rotor),
        "call": (
            f"rotor.run_modal(speed, num_modes={NUM_MODES_ARG}): ROSS's defaults otherwise "
            "(sparse=True: scipy ARPACK eigs of the state matrix, sigma=1, which='LM', "
            "v0=ones, i.e. the eigenvalues nearest 0; synchronous=False; bearing "
            "coefficients at frequency = speed). The first 12 are ROSS's "
            "run_modal(speed, num_modes=24) to 1e-10."
        ),
        "notes": [
            "Frequencies in rad/s; log_dec = 2*pi*zeta/sqrt(1-zeta^2), "
            "zeta = damping_ratio = -Re(lambda)/|lambda|; wd = Im(lambda), wn = |lambda|.",
            "ROSS's rotors have 6 DoF per node (x, y, z, alpha, beta, theta): "
            "`modes` is ROSS's list as it comes (sorted by wd, eigenvalues with "
            "|lambda| <= 0.1 dropped by ROSS, so no rigid axial/torsional modes) "
            "and may hold axial or torsional modes (mode_type 'Axial'/'Torsional', "
            "whirl 'None'); `lateral_modes` keeps the first 12 with mode_type "
            "'Lateral', each with its index in ROSS's list.",
            "whirl is ROSS's ModalResults.whirl_direction(): 'Forward'/'Backward' "
            "when every node's orbit turns that way (the sign of the orbit's kappa = "
            "+-minor/major axis, + forward), else 'Mixed'. ROSS counts nodes that "
            "stand still in the mode (the middle node of an antisymmetric mode of a "
            "symmetric rotor, major axis ~1e-12), whose kappa is round-off, and at "
            "speed 0 the modes of these rotors are planar (kappa ~ 0 everywhere): "
            "there ROSS's whirl flips with the summation order or the BLAS threads. "
            f"So: kappa_min/kappa_max are the range of kappa over the nodes whose "
            f"major axis is at least {MOVING} of the mode's largest (rounded to 1e-3); "
            "whirl_moving is the whirl from those nodes; whirl_robust is true when "
            f"speed > 0 and their kappa are all beyond +-{KAPPA_TOL} or span both signs "
            "beyond it: compare whirl_moving only there (ROSS's own whirl can still "
            "differ from it there, when a still node tips ROSS's count).",
            "Round-off: remade with another PYTHONHASHSEED or BLAS thread count, wd and "
            "wn agreed to 1e-8 relative (rotor_example_with_damping, 204 DoF with "
            "Rayleigh damping, 4e-9) and log_dec to 3e-7 relative; the other two to "
            "the 10 digits written.",
            f"Floats rounded to {SIG_MODAL} significant digits; log_dec and damping_ratio "
            "below 1e-10 in magnitude written as 0.",
            "sparse=False (dense eig) gives the same modes except for "
            "rotor_example_with_damping at 500 and 1000 rad/s: there its Rayleigh "
            "damping (beta K on every DoF) makes high, overdamped eigenvalues "
            "(|lambda| ~ 1e5, zeta ~ 1) whose tiny imaginary parts sort them first.",
        ],
        "speeds": speeds,
    }


# ------------------------------------------------------------------ info ---

SHEAR_RULES = {
    "source": "ross/shaft_element.py, ShaftElement.__init__",
    "kappa": (
        "Only when shear_effects is true. r = ((idl+idr)/2) / ((odl+odr)/2), the "
        "ratio of the element's mean inner and mean outer diameters (one value "
        "for the whole element, tapered or not), nu = material.Poisson. "
        "shear_method_calc = 'cowper' (default): "
        "kappa = 6 (1+r^2)^2 (1+nu) / ((1+r^2)^2 (7+6 nu) + r^2 (20+12 nu)); "
        "'hutchinson': kappa = 6 (1+r^2)^2 (1+nu) / ((1+r^2)^2 (7+12 nu+4 nu^2) "
        "+ 4 r^2 (5+6 nu+2 nu^2)). Solid section (r = 0), cowper: 6(1+nu)/(7+6nu)."
    ),
    "phi": (
        "phi = 12 E Ie / (G_s kappa A L^2) with A and Ie at mid-length "
        "(A = A_l (1 + a1/2 + b1/4), Ie = Ie_l (1 + a2/2 + b2/4 + gama/8 + delta/16)); "
        "phi = 0 when shear_effects is false."
    ),
    "sections": (
        "A_l = pi (odl^2-idl^2)/4, A_r likewise; Ie_l = pi (odl^4-idl^4)/64, Ie_r "
        "likewise; mass m = rho pi L/12 ((odl^2+odl odr+odr^2) - (idl^2+idl idr+idr^2)) "
        "(a truncated cone, exact)."
    ),
    "tapered": (
        "Conical element after Genta & Gugliotta (1988): with roj=odl/2, rij=idl/2, "
        "rok=odr/2, rik=idr/2, dro=rok-roj, dri=rik-rij: "
        "a1 = 2 pi (roj dro - rij dri)/A_l, b1 = pi (dro^2-dri^2)/A_l, "
        "a2 = pi (roj^3 dro - rij^3 dri)/Ie_l, b2 = 3 pi (roj^2 dro^2 - rij^2 dri^2)/(2 Ie_l), "
        "gama = pi (roj dro^3 - rij dri^3)/Ie_l, delta = pi (dro^4-dri^4)/(4 Ie_l), so "
        "that A(xi) = A_l (1 + a1 xi + b1 xi^2) and Ie(xi) = Ie_l (1 + a2 xi + b2 xi^2 + "
        "gama xi^3 + delta xi^4) along xi = z/L in [0, 1]. The lateral M (translational, "
        "scaled by rho A_l L / (1260 (1+phi)^2)), rotary-inertia Mr (rho Ie_l / (210 L "
        "(1+phi)^2)), K = E/(L^3 (1+phi)^2) (K1 Ie_l/105 + K2 Ie phi A_l/A) and G "
        "(2 rho Ie_l / (210 L (1+phi)^2), the same polynomials as Mr) are polynomials in these coefficients and a "
        "single phi; cylindrical elements are the case a1=b1=a2=...=0. Axial: average "
        "area (A_l+A_r)/2 (bar element); torsion: J = Ie_l + Ie_r (twice the mean Ie)."
    ),
    "dofs": (
        "Per node (x, y, z, alpha, beta, theta); element matrices 12x12 in the "
        "order x0 y0 z0 alpha0 beta0 theta0 x1 y1 z1 alpha1 beta1 theta1; alpha is "
        "the rotation about x (bending in yz), beta about y (bending in xz)."
    ),
    "damping": (
        "Element C = alpha M + beta K from the element's alpha, beta (0 here). "
        "Rotor-level alpha, beta (the TOML's [parameters]) give C0 = alpha M0 + "
        "beta K0 of all non-bearing elements (shafts and discs, every DoF) when not 0."
    ),
}

BEARING_RULES = {
    "source": "ross/bearing_seal_element.py, BearingCoefficient and _AxisInterpolator (ROSS 3.1.0)",
    "axes": (
        "A table is given against `speed` (rotor speed, rad/s), `frequency` "
        "(excitation/whirl frequency, rad/s), both (a 2-D grid, speed rows x "
        "frequency columns) or neither (constant). Each axis must be strictly "
        "increasing. A scalar coefficient next to a table axis is broadcast to "
        "the axis length (so the TOML shows it repeated). ROSS 2 files' `frequency` "
        "is ROSS 3's `speed` (ross/ross_2to3 renames it)."
    ),
    "evaluation": (
        "K(frequency, speed=None): with one value given, the other defaults to it "
        "(synchronous). A `speed` table is read at the rotor speed, a `frequency` "
        "table at the frequency; run_modal(speed) without frequency= evaluates "
        "every table at frequency = speed, so a speed table and a frequency table "
        "with the same numbers give the same modes."
    ),
    "interpolation": (
        "Per axis: 1 point: that value everywhere; 2 points, or interpolation = "
        "'linear': scipy interp1d(kind='linear', fill_value='extrapolate'), i.e. "
        "piecewise linear with the end segments extended; 3+ points and "
        "'pchip' (the default): scipy PchipInterpolator inside [first, last], the "
        "cubic Hermite through the points with slopes d_k: with h_k = x_{k+1}-x_k "
        "and secants s_k = (y_{k+1}-y_k)/h_k, interior d_k = 0 where s_{k-1} and s_k "
        "differ in sign or either is 0, else the weighted harmonic mean "
        "(w1+w2)/d_k = w1/s_{k-1} + w2/s_k, w1 = 2h_k + h_{k-1}, w2 = h_k + 2h_{k-1}; "
        "end slopes by the one-sided three-point formula d_0 = ((2h_0+h_1)s_0 - "
        "h_0 s_1)/(h_0+h_1), set to 0 if its sign differs from s_0's, and to 3 s_0 "
        "if s_0 and s_1 differ in sign and |d_0| > 3|s_0| (the same mirrored at the "
        "last point). Outside [first, last]: the value at the nearer end plus "
        "(x - end) times that end's slope d (linear extrapolation from the end "
        "slope, not the cubic continued). Analyses warn when a table has fewer "
        "than MIN_RECOMMENDED_AXIS_POINTS = 5 points."
    ),
    "matrices": (
        "Bearing K, C, M act on (x, y, z) of node n: [[kxx, kxy, 0], [kyx, kyy, 0], "
        "[0, 0, kzz]] and likewise for c, m; force = -(K q + C dq/dt + M d2q/dt2)."
    ),
}


def bearing_matrix_row(b, speed):
    K = b.K(speed)
    C = b.C(speed)
    return {
        "speed": num(speed),
        "kxx": num(K[0, 0]),
        "kxy": num(K[0, 1]),
        "kyx": num(K[1, 0]),
        "kyy": num(K[1, 1]),
        "cxx": num(C[0, 0]),
        "cxy": num(C[0, 1]),
        "cyx": num(C[1, 0]),
        "cyy": num(C[1, 1]),
    }


def bearing_matrix_checks():
    """Guard the orientation stated in BEARING_RULES['matrices']."""
    b = rs.BearingElement(n=0, kxx=1.0, kxy=2.0, kyx=3.0, kyy=4.0, cxx=5.0, cxy=6.0, cyx=7.0, cyy=8.0)
    K, C = b.K(0.0), b.C(0.0)
    assert (K[0, 1], K[1, 0], C[0, 1], C[1, 0]) == (2.0, 3.0, 6.0, 7.0), (K, C)


def lateral_submatrix(mat):
    """The 8x8 block of a 12x12 shaft element matrix on x, y, alpha, beta of both nodes."""
    idx = [0, 1, 3, 4, 6, 7, 9, 10]
    return [nums(row) for row in np.asarray(mat)[np.ix_(idx, idx)]]


def info(name, rotor, element_matrices_for=()):
    shaft = []
    for e in rotor.shaft_elements:
        mat = e.material
        d = {
            "n": int(e.n),
            "tag": e.tag,
            "L": num(e.L),
            "idl": num(e.idl),
            "odl": num(e.odl),
            "idr": num(e.idr),
            "odr": num(e.odr),
            "material": {
                "name": mat.name,
                "rho": num(mat.rho),
                "E": num(mat.E),
                "G_s": num(mat.G_s),
                "Poisson": num(mat.Poisson),
            },
            "shear_effects": bool(e.shear_effects),
            "rotary_inertia": bool(e.rotary_inertia),
            "gyroscopic": bool(e.gyroscopic),
            "shear_method_calc": e.shear_method_calc,
            "kappa": num(e.kappa) if hasattr(e, "kappa") else None,
            "phi": num(e.phi),
            "m": num(e.m),
            "volume": num(e.volume),
            "A_l": num(e.A_l),
            "A_r": num(e.A_r),
            "A_mid": num(e.A),
            "Ie_l": num(e.Ie_l),
            "Ie_r": num(e.Ie_r),
            "Ie_mid": num(e.Ie),
            "taper": {k: small(getattr(e, k), 1.0) for k in ("a1", "a2", "b1", "b2", "gama", "delta")},
            "beam_cg": num(e.beam_cg),
            "axial_force": num(e.axial_force),
            "torque": num(e.torque),
            "alpha": num(e.alpha),
            "beta": num(e.beta),
        }
        if e.n in element_matrices_for:
            # ROSS's own element matrices, lateral part: rows/columns
            # x0 y0 alpha0 beta0 x1 y1 alpha1 beta1.
            d["matrices_lateral_8x8"] = {
                "dofs": ["x0", "y0", "alpha0", "beta0", "x1", "y1", "alpha1", "beta1"],
                "M": lateral_submatrix(e.M()),
                "K": lateral_submatrix(e.K()),
                "G": lateral_submatrix(e.G()),
            }
        shaft.append(d)

    disks = [
        {
            "n": int(d.n),
            "tag": d.tag,
            "m": num(d.m),
            "Ip": num(d.Ip),
            "Id": num(d.Id),
            "scale_factor": num(d.scale_factor),
        }
        for d in rotor.disk_elements
    ]

    point_masses = [
        {"n": int(p.n), "tag": p.tag, "mx": num(p.mx), "my": num(p.my), "mz": num(p.mz)}
        for p in rotor.point_mass_elements
    ]

    bearings = []
    for b in rotor.bearing_elements:
        kind = b.kxx_interpolated.kind
        axis = b.speed if b.speed is not None else b.frequency
        d = {
            "n": int(b.n),
            "n_link": None if b.n_link is None else int(b.n_link),
            "tag": b.tag,
            "class": type(b).__name__,
            "table_kind": kind,
            "interpolation": b.interpolation,
            "table_points": 1 if axis is None else len(axis),
            "speed": None if b.speed is None else nums(b.speed),
            "frequency": None if b.frequency is None else nums(b.frequency),
            "table": {k: nums(getattr(b, k)) for k in ("kxx", "kxy", "kyx", "kyy", "cxx", "cxy", "cyx", "cyy")},
        }
        probes = list(SPEEDS)
        if axis is not None and len(axis) > 1:
            lo, hi = float(axis[0]), float(axis[-1])
            probes += [lo - 100.0, hi + 300.0]  # beyond both table ends
            probes += [float(x) for x in (axis[:-1] + axis[1:]) / 2]  # mid-points
        probes = sorted(set(probes))
        d["evaluated"] = {
            "call": "bearing.K(speed), bearing.C(speed) (frequency = speed)",
            "rows": [bearing_matrix_row(b, s) for s in probes],
        }
        bearings.append(d)

    return {
        "rotor": name,
        "versions": versions(),
        "counts": counts(rotor),
        "units": "SI: m, kg, kg*m^2, N/m, N*s/m, Pa, kg/m^3, rad/s",
        "m": num(rotor.m),
        "m_shaft": num(rotor.m_shaft),
        "m_disks": num(rotor.m_disks),
        "parameters": {k: (num(v) if isinstance(v, (int, float)) else v) for k, v in rotor.parameters.items()},
        "nodes": [int(n) for n in rotor.nodes],
        "nodes_pos": nums(rotor.nodes_pos),
        "shaft_elements": shaft,
        "disk_elements": disks,
        "disk_rules": (
            "DiskElement(n, m, Id, Ip): lumped on node n, M = diag(m, m, m, Id, Id, Ip) "
            "on (x, y, z, alpha, beta, theta), G couples alpha and beta with Ip. "
            "DiskElement.from_geometry(n, material, width, i_d, o_d): m = rho pi width "
            "(o_d^2 - i_d^2)/4, Ip = m (o_d^2 + i_d^2)/8, Id = Ip/2 + m width^2/12."
        ),
        "bearing_elements": bearings,
        "point_mass_elements": point_masses,
        "point_mass_rules": (
            "PointMass(n, mx, my, mz) at a node beyond the shaft's has the DoFs x, y, z only "
            "(ndof = 6 nodes + 3 point masses), M = diag(mx, my, mz); a bearing with n_link "
            "acts between (x, y, z) of n and of n_link: [[K, -K], [-K, K]] (likewise C, M)."
        ),
        "shaft_rules": SHEAR_RULES,
        "bearing_rules": BEARING_RULES,
    }


# ------------------------------------------------------------------ main ---


def main():
    out = Path(sys.argv[1] if len(sys.argv) > 1 else "tests/fixtures/ross")
    out.mkdir(parents=True, exist_ok=True)
    bearing_matrix_checks()
    for name, make in ROTORS.items():
        rotor = make()
        toml_path = out / f"{name}.toml"
        toml_path.unlink(missing_ok=True)  # Element.save merges into an existing file
        rotor.save(toml_path)
        # The saved file loads back into the same rotor.
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            again = rs.Rotor.load(toml_path)
        assert np.allclose(again.M(0.0), rotor.M(0.0)) and np.allclose(again.K(500.0), rotor.K(500.0))
        write_json(out / f"{name}.modal.json", modal(name, rotor))
        tapered = {1, 4, 9} if name == "tapered_three_bearing" else ()
        write_json(out / f"{name}.info.json", info(name, rotor, element_matrices_for=tapered))
        print(f"ross-fixtures: wrote {name}.toml, .modal.json, .info.json")


if __name__ == "__main__":
    main()
