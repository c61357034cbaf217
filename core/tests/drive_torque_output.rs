//! The simulator's `drive.torque` output (docs/model.md, "Drive torque"):
//! the mean torque the drive supplied over the last step, with the speed
//! jump of a held input counted as the impulse `I_p ΔΩ` at the step's
//! start. Checked against
//! * analytic cases: the weight torque of the unbalances at rest, and the
//!   centred journals (no gravity, no unbalance) where the torque is
//!   `I_p Ω̇` plus Petroff's drag exactly;
//! * the rotor's spin-momentum balance over a run-up with held, jumping
//!   speeds, `Σ T̄ h_c = I_p ΔΩ + ∫ (T_b + T_r + T_u) dt`, with the integral
//!   evaluated here from the public state after every internal step (the
//!   disc centres' accelerations, the journals relative to their housings,
//!   node 19 relative to the casing) by the force laws' torque functions;
//! * the power balance of a steady synchronous whirl: the unbalance's mean
//!   torque is `−m e Ω² Im(z̄₁)` with `z₁` the first order of each disc
//!   centre's orbit `x + iy` (from the position outputs alone, no
//!   acceleration), plus the drag at the journals' mean positions.

use rotorbed_core::forces::drive_torque::{bearing_drag, rub_torque, unbalance_torque, SHAFT_POLAR_INERTIA};
use rotorbed_core::forces::oil_film::ShortBearing;
use rotorbed_core::forces::rub::Rub;
use rotorbed_core::params::RPM;
use rotorbed_core::reduced::{DISC1, DISC2, LEFT_JOURNAL, PEDESTAL, RIGHT_JOURNAL, RUB_NODE};
use rotorbed_core::{Parameters, Simulator, State};
use std::f64::consts::{PI, TAU};

/// One internal step `h` of a communication step held at `w` whose start
/// jumped to `w`: the jump with its first internal step, as the coarse
/// simulator takes it.
fn internal_step(sim: &mut Simulator, h: f64, w: f64, first: bool) {
    if first { sim.step_from(h, w, w) } else { sim.step(h, w) }.unwrap();
}

fn faults_off(mut p: Parameters) -> Parameters {
    p.rub.enabled = false;
    p.looseness.enabled = false;
    p
}

/// The drag, rub and unbalance torques at a state, N·m, from the public
/// state and the force laws (compliant casing: the rub's normal force is
/// the contact law's at the state's multiplier). The unbalance acts on the
/// disc centre, the mean of the disc's two nodes.
fn terms(p: &Parameters, casing: [f64; 2], s: &State) -> f64 {
    let [others, rub] = terms_apart(p, casing, s);
    others + rub
}

/// [`terms`] as the drag and unbalance torque, and the rub's.
fn terms_apart(p: &Parameters, casing: [f64; 2], s: &State) -> [f64; 2] {
    let k = &s.kinematics;
    let (u, v, a) = (&k.displacement, &k.velocity, &k.acceleration);
    let bearing = ShortBearing::from(&p.bearing);
    let left =
        bearing_drag(&bearing, [u[LEFT_JOURNAL], u[LEFT_JOURNAL + 1]], [v[LEFT_JOURNAL], v[LEFT_JOURNAL + 1]], s.speed);
    let rel = |x: &nalgebra::SVector<f64, { rotorbed_core::reduced::N_DOF }>| {
        [x[RIGHT_JOURNAL] - x[PEDESTAL], x[RIGHT_JOURNAL + 1] - x[PEDESTAL + 1]]
    };
    let right = bearing_drag(&bearing, rel(u), rel(v), s.speed);
    let rub = if p.rub.enabled {
        let law = Rub::from(&p.rub);
        let position = [u[RUB_NODE] - casing[0], u[RUB_NODE + 1] - casing[1]];
        let normal = law.contact(position, s.multiplier).normal_force;
        rub_torque(&law, position, [v[RUB_NODE], v[RUB_NODE + 1]], s.speed, normal)
    } else {
        0.0
    };
    let unbalance: f64 = [DISC1, DISC2]
        .iter()
        .map(|d| {
            let centre = [0.5 * (a[d[0]] + a[d[1]]), 0.5 * (a[d[0] + 1] + a[d[1] + 1])];
            unbalance_torque(p.unbalance, s.rotor_angle, centre, p.gravity)
        })
        .sum();
    [left + right + unbalance, rub]
}

