//! Puts memory.x where the linker (cortex-m-rt's link.x) finds it, and
//! writes the rotor the firmware steps as Rust source, `rotor.rs` in
//! OUT_DIR (included by `src/main.rs` as the module `rotor`).
//!
//! * Without `ROTORBED_IMAGE`: the core's own paper rotor. The module names
//!   its sizes, and this script computes with the core on the host the
//!   settled states the measurement runs start from (`settled<rpm>.bin`:
//!   the paper rotor's settled motion at that speed, `rotorbed_core::cases`,
//!   as `State::to_bytes`). Settling on the target itself would take 40 000
//!   steps; the bytes are the same on both sides, and the host test starts
//!   its replay from the state the firmware prints.
//! * `ROTORBED_IMAGE=<file>`: a model image (`rotorbed_core::image`, as
//!   `rotorbed rotor FILE --image OUT` writes it at the rotor's own sizes).
//!   It is decoded and checked here, on the host, and written out as code:
//!   the shaft as a `static RotorModel<H>` (every number as its exact bits,
//!   in flash), `H`, `N`, `NL`, and functions that build its layout and
//!   parameters. The firmware carries neither the image nor its decoder.
//!   An image whose shaft, layout and parameters are the core's paper rotor
//!   bit for bit builds the paper rotor's firmware. A layout longer than
//!   the firmware's lists (feature `compact`: the paper rotor's capacities)
//!   fails the build, naming the list.
//!
//! Any problem with the image fails the build with a message that names it.
use std::fmt::Write as _;
use std::{env, fs, path::PathBuf, process};

use rotorbed_core::image::{Image, ImageError, Writer, SHAFT_MATRICES};
use rotorbed_core::layout::{BearingLaw, Capacities, CasingCentre, Layout};
use rotorbed_core::params::{BOOLEAN_PARAMETERS, REAL_PARAMETERS};
use rotorbed_core::{cases, Parameters, RotorModel, Simulator};

/// A measurement case of `rotorbed_core::cases`: the paper rotor settled.
type Case = fn() -> Option<Simulator>;

fn main() {
    let out = PathBuf::from(env::var_os("OUT_DIR").unwrap());
    fs::copy("memory.x", out.join("memory.x")).unwrap();
    println!("cargo:rustc-link-search={}", out.display());
    println!("cargo:rerun-if-changed=memory.x");
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-env-changed=ROTORBED_IMAGE");
    println!("cargo::rustc-check-cfg=cfg(rotorbed_image)");
    let source = match env::var_os("ROTORBED_IMAGE") {
        None => paper(&out),
        Some(path) => {
            let path = PathBuf::from(path);
            println!("cargo:rerun-if-changed={}", path.display());
            let fail = |what: &dyn std::fmt::Display| -> ! {
                eprintln!("error: ROTORBED_IMAGE={}: {what}", path.display());
                process::exit(1)
            };
            let bytes = fs::read(&path).unwrap_or_else(|e| fail(&format_args!("cannot read it: {e}")));
            // This script's core has the firmware's capacities (a feature
            // `rotorbed-core/compact` turns on the build dependency's too):
            // an image of a larger rotor fails to decode, naming the list.
            let compact = env::var_os("CARGO_FEATURE_COMPACT").is_some();
            let image = Image::decode(&bytes).unwrap_or_else(|e| match e {
                ImageError::Capacity(list) if compact => fail(&format_args!(
                    "the rotor has more {list} than the firmware's feature `compact` (the paper rotor's \
                     capacities) has room for: build with `--no-default-features` for the core's full ones"
                )),
                e => fail(&e),
            });
            let mut shaft = Vec::new();
            let discs = image.shaft_numbers(&mut |v| shaft.push(v)).unwrap_or_else(|e| fail(&e));
            if is_paper(&image, &shaft) {
                println!("cargo:warning=ROTORBED_IMAGE is the core's paper rotor bit for bit: its built-in firmware");
                paper(&out)
            } else {
                // The firmware's lists: this package's feature `compact`
                // builds the core with the paper rotor's capacities.
                let room = if compact { Capacities::COMPACT } else { Capacities::FULL };
                if let Err(o) = image.layout.fits(&room) {
                    let remedy = if compact {
                        "the firmware's feature `compact` has the paper rotor's capacities; \
                         build with `--no-default-features` for the core's full ones"
                    } else {
                        "more than the core's full capacities (core/src/layout/mod.rs)"
                    };
                    fail(&format_args!("the rotor has {o}: {remedy}"));
                }
                println!("cargo:rustc-cfg=rotorbed_image");
                generated(&image, &shaft, discs, &path)
            }
        }
    };
    fs::write(out.join("rotor.rs"), source).unwrap();
}

