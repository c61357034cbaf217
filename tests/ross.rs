//! Rotors ROSS saved (`tests/fixtures/ross/`, made by `scripts/ross-fixtures`
//! with ross-rotordynamics 3.1.0; the suite needs no ROSS): read wherever a
//! rotor file is, their modes against ROSS's `run_modal`, the bearing
//! coefficients against ROSS's own evaluation of its tables, and the
//! elements rotorbed does not model refused by name.

use std::path::{Path, PathBuf};
use std::process::Command;

use rotorbed::linear_model::{LinearModel, Order};
use rotorbed::rotor::{ross, Damping, Interpolation, Rotor};
use rotorbed_core::params::RPM;
use serde_json::Value;

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/ross").join(name)
}

fn json(name: &str) -> Value {
    serde_json::from_str(&std::fs::read_to_string(fixture(name)).unwrap()).unwrap()
}

/// `rotorbed modes --rotor FILE --model M --speed-rpm N --json`: each mode's
/// damped frequency (rad/s) and damping ratio.
fn modes(file: &Path, model: &str, speed: f64) -> Vec<(f64, f64)> {
    let out = Command::new(env!("CARGO_BIN_EXE_rotorbed"))
        .args(["modes", "--rotor", file.to_str().unwrap(), "--model", model, "--json", "--max-hz", "5000"])
        .args(["--speed-rpm", &format!("{:?}", speed / RPM)])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    v["modes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| {
            (2.0 * std::f64::consts::PI * m["frequency_hz"].as_f64().unwrap(), m["damping_ratio"].as_f64().unwrap())
        })
        .collect()
}

fn log_decrement(zeta: f64) -> f64 {
    2.0 * std::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt()
}

/// The worst relative frequency and log-decrement misses of rotorbed's
/// modes against ROSS's first eight oscillating lateral ones (damping ratio
/// below 0.5, as `rotorbed modes` lists them), in order of frequency, at
/// each speed of the fixture, up to `max` rad/s: (frequency, log decrement
/// miss over its tolerance max(5 %, 0.01)).
fn agreement(name: &str, model: &str, max: f64) -> (f64, f64) {
    agreement_of(&fixture(&format!("{name}.toml")), name, model, max)
}

/// [`agreement`] of the rotor `file` with the fixture `name`'s modes.
fn agreement_of(file: &Path, name: &str, model: &str, max: f64) -> (f64, f64) {
    let modal = json(&format!("{name}.modal.json"));
    let (mut worst_f, mut worst_d) = (0.0f64, 0.0f64);
    for s in modal["speeds"].as_array().unwrap() {
        let speed = s["speed"].as_f64().unwrap();
        let ours = modes(file, model, speed);
        let theirs =
            s["lateral_modes"].as_array().unwrap().iter().filter(|m| m["damping_ratio"].as_f64().unwrap() < 0.5);
        for (m, near) in theirs.take(8).zip(&ours) {
            let (wd, ld) = (m["wd"].as_f64().unwrap(), m["log_dec"].as_f64().unwrap());
            if wd > max {
                continue;
            }
            worst_f = worst_f.max((near.0 - wd).abs() / wd);
            worst_d = worst_d.max((log_decrement(near.1) - ld).abs() / (0.05 * ld.abs()).max(0.01));
        }
    }
    eprintln!(
        "{name}, {model}: frequencies within {:.3} %, log decrements within {worst_d:.2} of their tolerance",
        100.0 * worst_f
    );
    (worst_f, worst_d)
}

/// The fixture `name`'s full-order model's first eight damped frequencies
/// within 0.5 % of ROSS's at 0, 500 and 1000 rad/s and its log decrements
/// within 5 % or 0.01; the reduced model's within 1 % up to the frequency
/// it resolves.
fn full_and_reduced_are_rosss(name: &str) {
    let (f, d) = agreement(name, "full", f64::INFINITY);
    assert!(
        f < 0.005 && d <= 1.0,
        "{name}, full: frequencies off by {:.3} %, log decrements by {d} of the tolerance",
        100.0 * f
    );
    let rotor = Rotor::from_file(&fixture(&format!("{name}.toml"))).unwrap();
    let reduced = LinearModel::new(&rotor, Order::Reduced);
    let resolved = 2.0 * std::f64::consts::PI * reduced.resolved_hz().expect("a reduced model resolves");
    let (f, d) = agreement(name, "reduced", resolved);
    assert!(f < 0.01 && d <= 1.0, "{name}, reduced: {:.3} %, {d}", 100.0 * f);
}