/// At rest the drive holds the unbalances' weight, `2 m e g cos φ` (φ = 0
/// as built): no drag without speed, no friction without slip. Turned half
/// a revolution at a crawl, the torque less that of the same rotor without
/// unbalance (the films' drag) follows `2 m e g cos φ`.
#[test]
fn at_rest_the_drive_holds_the_unbalance_weight() {
    let p = Parameters::default();
    let weight = 2.0 * p.unbalance * p.gravity;
    let mut sim = Simulator::new(p).unwrap();
    let t0 = sim.outputs().drive_torque;
    assert!((t0 - weight).abs() < 1e-9 * weight, "{t0} vs {weight} = 2 m e g");
    assert!((weight - 3.0607e-3).abs() < 1e-7);
    let mut balanced = Simulator::new(Parameters { unbalance: 0.0, ..p }).unwrap();
    // Half a turn in 2 s, in 10 ms steps.
    let speed = 0.5 * TAU / 2.0;
    for n in 1..=200 {
        let (phi0, phi1) = (sim.outputs().rotor_angle, speed * n as f64 * 0.01);
        for s in [&mut sim, &mut balanced] {
            s.step_from(0.01, speed, speed).unwrap();
        }
        assert!((sim.outputs().rotor_angle - phi1).abs() < 1e-9);
        // The step's mean of cos φ.
        let cos_mean = (phi1.sin() - phi0.sin()) / (phi1 - phi0);
        let (t, drag) = (sim.outputs().drive_torque, balanced.outputs().drive_torque);
        // (The start's jump, I_p ΔΩ/h, is in both.)
        let unbalance = t - drag;
        assert!(
            (unbalance - weight * cos_mean).abs() < 1e-4 * weight,
            "φ = {phi1}: {unbalance} vs {}",
            weight * cos_mean
        );
    }
}

/// Without gravity and unbalance the journals stay centred, the film
/// carries no load, and the drive torque is `I_p Ω̇` plus Petroff's drag of
/// both bearings, `2 · 2π η Ω R³ L / c`, exactly (the trapezoidal rule
/// integrates the linear drag of a ramp without error): over a ramp, over
/// a held speed after a jump (`I_p ΔΩ / h_c`), and over a ramp after a jump.
#[test]
fn centred_journals_need_inertia_and_petroff() {
    let mut p = faults_off(Parameters::default());
    p.gravity = 0.0;
    p.unbalance = 0.0;
    let b = &p.bearing;
    let petroff = |w: f64| 2.0 * TAU * b.viscosity * w * (0.5 * b.diameter).powi(3) * b.length / b.clearance;
    let mut sim = Simulator::new(p).unwrap();
    assert_eq!(sim.outputs().drive_torque, 0.0);
    let ip = SHAFT_POLAR_INERTIA;
    assert!((ip - 5.006e-4).abs() < 1e-7);
    let close = |got: f64, want: f64, what: &str| {
        assert!((got - want).abs() < 1e-12 * want.abs(), "{what}: {got} vs {want}");
    };
    // Ramp 0 -> 1000 rpm in 0.1 s, in 1 ms steps.
    let (w1, hc) = (1000.0 * RPM, 1e-3);
    for n in 1..=100 {
        let (wa, wb) = (w1 * (n - 1) as f64 / 100.0, w1 * n as f64 / 100.0);
        sim.step(hc, wb).unwrap();
        close(sim.outputs().drive_torque, ip * (wb - wa) / hc + petroff(0.5 * (wa + wb)), "ramp");
    }
    // A held input jumping to 1200 rpm.
    let w2 = 1200.0 * RPM;
    sim.step_from(hc, w2, w2).unwrap();
    close(sim.outputs().drive_torque, ip * (w2 - w1) / hc + petroff(w2), "jump, then held");
    sim.step_from(hc, w2, w2).unwrap();
    close(sim.outputs().drive_torque, petroff(w2), "held");
    // A jump to 1100 rpm, then a ramp to 1300 rpm (an FMI 2.0 input with its derivative).
    let (w3, w4) = (1100.0 * RPM, 1300.0 * RPM);
    sim.step_from(2.0 * hc, w3, w4).unwrap();
    close(sim.outputs().drive_torque, ip * (w4 - w2) / (2.0 * hc) + petroff(0.5 * (w3 + w4)), "jump and ramp");
}

