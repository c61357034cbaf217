//! Rotors from files: the paper's rotor read from `rotors/paper.toml` is
//! the rotor of the core's constants (bit for bit), the linear model of any
//! rotor file agrees with independent computations, and every rotor in
//! `rotors/` reduces within its contract.

use std::path::Path;

use nalgebra::DMatrix;
use rotorbed::cli::modes::film_modes;
use rotorbed::full::FullShaft;
use rotorbed::linear::WhirlingMode;
use rotorbed::linear_model::{LinearModel, Order};
use rotorbed::rotor::Rotor;
use rotorbed::study::OSCILLATORY_DAMPING_RATIO;
use rotorbed_core::assembly::{assemble_shaft, shaft_weight, ShaftMatrix};
use rotorbed_core::geometry::N_SHAFT_DOF;
use rotorbed_core::params::{Parameters, RPM};
use rotorbed_core::Simulator;

fn rotors() -> Vec<(String, Rotor)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("rotors");
    let mut files: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).collect();
    files.sort();
    let rotors: Vec<(String, Rotor)> = files
        .iter()
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .map(|p| (p.display().to_string(), Rotor::from_file(p).unwrap_or_else(|e| panic!("{e}"))))
        .collect();
    assert!(rotors.len() >= 4, "rotors/ holds the paper's rotor and at least three more");
    rotors
}

/// The paper's shaft assembled from `rotors/paper.toml` is, bit for bit,
/// the shaft of the core's constants (`core/src/geometry.rs`), from which
/// the committed reduction was computed: every figure of the paper's rotor
/// stays where it is.
#[test]
fn the_paper_rotor_file_assembles_the_shaft_of_the_constants_bit_for_bit() {
    let from_file = FullShaft::of(&Rotor::paper());
    for (which, m) in [
        (ShaftMatrix::Mass, &from_file.mass),
        (ShaftMatrix::Stiffness, &from_file.stiffness),
        (ShaftMatrix::Gyroscopic, &from_file.gyroscopic),
    ] {
        let mut constants = DMatrix::<f64>::zeros(N_SHAFT_DOF, N_SHAFT_DOF);
        assemble_shaft(which, |i, j, v| constants[(i, j)] += v);
        assert_eq!(m.shape(), constants.shape());
        for (a, b) in m.iter().zip(constants.iter()) {
            assert_eq!(a.to_bits(), b.to_bits(), "{which:?}");
        }
    }
    let mut weight = vec![0.0; N_SHAFT_DOF];
    shaft_weight(1.0, |i, v| weight[i] += v);
    assert!(from_file.weight_per_g.iter().zip(&weight).all(|(a, b)| a.to_bits() == b.to_bits()));
    assert_eq!(from_file.support_nodes, [0, 24]);
}

/// The general linear model of the paper's rotor (its own static solver on
/// dynamic matrices) and the core's simulator linearised about its static
/// equilibrium are two independent computations of the same modes.
#[test]
fn the_general_linear_model_of_the_paper_rotor_has_the_simulators_modes() {
    let rotor = Rotor::paper();
    let model = LinearModel::new(&rotor, Order::Reduced);
    for rpm in [1000.0, 3000.0, 6000.0] {
        let mut p = Parameters::default();
        p.rub.enabled = false;
        p.looseness.enabled = false;
        p.initial_speed = rpm * RPM;
        let sim = Simulator::new(p).unwrap();
        let reference = film_modes(&sim, 600.0);
        let matrices = model.linearized(rpm * RPM, p.gravity).unwrap();
        let general = model.modes(&matrices, rpm * RPM, 600.0, OSCILLATORY_DAMPING_RATIO);
        assert_eq!(general.len(), reference.len(), "{rpm} rpm: {general:?} vs {reference:?}");
        for (g, r) in general.iter().zip(&reference) {
            assert!(
                (g.frequency_hz - r.frequency_hz).abs() <= 1e-6 * r.frequency_hz,
                "{rpm} rpm: {} vs {} Hz",
                g.frequency_hz,
                r.frequency_hz
            );
            assert!((g.damping_ratio - r.damping_ratio).abs() <= 1e-6, "{rpm} rpm: ζ {g:?} vs {r:?}");
            assert_eq!(g.whirl, r.whirl);
        }
    }
}