/// ROSS's `rotor_example()` and `rotor_example_with_damping()` (33
/// elements, Rayleigh α and β): the full-order model's first eight damped
/// frequencies within 0.5 % of ROSS's at 0, 500 and 1000 rad/s and its log
/// decrements within 5 % or 0.01; the reduced model's within 1 % up to the
/// frequency it resolves.
#[test]
fn the_ross_examples_modes_are_rosss() {
    for name in ["rotor_example", "rotor_example_with_damping"] {
        full_and_reduced_are_rosss(name);
    }
}

/// A rotor of tapered and hollow elements on three bearings, two with
/// speed-dependent cross-coupled coefficients (pchip and linear): within
/// 1 % of ROSS, rotorbed's frequencies 0.25–0.71 % below ROSS's on the
/// fixture's coarse mesh, to which ROSS's conical elements converge as
/// their mesh is refined (docs/ross.md: 0.017 % at eight elements for one;
/// rotorbed's tapered stiffness is exact by flexibility).
#[test]
fn a_tapered_hollow_rotor_on_speed_dependent_bearings_is_within_one_percent_of_ross() {
    let (f, d) = agreement("tapered_three_bearing", "full", f64::INFINITY);
    assert!(f < 0.01 && d <= 1.0, "frequencies off by {:.3} %, log decrements by {d} of the tolerance", 100.0 * f);
}

/// rotor_example()'s shaft with its left bearing on a support mass as ROSS
/// models one (the bearing linked by `n_link` to a point mass on a
/// spring-damper to the ground), imported as a rotorbed pedestal: the
/// full-order model's first eight damped frequencies within 0.5 % of ROSS's
/// at 0, 500 and 1000 rad/s, its log decrements within 5 % or 0.01, the
/// reduced model's within 1 % up to the frequency it resolves.
#[test]
fn a_bearing_on_a_point_mass_support_is_a_pedestal_with_rosss_modes() {
    let name = "pedestal_support";
    let rotor = Rotor::from_file(&fixture(&format!("{name}.toml"))).unwrap();
    assert_eq!(rotor.pedestals.len(), 1);
    let p = &rotor.pedestals[0];
    assert_eq!((p.mass, p.stiffness, p.damping), (12.0, [2.0e7, 3.5e7], [4.0e3, 6.0e3]));
    assert_eq!(rotor.bearings.iter().filter(|b| b.pedestal == Some(0)).count(), 1);
    full_and_reduced_are_rosss(name);
}

/// rotor_example()'s shaft with an aluminium sleeve over two of its steel
/// elements (ROSS's second ShaftElement at each one's n, added in
/// parallel), imported as elements with a further layer: the full-order
/// model's first eight damped frequencies within 0.5 % of ROSS's at 0, 500
/// and 1000 rad/s and its log decrements within 5 % or 0.01, the reduced
/// model's within 1 % up to the frequency it resolves.
#[test]
fn a_section_of_two_layers_has_rosss_modes() {
    let name = "sleeved_shaft";
    let rotor = Rotor::from_file(&fixture(&format!("{name}.toml"))).unwrap();
    let layered: Vec<usize> = (0..rotor.elements.len()).filter(|&e| !rotor.elements[e].layers.is_empty()).collect();
    assert_eq!((rotor.elements.len(), layered), (6, vec![2, 3]));
    full_and_reduced_are_rosss(name);
}

/// rotor_example() with every shaft element's own damping (β = 2e-4 s,
/// α = 0) in place of a global pair: ROSS's Σ β K_e is rotorbed's β K,
/// so the import's one Rayleigh pair gives ROSS's modes (full-order within
/// 0.5 % and log decrements within 5 % or 0.01, reduced within 1 %).
#[test]
fn the_elements_own_common_damping_is_the_rotors_pair_with_rosss_modes() {
    let name = "element_damping";
    let rotor = Rotor::from_file(&fixture(&format!("{name}.toml"))).unwrap();
    assert_eq!(rotor.damping, Damping::Coefficients { alpha: 0.0, beta: 2.0e-4 });
    full_and_reduced_are_rosss(name);
}