/// The spin-momentum balance of a run-up 0 -> 3000 rpm in 0.25 s with both
/// faults, the speed held over each 1 ms communication step and jumping at
/// each communication point (a co-simulation master's held input): the
/// drive's angular impulse `Σ T̄ h_c` against `I_p ΔΩ` plus the
/// trapezoidal integral of the drag, rub and unbalance torques evaluated
/// here after every internal step of a second simulator stepped one
/// internal step at a time (the same motion bit for bit). The fine run's
/// own outputs give the same impulse: the output does not depend on the
/// communication grid.
#[test]
fn spin_momentum_balances_over_a_held_run_up() {
    let p = Parameters::default();
    let mut coarse = Simulator::new(p).unwrap();
    let mut fine = Simulator::new(p).unwrap();
    let casing = coarse.casing_centre();
    // 1 ms communication steps of whole internal steps.
    let hc = 1e-3;
    let per = (hc / p.solver.time_step).round() as usize;
    let h = hc / per as f64;
    assert_eq!(h, p.solver.time_step);
    let n_steps = 250;
    let speed = |n: usize| 3000.0 * RPM * n as f64 / n_steps as f64;
    let (mut impulse, mut fine_impulse, mut integral, mut scale) = (0.0, 0.0, 0.0, 0.0);
    for n in 1..=n_steps {
        let w = speed(n);
        coarse.step_from(hc, w, w).unwrap();
        impulse += coarse.outputs().drive_torque * hc;
        // The same step one internal step at a time; the terms at its start
        // are those after the jump.
        let mut start = fine.state();
        start.speed = w;
        let mut before = terms(&p, casing, &start);
        for k in 0..per {
            internal_step(&mut fine, h, w, k == 0);
            fine_impulse += fine.outputs().drive_torque * h;
            let after = terms(&p, casing, &fine.state());
            integral += 0.5 * h * (before + after);
            scale += 0.5 * h * (before.abs() + after.abs());
            before = after;
        }
        assert_eq!(fine.state().kinematics, coarse.state().kinematics, "step {n}: not the same motion");
    }
    let inertia = SHAFT_POLAR_INERTIA * speed(n_steps);
    let balance = inertia + integral;
    let tol = 1e-12 * (inertia + scale);
    assert!((impulse - balance).abs() < tol, "Σ T h = {impulse} vs I_p ΔΩ + ∫ = {inertia} + {integral}");
    assert!((fine_impulse - impulse).abs() < tol, "fine grid {fine_impulse} vs {impulse}");
    // The run rubbed, and the loads took a fair share of the impulse.
    assert!(integral > 0.05 * inertia, "{integral} vs {inertia}");
}

/// The first order of `x + iy` on whole revolutions: `mean(z e^{−iφ})`.
fn first_order(z: &[(f64, f64)], phi: &[f64]) -> (f64, f64) {
    let n = z.len() as f64;
    z.iter().zip(phi).fold((0.0, 0.0), |(re, im), ((x, y), f)| {
        let (s, c) = f.sin_cos();
        (re + (x * c + y * s) / n, im + (y * c - x * s) / n)
    })
}