/// The paper rotor's module, and its settled states.
fn paper(out: &std::path::Path) -> String {
    let settled: [(u32, Case); 2] = [(3000, cases::rubbing_3000), (8000, cases::steady_8000)];
    for (rpm, case) in settled {
        let sim = case().expect("the paper rotor's settled motion");
        fs::write(out.join(format!("settled{rpm}.bin")), sim.state().to_bytes()).unwrap();
    }
    "// Generated by embedded/build.rs: the core's paper rotor.\n\
     use rotorbed_core::reduced::{N_DOF, N_NONLINEAR, N_PAIRS};\n\
     use rotorbed_core::simulator::BuildError;\n\
     use rotorbed_core::{Parameters, Simulator};\n\
     /// The rotor's name (printed by an image's firmware only).\n\
     #[allow(dead_code)]\n\
     pub const NAME: &str = \"paper\";\n\
     /// Shaft coordinate pairs, coordinates, nonlinear coordinates.\n\
     pub const H: usize = N_PAIRS;\n\
     pub const N: usize = N_DOF;\n\
     pub const NL: usize = N_NONLINEAR;\n\
     /// The rotor's probes (the monitor's capacity).\n\
     pub const PROBES: usize = rotorbed_core::layout::MAX_PROBES;\n\
     /// The simulator of the rotor.\n\
     pub type Sim = Simulator<N, H, NL>;\n\
     /// The rotor's run parameters (all but the initial speed).\n\
     pub fn parameters() -> Parameters {\n    Parameters::DEFAULT\n}\n\
     /// Builds the simulator in place into `slot`.\n\
     pub fn new_in(slot: &mut Option<Sim>, params: Parameters) -> Result<&mut Sim, BuildError> {\n    \
     Simulator::new_in(slot, params)\n}\n\
     /// Rebuilds it in place for `params`.\n\
     pub fn rebuild(sim: &mut Sim, params: Parameters) -> Result<(), BuildError> {\n    \
     sim.rebuild_paper(params)\n}\n"
        .to_string()
}

/// Whether the image is the core's paper rotor, bit for bit: the numbers
/// of its shaft (`shaft`) the committed reduction's, its parameters the
/// defaults (the initial speed aside: each run sets it) and its layout
/// `Layout::paper` of them. (The shaft's disc indices are not compared:
/// they serve only `Layout::paper`, and the layouts are.)
fn is_paper(image: &Image, shaft: &[f64]) -> bool {
    let reduced = RotorModel::reduced();
    let mut bytes = Vec::new();
    Writer::new(&mut |b: &[u8]| bytes.extend_from_slice(b)).shaft(reduced);
    let ours: Vec<u8> = shaft.iter().flat_map(|s| s.to_le_bytes()).collect();
    let params = Parameters { initial_speed: Parameters::DEFAULT.initial_speed, ..image.parameters };
    image.pairs == reduced.mass.nrows()
        && bytes[..ours.len()] == ours[..]
        && params == Parameters::DEFAULT
        && image.layout == Layout::paper(&params, reduced)
}

/// `f64::from_bits(…)` of `v`: its exact value as source.
fn bits(v: f64) -> String {
    format!("f64::from_bits({:#018x})", v.to_bits())
}