/// rotor_example()'s sleeved shaft with a damping pair of its own on every
/// element and sleeve, differing from element to element (α up to 6 1/s on
/// a rotor with discs, β 5e-5 to 2e-4 s): non-proportional damping, no
/// one Rayleigh pair, imported element by element as ROSS sums it
/// (`Σ α_e M_e + β_e K_e`, the discs undamped). Its modes are ROSS's:
/// full-order within 0.5 % and log decrements within 5 % or 0.01, reduced
/// within 1 %.
#[test]
fn the_elements_own_differing_damping_has_rosss_modes() {
    let name = "element_damping_varied";
    let rotor = Rotor::from_file(&fixture(&format!("{name}.toml"))).unwrap();
    assert_eq!(rotor.damping, Damping::Coefficients { alpha: 0.0, beta: 0.0 });
    let pairs: Vec<[f64; 2]> = rotor.elements.iter().map(|e| e.damping).collect();
    assert_eq!(pairs, [[0.0, 5e-5], [3.0, 1e-4], [6.0, 2e-4], [0.0, 2e-4], [3.0, 5e-5], [6.0, 1e-4]]);
    let sleeves: Vec<[f64; 2]> = rotor.elements.iter().flat_map(|e| e.layers.iter().map(|l| l.damping)).collect();
    assert_eq!(sleeves, [[0.0, 2e-4], [6.0, 5e-5]]);
    full_and_reduced_are_rosss(name);
    let out = Command::new(env!("CARGO_BIN_EXE_rotorbed"))
        .args(["rotor", fixture(&format!("{name}.toml")).to_str().unwrap()])
        .output()
        .unwrap();
    let summary = String::from_utf8_lossy(&out.stdout);
    assert!(
        summary.contains("damping: α = 0 1/s, β = 0 s; the elements' own α, β on 6 of 6 elements and 2 of 2 layers"),
        "{summary}"
    );
    // Without its elements' damping (every alpha and beta of the file 0)
    // the log decrements are not ROSS's: the agreement above is the damping's.
    let text = std::fs::read_to_string(fixture(&format!("{name}.toml"))).unwrap();
    let undamped: Vec<String> = text
        .lines()
        .map(|l| match l.split_once(" = ") {
            Some((k @ ("alpha" | "beta"), _)) => format!("{k} = 0.0"),
            _ => l.to_string(),
        })
        .collect();
    let file = std::env::temp_dir().join(format!("rotorbed-undamped-{}.toml", std::process::id()));
    std::fs::write(&file, undamped.join("\n")).unwrap();
    let (_, d) = agreement_of(&file, name, "full", f64::INFINITY);
    std::fs::remove_file(&file).ok();
    assert!(d > 1.0, "the undamped rotor's log decrements are within {d} of the tolerance too: no test");
}

/// SMALL with both its shaft elements' own `alpha` and `beta`.
fn own(t: &str, alpha: &str, beta: &str) -> String {
    let set = |tag: &str| format!("tag = \"{tag}\"\nalpha = {alpha}\nbeta = {beta}");
    t.replacen("tag = \"Shaft Element 0\"\nalpha = 0.0\nbeta = 0.0", &set("Shaft Element 0"), 1).replacen(
        "tag = \"Shaft Element 1\"",
        &set("Shaft Element 1"),
        1,
    )
}

/// An element's own damping maps to the rotor's one pair where it is one:
/// common to every element (α too on a rotor without discs); else each
/// element keeps its own pair on its `[[shaft]]`. The global pair, when
/// given, stands and the elements' are ignored, as ROSS ignores them.
#[test]
fn an_elements_own_damping_is_the_rotors_pair_where_it_is_one_and_each_elements_elsewhere() {
    let read = |t: String| Rotor::from_ross(&t, "r.toml", "r").unwrap();
    let pairs = |r: &Rotor| r.elements.iter().map(|e| e.damping).collect::<Vec<_>>();
    let common = read(own(SMALL, "3.0", "1e-4"));
    assert_eq!((common.damping, pairs(&common)), (Damping::Coefficients { alpha: 3.0, beta: 1e-4 }, vec![[0.0; 2]; 2]));
    let global =
        |t: String| t.replacen("[parameters]\nalpha = 0.0\nbeta = 0.0", "[parameters]\nalpha = 0.0\nbeta = 5e-5", 1);
    let ignored = read(global(own(SMALL, "3.0", "1e-4")));
    assert_eq!(
        (ignored.damping, pairs(&ignored)),
        (Damping::Coefficients { alpha: 0.0, beta: 5e-5 }, vec![[0.0; 2]; 2])
    );
    let text = ross::rotor_file(&global(own(SMALL, "3.0", "1e-4")), "r.toml", "r").unwrap();
    assert!(text.contains("ignored, as ROSS ignores them"), "{text}");
    // One element's own, the other's another: each its own.
    let each = read(own(SMALL, "0.0", "1e-4").replacen("alpha = 0.0\nbeta = 1e-4", "alpha = 0.0\nbeta = 2e-4", 1));
    assert_eq!(
        (each.damping, pairs(&each)),
        (Damping::Coefficients { alpha: 0.0, beta: 0.0 }, vec![[0.0, 2e-4], [0.0, 1e-4]])
    );
    // α on a rotor with a disc: ROSS's element α leaves the disc undamped,
    // rotorbed's [damping] α would not, so each element keeps its own.
    let disc = "[\"DiskElement_Disk\"]\nn = 1\nm = 10.0\nId = 0.1\nIp = 0.2\ntag = \"Disk\"\n";
    let with_disc = read(format!("{}\n{disc}", own(SMALL, "3.0", "0.0")));
    assert_eq!(pairs(&with_disc), vec![[3.0, 0.0]; 2]);
    let beta_only = read(format!("{}\n{disc}", own(SMALL, "0.0", "1e-4")));
    assert_eq!(
        (beta_only.damping, pairs(&beta_only)),
        (Damping::Coefficients { alpha: 0.0, beta: 1e-4 }, vec![[0.0; 2]; 2])
    );
}