/// Steady synchronous whirl near the first critical speed, faults off: over
/// whole revolutions the drive's mean torque is the drag along the orbit
/// plus the unbalances' `−m e Ω² Im(z₁)` per disc, the power the lateral
/// damping takes, with `z₁` the first order of the disc-centre outputs
/// (positions only; the output integrates the Newmark accelerations). The
/// left journal whirls at ε = 0.11 … 0.94 here, which raises the drag by
/// 60 % over its value at the journals' mean positions; the unbalance's
/// share is checked to 0.1 % (measured: 4e-6).
#[test]
fn steady_whirl_takes_the_unbalance_power() {
    let p = faults_off(Parameters::default());
    let w = 2800.0 * RPM;
    let mut sim = Simulator::new(Parameters { initial_speed: w, ..p }).unwrap();
    let bearing = ShortBearing::from(&p.bearing);
    // Settle for 3 s, then 40 revolutions (to a fraction of a step) sampled
    // at every internal step.
    let h = p.solver.time_step;
    sim.step(3.0, w).unwrap();
    let n = (40.0 * TAU / w / h).round() as usize;
    let revolutions = n as f64 * h * w / TAU;
    assert!((revolutions - 40.0).abs() < 0.01, "{revolutions}");
    let (mut torque, mut drag, mut phi, mut d1, mut d2) = (0.0, 0.0, vec![], vec![], vec![]);
    for _ in 0..n {
        sim.step(h, w).unwrap();
        let o = sim.outputs();
        torque += o.drive_torque / n as f64;
        phi.push(o.rotor_angle);
        d1.push((o.disc1_x, o.disc1_y));
        d2.push((o.disc2_x, o.disc2_y));
        let s = sim.state();
        let (u, v) = (&s.kinematics.displacement, &s.kinematics.velocity);
        let (j, q) = (RIGHT_JOURNAL, PEDESTAL);
        drag += (bearing_drag(&bearing, [u[0], u[1]], [v[0], v[1]], w)
            + bearing_drag(&bearing, [u[j] - u[q], u[j + 1] - u[q + 1]], [v[j] - v[q], v[j + 1] - v[q + 1]], w))
            / n as f64;
    }
    let unbalance: f64 = [d1, d2].iter().map(|d| -p.unbalance * w * w * first_order(d, &phi).1).sum();
    let rest = torque - drag;
    let b = &p.bearing;
    let petroff = 2.0 * 2.0 * PI * b.viscosity * w * (0.5 * b.diameter).powi(3) * b.length / b.clearance;
    eprintln!(
        "mean {torque:.6e} N·m: drag {drag:.6e} (Petroff {petroff:.6e}), unbalance {unbalance:.6e}, rest {rest:.6e}"
    );
    assert!(drag > petroff, "drag {drag} vs Petroff {petroff}");
    assert!(unbalance > 0.05 * torque, "the unbalance's share {unbalance} of {torque}");
    assert!((rest - unbalance).abs() < 1e-3 * unbalance, "mean {torque} − drag {drag} = {rest} vs {unbalance}");
}

/// The unbalances' angular impulse over a step from `a` to `b`, N·m·s,
/// from the disc centres' velocity change (the disc's momentum, whatever
/// impulses it took): `m e ⟨u⊥⟩·Δċ + m e g ⟨cos φ⟩ h`, the angle's
/// functions averaged over the step's ends.
fn unbalance_impulse(p: &Parameters, a: &State, b: &State, h: f64) -> f64 {
    let (sa, ca) = a.rotor_angle.sin_cos();
    let (sb, cb) = b.rotor_angle.sin_cos();
    let (va, vb) = (&a.kinematics.velocity, &b.kinematics.velocity);
    [DISC1, DISC2]
        .iter()
        .map(|d| {
            let dv = |k: usize| 0.5 * (vb[d[0] + k] + vb[d[1] + k] - va[d[0] + k] - va[d[1] + k]);
            p.unbalance * (0.5 * (ca + cb) * (dv(1) + p.gravity * h) - 0.5 * (sa + sb) * dv(0))
        })
        .sum()
}