/// At its static equilibrium every rotor's supports carry its weight: the
/// ground's reaction (films and linear bearings on the ground, pedestal
/// supports) sums to the weight of the shaft, discs and pedestals, and to
/// nothing horizontally (a balance of the whole machine that the solver,
/// node by node, does not impose as such).
#[test]
fn the_supports_carry_the_weight_at_the_static_equilibrium() {
    for (file, rotor) in rotors() {
        for order in [Order::Full, Order::Reduced] {
            let model = LinearModel::new(&rotor, order);
            let (g, speed) = (9.81, 3000.0 * RPM);
            let u = model.equilibrium(speed, g).unwrap_or_else(|e| panic!("{file}: {e}"));
            let [rx, ry] = model.ground_reaction(&u, speed);
            let weight = g * (rotor.rotor_mass() + rotor.pedestals.iter().map(|p| p.mass).sum::<f64>());
            assert!((ry - weight).abs() < 1e-6 * weight, "{file} {order:?}: the ground holds {ry} N of {weight} N");
            assert!(rx.abs() < 1e-6 * weight, "{file} {order:?}: {rx} N horizontally");
        }
    }
}

/// The first four damped frequencies of ROSS's `rotor_example()` at rest,
/// as ROSS's own doctest prints them rounded: 92, 96, 275 and 297 rad/s.
#[test]
fn ross_example_has_the_frequencies_of_ross_doctest() {
    let rotor = Rotor::from_file(&Path::new(env!("CARGO_MANIFEST_DIR")).join("rotors/ross-example.toml")).unwrap();
    let model = LinearModel::new(&rotor, Order::Full);
    let m = model.base(0.0);
    let modes = model.modes(&m, 0.0, 60.0, OSCILLATORY_DAMPING_RATIO);
    let rad: Vec<f64> = modes.iter().map(|m| m.frequency_hz * std::f64::consts::TAU).collect();
    assert_eq!(rad.len(), 4, "{rad:?}");
    for (got, ross) in rad.iter().zip([92.0, 96.0, 275.0, 297.0]) {
        // ROSS rounds to whole rad/s: ±0.5, and its shear coefficient is
        // another formula than Cowper's (a few 1e-4 here).
        assert!((got - ross).abs() <= 0.5 + 1e-3 * ross, "{got} rad/s against ROSS's {ross}");
    }
}

fn oscillating_below(modes: &[WhirlingMode], limit: f64) -> Vec<f64> {
    modes.iter().map(|m| m.frequency_hz).filter(|&f| f < limit).collect()
}

/// Every rotor of `rotors/`: the reduced model's damped frequencies agree
/// with the full model's within 0.5 % up to the frequency the reduction
/// resolves (a quarter of the highest fixed-interface frequency it keeps), at rest on the Rayleigh
/// reference supports and on the linearised bearings at 3000 rpm.
#[test]
fn every_rotor_reduces_within_half_a_percent() {
    for (file, rotor) in rotors() {
        let full = LinearModel::new(&rotor, Order::Full);
        let reduced = LinearModel::new(&rotor, Order::Reduced);
        let limit = reduced.resolved_hz().expect("modes kept");
        let speed = 3000.0 * RPM;
        let cases = [("supports", full.on_supports(1e9), reduced.on_supports(1e9), 0.0)];
        for (case, mf, mr, w) in cases {
            check(
                &file,
                case,
                &full.modes(&mf, w, limit, OSCILLATORY_DAMPING_RATIO),
                &reduced.modes(&mr, w, limit, OSCILLATORY_DAMPING_RATIO),
                limit,
            );
        }
        let (mf, mr) = (full.linearized(speed, 9.81).unwrap(), reduced.linearized(speed, 9.81).unwrap());
        check(
            &file,
            "bearings at 3000 rpm",
            &full.modes(&mf, speed, limit, OSCILLATORY_DAMPING_RATIO),
            &reduced.modes(&mr, speed, limit, OSCILLATORY_DAMPING_RATIO),
            limit,
        );
    }

    fn check(file: &str, case: &str, full: &[WhirlingMode], reduced: &[WhirlingMode], limit: f64) {
        let (f, r) = (oscillating_below(full, limit), oscillating_below(reduced, limit));
        assert!(!f.is_empty(), "{file} {case}: no mode below {limit} Hz");
        assert_eq!(f.len(), r.len(), "{file} {case}: {f:?} vs {r:?}");
        for (a, b) in f.iter().zip(&r) {
            assert!(((b - a) / a).abs() < 5e-3, "{file} {case}: {b} Hz reduced vs {a} Hz full");
        }
    }
}