/// The imported bearings' coefficients, at every speed ROSS evaluated them
/// (`bearing.K(speed)`, `bearing.C(speed)` in the fixture's info file:
/// inside the tables, between their points and beyond both ends), are
/// ROSS's to 1e-9: its pchip and linear rules, extrapolation included.
#[test]
fn bearing_coefficients_follow_rosss_rule_between_and_beyond_the_table() {
    let rotor = Rotor::from_file(&fixture("tapered_three_bearing.toml")).unwrap();
    let info = json("tapered_three_bearing.info.json");
    let mut checked = 0;
    for (b, ross) in rotor.bearings.iter().zip(info["bearing_elements"].as_array().unwrap()) {
        for row in ross["evaluated"]["rows"].as_array().unwrap() {
            let speed = row["speed"].as_f64().unwrap();
            let c = b.law.coefficients_at(speed).unwrap();
            let ours = [c.stiffness, c.damping];
            for (m, prefix) in ["k", "c"].iter().enumerate() {
                for (i, a) in ["x", "y"].iter().enumerate() {
                    for (j, bb) in ["x", "y"].iter().enumerate() {
                        let want = row[format!("{prefix}{a}{bb}")].as_f64().unwrap();
                        let got = ours[m][i][j];
                        assert!(
                            (got - want).abs() <= 1e-9 * want.abs().max(1.0),
                            "{} at {speed} rad/s: {prefix}{a}{bb} = {got}, ROSS {want}",
                            b.name
                        );
                        checked += 1;
                    }
                }
            }
        }
    }
    assert!(checked >= 100, "{checked}");
    let rules: Vec<_> = rotor
        .bearings
        .iter()
        .filter_map(|b| match &b.law {
            rotorbed::rotor::BearingLaw::Linear { interpolation, .. } => Some(*interpolation),
            _ => None,
        })
        .collect();
    assert!(rules.contains(&Interpolation::RossPchip) && rules.contains(&Interpolation::RossLinear), "{rules:?}");
}