/// The module of an image's rotor (module docs).
fn generated(image: &Image, shaft: &[f64], discs: [usize; 4], path: &std::path::Path) -> String {
    let (h, l) = (image.pairs, &image.layout);
    let (p, q) = (l.nonlinear_pairs as usize, l.pedestals.len());
    let mut s = String::new();
    let w = &mut s;
    let _ = writeln!(w, "// Generated by embedded/build.rs from the model image {}.", path.display());
    let _ = writeln!(
        w,
        "use rotorbed_core::forces::{{looseness::Looseness, oil_film::ShortBearing, rub::Rub}};\n\
         use rotorbed_core::layout::*;\n\
         use nalgebra::{{ArrayStorage, SMatrix, SVector}};\n\
         use rotorbed_core::params::{{BOOLEAN_PARAMETERS, REAL_PARAMETERS}};\n\
         use rotorbed_core::simulator::BuildError;\n\
         use rotorbed_core::{{Parameters, RotorModel, Simulator}};"
    );
    let _ = writeln!(w, "/// The rotor's name.\npub const NAME: &str = {:?};", image.names.rotor);
    let _ = writeln!(
        w,
        "/// Shaft coordinate pairs H; coordinates N = 2(H + Q), Q = {q} pedestals; \
         nonlinear coordinates NL = 2(P + Q), P = {p} nonlinear shaft pairs.\n\
         pub const H: usize = {h};\npub const N: usize = {};\npub const NL: usize = {};",
        2 * (h + q),
        2 * (p + q)
    );
    let _ = writeln!(
        w,
        "/// The rotor's probes (the monitor's capacity: no room kept for probes it has not).\n\
         pub const PROBES: usize = {};",
        image.layout.probes.len().max(1)
    );
    let _ = writeln!(w, "/// The simulator of the rotor.\npub type Sim = Simulator<N, H, NL>;");
    // The shaft: M_h, K_h, G_h, C_e column-major (nalgebra's ArrayStorage
    // holds columns), then the weight per g, the Rayleigh ω, I_p.
    let matrix = |m: usize| {
        let columns: Vec<String> = (0..h)
            .map(|j| {
                let column: Vec<String> = (0..h).map(|i| bits(shaft[m * h * h + j * h + i])).collect();
                format!("[{}]", column.join(", "))
            })
            .collect();
        format!("SMatrix::from_array_storage(ArrayStorage([{}]))", columns.join(",\n        "))
    };
    let tail = &shaft[SHAFT_MATRICES * h * h..];
    let weight: Vec<String> = tail[..h].iter().map(|&v| bits(v)).collect();
    let _ = writeln!(
        w,
        "/// The reduced shaft, one plane's matrices (kg, N/m, kg·m², N·s/m), in flash.\n\
         pub static MODEL: RotorModel<H> = RotorModel {{\n    mass: {},\n    stiffness: {},\n    gyroscopic: {},\n    \
         element_damping: {},\n    \
         weight_per_g: SVector::from_array_storage(ArrayStorage([[{}]])),\n    rayleigh_omega: [{}, {}],\n    \
         polar_inertia: {},\n    disc1: [{}, {}],\n    disc2: [{}, {}],\n}};",
        matrix(0),
        matrix(1),
        matrix(2),
        matrix(3),
        weight.join(", "),
        bits(tail[h]),
        bits(tail[h + 1]),
        bits(tail[h + 2]),
        discs[0],
        discs[1],
        discs[2],
        discs[3]
    );
    // The parameters: those that differ from the defaults, set through the
    // core's table in its order (as decoding the image set them).
    let _ = writeln!(
        w,
        "/// The rotor's run parameters (all but the initial speed).\npub fn parameters() -> Parameters {{"
    );
    let _ = writeln!(w, "    #[allow(unused_mut)]\n    let mut p = Parameters::DEFAULT;");
    for (i, r) in REAL_PARAMETERS.iter().enumerate() {
        let v = (r.get)(&image.parameters);
        if v.to_bits() != (r.get)(&Parameters::DEFAULT).to_bits() {
            let _ = writeln!(w, "    (REAL_PARAMETERS[{i}].set)(&mut p, {}); // {}", bits(v), r.name);
        }
    }
    for (i, b) in BOOLEAN_PARAMETERS.iter().enumerate() {
        let v = (b.get)(&image.parameters);
        if v != (b.get)(&Parameters::DEFAULT) {
            let _ = writeln!(w, "    (BOOLEAN_PARAMETERS[{i}].set)(&mut p, {v}); // {}", b.name);
        }
    }
    let _ = writeln!(w, "    p\n}}");
    // The layout: its lists pushed in order (heapless pushes are not const).
    let _ = writeln!(w, "/// The rotor's layout.\npub fn layout() -> Layout {{\n    let mut l = Layout::EMPTY;");
    let _ = writeln!(w, "    l.nonlinear_pairs = {p};\n    l.rub_tolerance = {};", bits(l.rub_tolerance));
    for b in &l.bearings {
        let law = match b.law {
            BearingLaw::Film(f) => format!(
                "BearingLaw::Film(ShortBearing {{ length: {}, diameter: {}, clearance: {}, viscosity: {}, wall_stiffness: {} }})",
                bits(f.length),
                bits(f.diameter),
                bits(f.clearance),
                bits(f.viscosity),
                bits(f.wall_stiffness)
            ),
            BearingLaw::Linear { first, count, interpolation } => {
                format!("BearingLaw::Linear {{ first: {first}, count: {count}, interpolation: Interpolation::{interpolation:?} }}")
            }
        };
        let _ = writeln!(
            w,
            "    let _ = l.bearings.push(Bearing {{ journal: {}, pedestal: {:?}, law: {law} }});",
            b.journal, b.pedestal
        );
    }
    let m2 =
        |m: [[f64; 2]; 2]| format!("[[{}, {}], [{}, {}]]", bits(m[0][0]), bits(m[0][1]), bits(m[1][0]), bits(m[1][1]));
    for c in &l.coefficients {
        let _ = writeln!(
            w,
            "    let _ = l.coefficients.push(Coefficients {{ speed: {}, stiffness: {}, damping: {} }});",
            bits(c.speed),
            m2(c.stiffness),
            m2(c.damping)
        );
    }
    for d in &l.pedestals {
        let s = d.support;
        let _ = writeln!(
            w,
            "    let _ = l.pedestals.push(Pedestal {{ mass: {}, damping: [{}, {}], stiffness_x: {}, support: Looseness {{ \
             foundation_stiffness: {}, bolt_stiffness: {}, gap: {} }}, loose: {} }});",
            bits(d.mass),
            bits(d.damping[0]),
            bits(d.damping[1]),
            bits(d.stiffness_x),
            bits(s.foundation_stiffness),
            bits(s.bolt_stiffness),
            bits(s.gap),
            d.loose
        );
    }
    for r in &l.rubs {
        let centre = match r.centre {
            CasingCentre::Auto(speed) => format!("CasingCentre::Auto({})", bits(speed)),
            CasingCentre::Fixed([x, y]) => format!("CasingCentre::Fixed([{}, {}])", bits(x), bits(y)),
        };
        let _ = writeln!(
            w,
            "    let _ = l.rubs.push(RubSite {{ pair: {}, rub: Rub {{ clearance: {}, stiffness: {}, friction: {}, \
             disc_radius: {} }}, enabled: {}, centre: {centre} }});",
            r.pair,
            bits(r.rub.clearance),
            bits(r.rub.stiffness),
            bits(r.rub.friction),
            bits(r.rub.disc_radius),
            r.enabled
        );
    }
    // (The lists' lengths were checked against the capacities above.)
    for u in &l.unbalances {
        let _ = writeln!(
            w,
            "    let _ = l.unbalances.push(Unbalance {{ magnitude: {}, phase: [{}, {}], coordinates: \
             heapless::Vec::from_slice(&{:?}).unwrap_or_default() }});",
            bits(u.magnitude),
            bits(u.phase[0]),
            bits(u.phase[1]),
            u.coordinates.as_slice()
        );
    }
    for pr in &l.probes {
        let _ = writeln!(
            w,
            "    let _ = l.probes.push(Probe {{ coordinates: heapless::Vec::from_slice(&{:?}).unwrap_or_default() }});",
            pr.coordinates.as_slice()
        );
    }
    let _ = writeln!(w, "    l\n}}");
    let _ = writeln!(
        w,
        "/// Builds the simulator in place into `slot`.\n\
         pub fn new_in(slot: &mut Option<Sim>, params: Parameters) -> Result<&mut Sim, BuildError> {{\n    \
         Simulator::with_layout_in(slot, params, &MODEL, layout())\n}}\n\
         /// Rebuilds it in place for `params`, with the layout built anew (not \
         /// copied from the simulator: `Simulator::rebuild` would).\n\
         pub fn rebuild(sim: &mut Sim, params: Parameters) -> Result<(), BuildError> {{\n    \
         sim.rebuild_with_layout(params, layout())\n}}"
    );
    s
}