/// The rigid casing: loaded steps end with an impact (module `contact`),
/// whose angular impulse the output counts (the rub's friction on the
/// step's mean normal force, the unbalances' share of the velocity jump).
/// The same run-up as above, held speeds: the impulse does not depend on
/// the communication grid, stays finite through the impacts, and balances
/// the spin momentum to 0.1 % of the loads' share (measured: 1.1e-4) with the terms evaluated
/// here from the states after each internal step by other means: the rub's
/// friction `f R_d h F̄_n` on the `rub.normal_force` output (the step's mean
/// normal force; the slip is ΩR_d ≫ the smoothing), the unbalances' from the
/// disc centres' velocity change, and the drag by the trapezoidal rule.
#[test]
fn rigid_casing_impulse_is_grid_independent() {
    let mut p = Parameters::default();
    p.rub.tolerance = rotorbed_core::params::RIGID_CASING_TOLERANCE;
    let mut coarse = Simulator::new(p).unwrap();
    let mut fine = Simulator::new(p).unwrap();
    let (hc, n_steps) = (1e-3, 250);
    let per = (hc / p.solver.time_step).round() as usize;
    let h = hc / per as f64;
    assert_eq!(h, p.solver.time_step);
    let speed = |n: usize| 3000.0 * RPM * n as f64 / n_steps as f64;
    let friction = p.rub.friction * Rub::from(&p.rub).disc_radius;
    let bearing = ShortBearing::from(&p.bearing);
    let drag = |s: &State| {
        let (u, v) = (&s.kinematics.displacement, &s.kinematics.velocity);
        let (j, q) = (RIGHT_JOURNAL, PEDESTAL);
        bearing_drag(&bearing, [u[0], u[1]], [v[0], v[1]], s.speed)
            + bearing_drag(&bearing, [u[j] - u[q], u[j + 1] - u[q + 1]], [v[j] - v[q], v[j + 1] - v[q + 1]], s.speed)
    };
    let (mut impulse, mut fine_impulse, mut loads, mut touching) = (0.0, 0.0, 0.0, 0);
    for n in 1..=n_steps {
        let w = speed(n);
        coarse.step_from(hc, w, w).unwrap();
        assert!(coarse.outputs().drive_torque.is_finite());
        impulse += coarse.outputs().drive_torque * hc;
        let mut a = fine.state();
        a.speed = w;
        for k in 0..per {
            internal_step(&mut fine, h, w, k == 0);
            fine_impulse += fine.outputs().drive_torque * h;
            touching += fine.outputs().rub_contact as usize;
            let b = fine.state();
            loads += 0.5 * h * (drag(&a) + drag(&b))
                + unbalance_impulse(&p, &a, &b, h)
                + friction * h * fine.outputs().rub_normal_force;
            a = b;
        }
        assert_eq!(fine.state().kinematics, coarse.state().kinematics, "step {n}: not the same motion");
    }
    let inertia = SHAFT_POLAR_INERTIA * speed(n_steps);
    assert!((fine_impulse - impulse).abs() < 1e-12 * impulse, "fine grid {fine_impulse} vs {impulse}");
    assert!(touching > 1000, "the disc touched the casing in {touching} internal steps");
    eprintln!("rigid: impulse {impulse} = inertia {inertia} + loads {}; evaluated {loads}", impulse - inertia);
    assert!((impulse - inertia - loads).abs() < 1e-3 * loads, "{impulse} vs {inertia} + {loads}");
}

/// Parameters so far outside the physical that the initial state or its
/// drive torque is not finite are refused when the simulator is built
/// (the FMU then refuses to leave its initialization, naming the reason),
/// never passed on as a NaN or infinite output.
#[test]
fn a_state_that_is_not_finite_is_refused_at_build() {
    use rotorbed_core::simulator::BuildError;
    let cases: [fn(&mut Parameters); 3] =
        [|p| p.unbalance = f64::MAX, |p| p.pedestal.mass = 5e-324, |p| p.gravity = f64::MAX];
    for set in cases {
        let mut p = Parameters::default();
        set(&mut p);
        let e = Simulator::new(p).expect_err("refused");
        assert_eq!(e, BuildError::NotFinite(0.0), "{e}");
        assert!(e.to_string().contains("not finite"), "{e}");
    }
}