/// `import-ross` writes the rotor file `--rotor` reads for the ROSS file:
/// the same rotor, and a file that reads by itself.
#[test]
fn import_ross_writes_the_rotor_that_runs() {
    let dir = std::env::temp_dir().join(format!("rotorbed-ross-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("rotor_example.toml");
    let o = Command::new(env!("CARGO_BIN_EXE_rotorbed"))
        .args(["import-ross", fixture("rotor_example.toml").to_str().unwrap(), "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let imported = Rotor::from_file(&out).unwrap();
    let direct = Rotor::from_file(&fixture("rotor_example.toml")).unwrap();
    assert_eq!(imported.elements, direct.elements);
    assert_eq!(imported.discs, direct.discs);
    assert_eq!(imported.bearings, direct.bearings);
    assert_eq!(imported.first_node, 0);
    assert_eq!(imported.probes.len(), 4);
    let _ = std::fs::remove_dir_all(&dir);
}

/// A minimal rotor ROSS saves: two elements, bearings at the ends.
const SMALL: &str = r#"
ross_version = "3.1.0"

[parameters]
alpha = 0.0
beta = 0.0

["ShaftElement_Shaft Element 0"]
L = 0.25
idl = 0.0
odl = 0.05
idr = 0.0
odr = 0.05
n = 0
shear_effects = true
rotary_inertia = true
gyroscopic = true
shear_method_calc = "cowper"
tag = "Shaft Element 0"
alpha = 0.0
beta = 0.0

["ShaftElement_Shaft Element 1"]
L = 0.25
idl = 0.0
odl = 0.05
idr = 0.0
odr = 0.05
n = 1
tag = "Shaft Element 1"

["BearingElement_Bearing 0"]
n = 0
kxx = [1e6]
kyy = [1e6]
cxx = [0.0]
tag = "Bearing 0"

["BearingElement_Bearing 1"]
n = 2
kxx = [1e6]
kyy = [1e6]
tag = "Bearing 1"

["ShaftElement_Shaft Element 0".material]
name = "Steel"
rho = 7810.0
E = 211e9
G_s = 81.2e9

["ShaftElement_Shaft Element 1".material]
name = "Steel"
rho = 7810.0
E = 211e9
G_s = 81.2e9
"#;

fn refused(change: impl Fn(&str) -> String, table: &str, needle: &str) {
    let text = change(SMALL);
    let e = Rotor::from_ross(&text, "r.toml", "r").unwrap_err().to_string();
    assert!(e.contains(table) && e.contains(needle), "expected [{table}] and `{needle}` in: {e}");
    assert!(e.starts_with("r.toml:") && e.lines().count() == 1, "{e}");
}

/// What rotorbed does not model is refused naming the table (and the
/// field) and what to use instead, never dropped.
#[test]
fn what_rotorbed_does_not_model_is_refused_by_name() {
    assert!(Rotor::from_ross(SMALL, "r.toml", "r").is_ok());
    let add = |extra: &'static str| move |t: &str| format!("{t}\n{extra}");
    refused(add("[\"PointMass_Support\"]\nn = 3\nm = 2.0\n"), "PointMass_Support", "to the ground");
    refused(add("[\"MagneticBearingElement_MB\"]\nn = 1\n"), "MagneticBearingElement_MB", "linearised");
    refused(add("[\"CouplingElement_C\"]\nn = 1\n"), "CouplingElement_C", "coupling");
    refused(add("[\"Gizmo_1\"]\nn = 1\n"), "Gizmo_1", "does not model");
    refused(
        |t| t.replace("tag = \"Bearing 1\"", "tag = \"Bearing 1\"\nn_link = 3"),
        "BearingElement_Bearing 1",
        "no point mass",
    );
    refused(
        |t| t.replace("kyy = [1e6]\ntag = \"Bearing 1\"", "kyy = [1e6]\nmxx = [2.0]\ntag = \"Bearing 1\""),
        "Bearing 1",
        "mass coefficient",
    );
    refused(|t| t.replacen("shear_effects = true", "shear_effects = false", 1), "Shaft Element 0", "shear");
    // Layers of one section (two elements at one n) share its length.
    let layered = |t: &str| t.replacen("n = 1\ntag = \"Shaft Element 1\"", "n = 0\ntag = \"Shaft Element 1\"", 1);
    refused(
        |t| layered(t).replacen("L = 0.25", "L = 0.3", 2).replacen("L = 0.3", "L = 0.25", 1),
        "Shaft Element 1",
        "same n",
    );
    refused(
        |t| t.replacen("n = 1\ntag = \"Shaft Element 1\"", "n = 2\ntag = \"Shaft Element 1\"", 1),
        "Shaft Element 1",
        "n = 1",
    );
    refused(|t| t.replacen("tag = \"Bearing 0\"", "tag = \"Bearing 0\"\nfrobnicate = 1", 1), "Bearing 0", "frobnicate");
    refused(
        |t| t.replacen("shear_method_calc = \"cowper\"", "shear_method_calc = \"hutchinson\"", 1),
        "Shaft Element 0",
        "Cowper",
    );
}

/// SMALL with its bearing 1 on a point mass at node 3 (beyond the shaft's
/// nodes 0–2) standing on a bearing to the ground: ROSS's pedestal.
fn on_a_point_mass(t: &str) -> String {
    let t = t.replace("tag = \"Bearing 1\"", "tag = \"Bearing 1\"\nn_link = 3");
    format!(
        "{t}\n[\"PointMass_Pedestal\"]\nn = 3\nm = 4.0\nmx = 4.0\nmy = 4.0\nmz = 4.0\ntag = \"Pedestal\"\n\n\
         [\"BearingElement_Support\"]\nn = 3\nkxx = [2e7]\nkyy = [3e7]\ncxx = [100.0]\ncyy = [200.0]\nkzz = [0.0]\n\
         tag = \"Support\"\n"
    )
}

/// ROSS's pedestal (a bearing linked to a point mass that stands on a
/// bearing to the ground) is a rotorbed pedestal carrying the bearing; a
/// point mass on the shaft is a disc without inertia. What does not map
/// is refused naming the table and the field.
#[test]
fn point_masses_are_pedestals_or_discs_and_what_does_not_map_is_refused() {
    let r = Rotor::from_ross(&on_a_point_mass(SMALL), "r.toml", "r").unwrap();
    let p = &r.pedestals[0];
    assert_eq!((p.name.as_str(), p.mass, p.stiffness, p.damping), ("Pedestal", 4.0, [2e7, 3e7], [100.0, 200.0]));
    assert_eq!((r.bearings[1].node, r.bearings[1].pedestal, r.bearings[0].pedestal), (2, Some(0), None));
    assert_eq!(r.bearings.len(), 2, "the support to the ground is the pedestal's, not a bearing");
    assert!(r.probes.iter().any(|p| p.at == rotorbed::rotor::ProbeAt::Pedestal(0)));

    let collar = format!("{SMALL}\n[\"PointMass_Collar\"]\nn = 1\nm = 2.5\nmx = 2.5\nmy = 2.5\nmz = 2.5\n");
    let r = Rotor::from_ross(&collar, "r.toml", "r").unwrap();
    let d = &r.discs[0].element;
    assert_eq!((r.discs[0].node, d.mass, d.polar_inertia, d.diametral_inertia), (1, 2.5, 0.0, 0.0));

    let pm = |t: &str| on_a_point_mass(t);
    refused(|t| pm(t).replace("mx = 4.0\nmy = 4.0", "mx = 4.0\nmy = 5.0"), "PointMass_Pedestal", "`my`");
    refused(|t| pm(t).replace("kyy = [3e7]\n", "kyy = [3e7]\nkxy = [1e5]\n"), "BearingElement_Support", "kxy");
    refused(
        |t| {
            pm(t)
                .replace(
                    "kxx = [2e7]\nkyy = [3e7]",
                    "kxx = [2e7, 2e7]\nkyy = [3e7, 3e7]\ncxx = [1.0, 1.0]\ncyy = [1.0, 1.0]\nfrequency = [0.0, 100.0]",
                )
                .replace("cxx = [100.0]\ncyy = [200.0]\n", "")
        },
        "BearingElement_Support",
        "frequency",
    );
    refused(|t| pm(t).replace("kxx = [2e7]", "kxx = [0.0]"), "BearingElement_Support", "kxx");
    // No support to the ground; the support linked on to a further node (a chain).
    refused(
        |t| pm(t).replace("[\"BearingElement_Support\"]\nn = 3", "[\"BearingElement_Support\"]\nn = 1"),
        "PointMass_Pedestal",
        "to the ground",
    );
    refused(|t| pm(t).replace("tag = \"Support\"", "tag = \"Support\"\nn_link = 4"), "BearingElement_Support", "chain");
    // A bearing between two shaft nodes; a point mass nothing links to.
    refused(
        |t| t.replace("tag = \"Bearing 1\"", "tag = \"Bearing 1\"\nn_link = 1"),
        "BearingElement_Bearing 1",
        "two shaft nodes",
    );
    refused(|t| pm(t).replace("n_link = 3", ""), "PointMass_Pedestal", "links to");
}

/// `rotor` with every shaft element split into `k` (diameters linear along
/// each): the same shaft, a finer mesh; every node number times `k`.
fn refined(rotor: &Rotor, k: usize) -> Rotor {
    let mut r = rotor.clone();
    r.elements = rotor
        .elements
        .iter()
        .flat_map(|e| {
            (0..k).map(move |j| {
                let at = |d: [f64; 2], t: f64| d[0] + (d[1] - d[0]) * t;
                let (a, b) = (j as f64 / k as f64, (j + 1) as f64 / k as f64);
                rotorbed::rotor::Element {
                    length: e.length / k as f64,
                    outer: [at(e.outer, a), at(e.outer, b)],
                    inner: [at(e.inner, a), at(e.inner, b)],
                    material: e.material,
                    tag: None,
                    damping: e.damping,
                    layers: e
                        .layers
                        .iter()
                        .map(|l| rotorbed::rotor::Layer {
                            outer: [at(l.outer, a), at(l.outer, b)],
                            inner: [at(l.inner, a), at(l.inner, b)],
                            material: l.material,
                            damping: l.damping,
                        })
                        .collect(),
                }
            })
        })
        .collect();
    r.discs.iter_mut().for_each(|d| d.node *= k);
    r.bearings.iter_mut().for_each(|b| b.node *= k);
    r.probes = vec![];
    r
}

/// The tapered, hollow rotor's modes on its bearings are those of its
/// mesh, not of its coarseness: with every element split into eight, its
/// first eight damped frequencies at rest move by less than 0.05 % (they
/// move 0.010 %), so its 0.25–0.71 % from ROSS is no mesh error of
/// rotorbed's elements.
#[test]
fn the_tapered_rotors_modes_are_converged_in_its_mesh() {
    let rotor = Rotor::from_file(&fixture("tapered_three_bearing.toml")).unwrap();
    let frequencies = |r: &Rotor| -> Vec<f64> {
        let m = LinearModel::new(r, Order::Full);
        let mats = m.linearized(0.0, 9.81).unwrap();
        m.modes(&mats, 0.0, 1000.0, 0.5).iter().map(|w| w.frequency_hz).take(8).collect()
    };
    let (coarse, fine) = (frequencies(&rotor), frequencies(&refined(&rotor, 8)));
    assert_eq!(coarse.len(), 8);
    let worst = coarse.iter().zip(&fine).map(|(a, b)| (a - b).abs() / b).fold(0.0, f64::max);
    eprintln!(
        "tapered_three_bearing: eight elements for one move the first eight frequencies by {:.3} %",
        100.0 * worst
    );
    assert!(worst < 5e-4, "{coarse:?} against {fine:?}");
}

/// `export-ross FILE` at 1000, 3000 and 6000 rpm into a temporary folder,
/// read back (through the ROSS reader): at each speed its modes are the
/// rotor's, to rounding. The export's summary and the file read back.
fn exported_with_the_rotors_modes(file: &str) -> (String, Rotor) {
    exported_with_the_modes_of(&Path::new(env!("CARGO_MANIFEST_DIR")).join("rotors").join(file))
}

/// [`exported_with_the_rotors_modes`] of any rotor file.
fn exported_with_the_modes_of(rotor: &Path) -> (String, Rotor) {
    let file = rotor.file_name().unwrap().to_str().unwrap();
    let dir = std::env::temp_dir().join(format!("rotorbed-ross-export-{}-{file}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let exported = dir.join("ross.toml");
    let rotor = rotor.to_path_buf();
    let o = Command::new(env!("CARGO_BIN_EXE_rotorbed"))
        .args(["export-ross", rotor.to_str().unwrap(), "--out", exported.to_str().unwrap()])
        .args(["--speeds-rpm", "1000,3000,6000"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for rpm in [1000.0, 3000.0, 6000.0] {
        let (a, b) = (modes(&rotor, "full", rpm * RPM), modes(&exported, "full", rpm * RPM));
        assert!(a.len() >= 8 && a.len() == b.len(), "{file}: {a:?} {b:?}");
        for (x, y) in a.iter().zip(&b) {
            assert!((x.0 - y.0).abs() <= 1e-9 * x.0 && (x.1 - y.1).abs() <= 1e-9, "{file}, {rpm} rpm: {x:?}, {y:?}");
        }
    }
    let back = Rotor::from_file(&exported).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    (String::from_utf8_lossy(&o.stdout).into_owned(), back)
}

/// `export-ross` of a rotor on films, read back: at a speed of the
/// export's table its modes are those of the films linearised at that
/// speed, to rounding. (With ROSS, `scripts/ross-fixtures --export-check`
/// checks ROSS's modes of the same file.)
#[test]
fn export_ross_writes_the_linearised_rotor_back() {
    let (summary, _) = exported_with_the_rotors_modes("overhung.toml");
    assert!(summary.contains("1 rubs"), "the dropped rub is said: {summary}");
}

/// `export-ross` of a rotor on pedestals (films, one bolt loose): each
/// pedestal written as ROSS's point mass on a support with its bearing
/// linked to it, read back as the pedestal; at the export's speeds the
/// modes are the rotor's (faults off: the loose bolt's pedestal on its
/// linear support), to rounding.
#[test]
fn export_ross_writes_pedestals_as_point_masses_on_supports() {
    let (summary, back) = exported_with_the_rotors_modes("loose-left.toml");
    assert!(summary.contains("1 loose bolts"), "the loose bolt left out is said: {summary}");
    let original = Rotor::from_file(&Path::new(env!("CARGO_MANIFEST_DIR")).join("rotors/loose-left.toml")).unwrap();
    assert_eq!(back.pedestals.len(), 2);
    for (a, b) in original.pedestals.iter().zip(&back.pedestals) {
        assert_eq!((a.mass, a.stiffness, a.damping), (b.mass, b.stiffness, b.damping));
    }
    let carried = |r: &Rotor| r.bearings.iter().map(|b| (b.node, b.pedestal)).collect::<Vec<_>>();
    assert_eq!(carried(&original), carried(&back));
}

/// The rotor file `import-ross` writes of the fixture `name`.
fn imported(name: &str) -> String {
    let file = format!("{name}.toml");
    ross::rotor_file(&std::fs::read_to_string(fixture(&file)).unwrap(), &file, name).unwrap()
}

/// `export-ross` of a rotor whose elements have their own, differing
/// damping writes each element's pair (ROSS's elemental damping, the
/// global pair 0), read back element by element with the rotor's modes;
/// a rotor's `[damping]` β is folded into every element's, exactly
/// (`Σ β K_e = β K`); its α on a rotor with discs cannot be (ROSS's
/// element α leaves the discs undamped) and is refused.
#[test]
fn export_ross_writes_each_elements_own_damping() {
    let (_, back) = exported_with_the_modes_of(&fixture("element_damping_varied.toml"));
    let original = Rotor::from_file(&fixture("element_damping_varied.toml")).unwrap();
    let pairs = |r: &Rotor| r.elements.iter().map(|e| e.damping).collect::<Vec<_>>();
    assert_eq!((pairs(&back), back.damping), (pairs(&original), original.damping));
    // With a global β as well: folded into the elements' pairs.
    let dir = std::env::temp_dir().join(format!("rotorbed-ross-fold-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let refused = dir.join("imported.toml");
    let text = imported("element_damping_varied");
    let with =
        |damping: &str| text.replace("alpha = 0.0\nbeta = 0.0\n\n[reduction]", &format!("{damping}\n\n[reduction]"));
    let folded = dir.join("folded.toml");
    std::fs::write(&folded, with("alpha = 0.0\nbeta = 3e-5")).unwrap();
    let (_, back) = exported_with_the_modes_of(&folded);
    assert_eq!(back.damping, Damping::Coefficients { alpha: 0.0, beta: 0.0 });
    assert_eq!(back.elements[0].damping, [0.0, 5e-5 + 3e-5]);
    std::fs::write(&refused, with("alpha = 2.0\nbeta = 0.0")).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_rotorbed"))
        .args(["export-ross", refused.to_str().unwrap(), "--out", dir.join("refused-ross.toml").to_str().unwrap()])
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && e.contains("alpha of 2e0") && e.contains("discs"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The walk-through of docs/ross.md: ROSS's `rotor_example()` imported, a
/// rub and an unbalance added to the imported file, simulated: the CSV
/// names the rub and the probes the import put at the discs and bearings,
/// the rub touches, and every probe has its pictures.
#[test]
fn an_imported_rotor_with_a_rub_added_simulates() {
    let dir = std::env::temp_dir().join(format!("rotorbed-ross-rub-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("rotor_example.toml");
    let run = |args: &[&str]| {
        let o = Command::new(env!("CARGO_BIN_EXE_rotorbed")).args(args).output().unwrap();
        assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8_lossy(&o.stdout).into_owned()
    };
    run(&["import-ross", fixture("rotor_example.toml").to_str().unwrap(), "--out", file.to_str().unwrap()]);
    let mut text = std::fs::read_to_string(&file).unwrap();
    text +=
        "\n[[rub]]\nname = \"seal\"\nnode = 3\nclearance = 100e-6\nstiffness = 2e7\nfriction = 0.1\nradius = 0.025\n";
    text += "\n[[unbalance]]\nnode = 2\nmagnitude = 2e-4\n";
    std::fs::write(&file, text).unwrap();
    let out = dir.join("sim");
    let (f, o) = (file.to_str().unwrap(), out.to_str().unwrap());
    let summary =
        run(&["simulate", "--rotor", f, "--speed-rpm", "900", "--duration", "0.5", "--settle", "0.5", "--out", o]);
    let csv = std::fs::read_to_string(out.join("outputs.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    for column in ["Disk_0_x_m", "Disk_1_y_m", "Bearing_0_x_m", "Bearing_1_y_m", "seal_normal_force_N", "seal_contact"]
    {
        assert!(header.contains(&column), "{column} in {header:?}");
    }
    let contact = header.iter().position(|h| *h == "seal_contact").unwrap();
    let touching = csv.lines().skip(1).filter(|l| l.split(',').nth(contact) == Some("1")).count();
    assert!(touching > 0, "the seal never touches: {summary}");
    for probe in ["Disk_0", "Disk_1", "Bearing_0", "Bearing_1"] {
        for picture in ["orbit", "waveform", "spectrum"] {
            assert!(out.join(format!("{probe}_{picture}.png")).exists(), "{probe}_{picture}.png");
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The reduction of a rotor whose elements have their own, differing
/// damping meets the validation targets that hold for any rotor
/// (`validate --rotor`: reduced against full-order, damped natural
/// frequencies, and the faults-off 1X stepped in time at h and h/2): the
/// imported `element_damping_varied` with an unbalance on its first disc.
#[test]
fn a_rotor_with_its_elements_own_damping_validates() {
    let dir = std::env::temp_dir().join(format!("rotorbed-ross-validate-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("damped.toml");
    let text = imported("element_damping_varied");
    std::fs::write(&file, format!("{text}\n[[unbalance]]\nnode = 2\nmagnitude = 1e-4\n")).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_rotorbed"))
        .args(["validate", "--rotor", file.to_str().unwrap()])
        .output()
        .unwrap();
    let report = String::from_utf8_lossy(&out.stdout);
    let _ = std::fs::remove_dir_all(&dir);
    assert!(out.status.success() && report.contains(" 0 missed"), "{report}{}", String::from_utf8_lossy(&out.stderr));
    for target in ["damped natural frequency", "faults-off 1X", "1X, h against h/2"] {
        assert!(report.contains(target), "no `{target}` check: {report}");
    }
}
