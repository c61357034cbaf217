//! The static equilibrium a run starts from, over the parameter space:
//! light, upside-down and weightless rotors, wide clearances and stiff
//! walls, with and without faults, at rest and at speed. Each must build,
//! and the state it builds must be an equilibrium by the equations of
//! motion: `M a = F − K u` at rest, so the acceleration the simulator
//! starts with carries no force but the unbalance's (the static
//! equilibrium holds the weight; the unbalance `m e Ω²` at rotor angle 0,
//! along `+x`, half of each disc's on each of its nodes, is what sets the
//! rotor moving) and the solver's tolerance.

use rotorbed_core::params::{Parameters, RPM};
use rotorbed_core::reduced::{DISC1, DISC2, LEFT_JOURNAL, RIGHT_JOURNAL};
use rotorbed_core::Simulator;

/// Builds `p`, and checks that `M a` at the start is the unbalance force
/// to within the static solver's tolerance on every coordinate: 1e-10 of
/// the weight (at least 1e-10 N), or the rounding of the internal forces
/// where these dwarf it (a light rotor, a stiff wall): a few ulp of
/// `|K| |u|` and of the wall force `k_w c` at the clearance; here with
/// margins of 10 and 10³.
fn check(p: Parameters, what: &str) -> Simulator {
    let sim = Simulator::new(p).unwrap_or_else(|e| panic!("{what}: {e}"));
    let s = sim.state();
    let d = sim.dynamics();
    let mut force = d.mass * s.kinematics.acceleration;
    for i in [DISC1[0], DISC1[1], DISC2[0], DISC2[1]] {
        force[i] -= 0.5 * p.unbalance * p.initial_speed * p.initial_speed;
    }
    let weight = sim.weight().norm();
    let internal =
        (d.stiffness.abs() * s.kinematics.displacement.abs()).amax() + p.bearing.wall_stiffness * p.bearing.clearance;
    let tolerance = 1e-9 * weight.max(1.0) + 1e-13 * internal;
    assert!(force.amax() <= tolerance, "{what}: unbalanced force {:e} N (weight {weight:e} N)", force.amax());
    assert!(s.kinematics.displacement.iter().all(|x| x.is_finite()), "{what}");
    sim
}

/// The journals' offsets from the bearing centres, m.
fn journals(sim: &Simulator) -> [[f64; 2]; 2] {
    let u = sim.state().kinematics.displacement;
    let o = sim.outputs();
    [[u[LEFT_JOURNAL], u[LEFT_JOURNAL + 1]], [u[RIGHT_JOURNAL] - o.pedestal_x, u[RIGHT_JOURNAL + 1] - o.pedestal_y]]
}

#[test]
fn light_and_inverted_rotors_come_to_rest_on_the_wall_they_fall_towards() {
    for g in [9.81, 9.81e-6, 1e-9, -9.81, -1e-4] {
        for faults in [false, true] {
            let mut p = Parameters::default();
            p.gravity = g;
            p.rub.enabled = faults;
            p.looseness.enabled = faults;
            let sim = check(p, &format!("gravity {g}, faults {faults}"));
            // At rest there is no film: each journal lies on the bearing
            // wall on the side gravity pulls it to, or (with the faults)
            // the disc on the casing holds the shaft first (the casing is
            // centred on the equilibrium at 3000 rpm, which a light rotor
            // has near the bearing centre).
            let c = p.bearing.clearance;
            if sim.outputs().rub_contact {
                assert!(faults && g.abs() < 1.0, "gravity {g}: the disc rests on the casing");
                continue;
            }
            for [x, y] in journals(&sim) {
                assert!(x.abs() < 1e-3 * c, "gravity {g}: journal at x = {x:e}");
                assert!(y * g.signum() <= -c * (1.0 - 1e-9), "gravity {g}: journal at y = {y:e}, clearance {c:e}");
            }
        }
    }
}

#[test]
fn a_weightless_rotor_stays_centred() {
    let mut p = Parameters::default();
    p.gravity = 0.0;
    let sim = check(p, "gravity 0");
    assert!(sim.state().kinematics.displacement.amax() == 0.0);
}

#[test]
fn wide_clearances_and_stiff_walls_build_at_rest_and_at_speed() {
    for (clearance, wall) in [(3e-3, 1e9), (3e-2, 1e9), (3e-4, 2e10), (3e-4, 1e11), (3e-3, 1e11)] {
        for rpm in [0.0, 3000.0, 8000.0] {
            for faults in [false, true] {
                let mut p = Parameters::default();
                p.bearing.clearance = clearance;
                p.bearing.wall_stiffness = wall;
                p.initial_speed = rpm * RPM;
                p.rub.enabled = faults;
                p.looseness.enabled = faults;
                let what = format!("clearance {clearance:e} m, wall {wall:e} N/m, {rpm} rpm, faults {faults}");
                let sim = check(p, &what);
                // The film (at speed) or the wall holds each journal close
                // to its clearance circle, never far beyond it.
                for [x, y] in journals(&sim) {
                    let e = x.hypot(y) / clearance;
                    assert!(e < 1.1, "{what}: eccentricity {e}");
                }
            }
        }
    }
}
