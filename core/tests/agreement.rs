//! The simulator's own step against the reference implementation
//! ([`rotorbed_core::Reference`]: the dense Newmark–Newton step, its `26 × 26`
//! operator factorised for every speed, full Newton with a line search,
//! itself verified against closed-form solutions in `tests/newmark.rs`).
//!
//! Both start from the same state and step the same inputs at the same
//! internal step; every physical coordinate (journals, node 19, pedestal,
//! both nodes of each disc) must agree to 1e-9 m after every step of one
//! second, with both faults: at 3000, 4500 and 8000 rpm with the default
//! compliant casing, through a run-up from rest to 3000 rpm, and at 3000
//! and 8000 rpm with the rigid casing (augmented Lagrange and impact law).
//! `--nocapture` prints the worst difference of each case.
//!
//! At constant speed both continue from a settled motion, which must be
//! one that does not amplify rounding: the static equilibrium is unstable
//! at 4500 and 8000 rpm (oil whirl), and at 8000 rpm the start-up can pass
//! through seconds of chaotic, intermittent rubbing whose length depends on
//! the rounding of the whole history (measured: a relative 1e-12
//! perturbation grew to 5e-4 m within a second after two and after four
//! seconds of one run, and stayed below 3e-14 m after two seconds of
//! another). So the reference settles second by second until such a
//! perturbation grows by less than 1e-11 m over the next second (at most
//! ten seconds); only such a motion can tell an algorithm's error from the
//! rotor's own sensitivity. The run-up from rest does not amplify
//! (6e-14 m).

use rotorbed_core::params::{Parameters, RIGID_CASING_TOLERANCE, RPM};
use rotorbed_core::{Reference, Simulator};

/// The model's physical coordinates (the rest are modal, not in metres).
const PHYSICAL: usize = 14;
/// Largest difference allowed, m.
const AGREEMENT: f64 = 1e-9;
/// Longest settling before the comparison at constant speed, s.
const MAX_SETTLE: f64 = 10.0;
/// A settled motion amplifies a relative 1e-12 perturbation of the
/// displacements by less than this over a second, m.
const INSENSITIVE: f64 = 1e-11;

/// The largest difference of a physical coordinate, m.
fn difference(a: &Simulator, b: &Simulator) -> f64 {
    let (a, b) = (a.state().kinematics.displacement, b.state().kinematics.displacement);
    (0..PHYSICAL).map(|i| (a[i] - b[i]).abs()).fold(0.0, f64::max)
}

/// Steps `a` with the simulator's own step and `b` with the reference for
/// one second of `speed(t)`; the largest difference after any step, m.
fn race(a: &mut Simulator, b: &mut Simulator, reference: &mut Reference, speed: impl Fn(f64) -> f64) -> f64 {
    let h = a.parameters().solver.time_step;
    let mut worst: f64 = 0.0;
    for k in 1..=(1.0 / h).round() as usize {
        let w = speed(k as f64 * h);
        a.step(h, w).unwrap_or_else(|e| panic!("step {k}: {e}"));
        reference.step(b, h, w).unwrap_or_else(|e| panic!("reference step {k}: {e}"));
        worst = worst.max(difference(a, b));
    }
    worst
}

/// How far a relative 1e-12 perturbation of `sim`'s displacements takes
/// the reference in one second at constant `speed`, m.
fn sensitivity(sim: &Simulator, speed: f64) -> f64 {
    let (mut a, mut b) = (sim.clone(), sim.clone());
    let mut s = b.state();
    s.kinematics.displacement *= 1.0 + 1e-12;
    b.set_state(s);
    let (mut ra, mut rb) = (Reference::new(&a), Reference::new(&b));
    let h = sim.parameters().solver.time_step;
    let mut worst: f64 = 0.0;
    for _ in 0..(1.0 / h).round() as usize {
        ra.step(&mut a, h, speed).expect("reference step");
        rb.step(&mut b, h, speed).expect("reference step");
        worst = worst.max(difference(&a, &b));
    }
    worst
}

/// One second of `speed(t)` both ways from `params`' initial state (at
/// constant speed, `settle`: from a motion the reference settled to that
/// does not amplify rounding); the largest difference of a physical
/// coordinate after any step, m.
fn worst_difference(params: Parameters, settle: bool, speed: impl Fn(f64) -> f64) -> f64 {
    let mut reference_sim = Simulator::new(params).expect("parameters build");
    let mut reference = Reference::new(&reference_sim);
    if settle {
        let mut settled = 0.0;
        loop {
            reference.step(&mut reference_sim, 1.0, speed(0.0)).expect("settling run");
            settled += 1.0;
            let growth = sensitivity(&reference_sim, speed(0.0));
            if growth < INSENSITIVE {
                println!("  settled after {settled} s (a 1e-12 perturbation grows to {growth:.1e} m)");
                break;
            }
            assert!(settled < MAX_SETTLE, "no motion insensitive to rounding within {MAX_SETTLE} s");
        }
    }
    let mut lean = reference_sim.clone();
    race(&mut lean, &mut reference_sim, &mut reference, speed)
}

fn at(rpm: f64, tolerance: f64) -> Parameters {
    let mut p = Parameters::default();
    p.initial_speed = rpm * RPM;
    p.rub.tolerance = tolerance;
    p
}

fn check(case: &str, worst: f64) {
    println!("{case}: worst difference {worst:.3e} m");
    assert!(worst <= AGREEMENT, "{case}: the step differs from the reference by {worst:e} m");
}

#[test]
fn agrees_with_the_reference_at_constant_speed_with_the_compliant_casing() {
    for rpm in [3000.0, 4500.0, 8000.0] {
        check(&format!("{rpm} rpm, compliant casing"), worst_difference(at(rpm, f64::INFINITY), true, |_| rpm * RPM));
    }
}

#[test]
fn agrees_with_the_reference_through_a_run_up_from_rest() {
    let top = 3000.0 * RPM;
    check("run-up 0 to 3000 rpm in 1 s", worst_difference(at(0.0, f64::INFINITY), false, |t| top * t));
}

#[test]
fn agrees_with_the_reference_with_the_rigid_casing() {
    for rpm in [3000.0, 8000.0] {
        check(
            &format!("{rpm} rpm, rigid casing"),
            worst_difference(at(rpm, RIGID_CASING_TOLERANCE), true, |_| rpm * RPM),
        );
    }
}
