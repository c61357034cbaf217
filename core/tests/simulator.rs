//! The simulator end to end: run-up from rest with both faults, Newton and
//! augmented-Lagrange convergence at the paper's speeds, static equilibrium,
//! state round trips and parameter validation.

use rotorbed_core::params::{Parameters, BOOLEAN_PARAMETERS, REAL_PARAMETERS, RIGID_CASING_TOLERANCE, RPM};
use rotorbed_core::reduced::{LEFT_JOURNAL, PEDESTAL, RIGHT_JOURNAL, RUB_NODE};
use rotorbed_core::{Simulator, State};

fn at_speed(rpm: f64) -> Simulator {
    let mut p = Parameters::default();
    p.initial_speed = rpm * RPM;
    Simulator::new(p).expect("default parameters build")
}

/// Eccentricity of both journals relative to their housings.
fn eccentricities(sim: &Simulator) -> [f64; 2] {
    let u = sim.state().kinematics.displacement;
    let c = sim.parameters().bearing.clearance;
    let left = (u[LEFT_JOURNAL].hypot(u[LEFT_JOURNAL + 1])) / c;
    let right = ((u[RIGHT_JOURNAL] - u[PEDESTAL]).hypot(u[RIGHT_JOURNAL + 1] - u[PEDESTAL + 1])) / c;
    [left, right]
}

/// From rest through a linear ramp to 10000 rpm in 10 s
/// with both faults, finite outputs throughout, and the journals never
/// further into the bearing wall than the wall law allows for the loads at
/// hand: the wall force `k_w (ε − 1) c` never exceeds 1 kN, i.e. 1 µm.
#[test]
fn run_up_from_rest_to_10000_rpm_with_both_faults() {
    let mut sim = at_speed(0.0);
    let p = *sim.parameters();
    let (duration, top, dt) = (10.0, 10000.0 * RPM, 1e-3);
    let mut worst_wall: f64 = 0.0;
    let (mut contacts, mut lifted) = (0, 0);
    let n = (duration / dt) as usize;
    for k in 1..=n {
        sim.step(dt, top * k as f64 / n as f64).unwrap_or_else(|e| panic!("step {k}: {e}"));
        let o = sim.outputs();
        let all = [o.disc1_x, o.disc1_y, o.disc2_x, o.disc2_y, o.journal_left_x, o.journal_left_y, o.journal_right_x];
        assert!(all
            .iter()
            .chain(&[o.journal_right_y, o.pedestal_x, o.pedestal_y, o.rub_normal_force])
            .all(|v| v.is_finite()));
        assert!((0.0..std::f64::consts::TAU).contains(&o.rotor_angle));
        contacts += o.rub_contact as u32;
        lifted += (o.pedestal_y > 0.0) as u32;
        for e in eccentricities(&sim) {
            worst_wall = worst_wall.max((e - 1.0) * p.bearing.clearance);
        }
    }
    println!(
        "run-up: deepest wall penetration {worst_wall:.3e} m, {contacts} samples in rub contact, \
         {lifted} with the pedestal lifted off its seat"
    );
    // Both faults act: the disc rubs and the loose pedestal lifts (with the
    // rub or the looseness silently off, one of these counts would be 0).
    assert!(contacts > 0, "the run-up never rubbed");
    assert!(lifted > 0, "the pedestal never lifted off its seat");
    assert!(worst_wall < 1e3 / p.bearing.wall_stiffness, "journal {worst_wall} m into the wall");
    assert!((sim.state().speed - top).abs() < 1e-9);
    assert!((sim.state().time - duration).abs() < 1e-9);
}

/// Newton converges at the paper's three speeds with both faults, from
/// static equilibrium through the start-up transient to the faulted steady
/// state; the iteration counts are printed (`--nocapture`). Steps in which
/// the rub carries load take two augmented-Lagrange passes (the multiplier
/// is always updated once), hence up to about twice the iterations where
/// the disc rubs all round (3000 rpm).
#[test]
fn newton_converges_at_3000_4500_8000_rpm_with_both_faults() {
    for rpm in [3000.0, 4500.0, 8000.0] {
        let mut sim = at_speed(rpm);
        let (mut total, mut worst, mut steps, mut passes) = (0u64, 0u32, 0u64, 0u32);
        let h = sim.parameters().solver.time_step;
        for _ in 0..(1.0 / h) as usize {
            sim.step(h, rpm * RPM).unwrap_or_else(|e| panic!("{rpm} rpm: {e}"));
            let s = sim.last_step_stats();
            total += s.newton_iterations as u64;
            worst = worst.max(s.newton_iterations);
            passes = passes.max(s.multiplier_passes);
            steps += 1;
        }
        println!(
            "{rpm} rpm: Newton iterations mean {:.2}, max {worst}; AL passes max {passes}",
            total as f64 / steps as f64
        );
        assert!(worst <= 12, "{rpm} rpm: a step needed {worst} Newton iterations");
        assert!(total as f64 / steps as f64 <= 8.0);
    }
}

/// With the rigid casing, wherever disc 2 touches the casing after a step,
/// its penetration is below the tolerance ζ (the augmented-Lagrange loop
/// did its job), and the loop needed only a few passes. Checked at
/// 8000 rpm, through the start-up transient in which disc 2 hits and rubs
/// the casing.
#[test]
fn augmented_lagrange_meets_the_penetration_tolerance() {
    let mut p = Parameters::default();
    p.rub.tolerance = RIGID_CASING_TOLERANCE;
    p.initial_speed = 8000.0 * RPM;
    let mut sim = Simulator::new(p).unwrap();
    let (c, zeta) = (sim.casing_centre(), p.rub.tolerance);
    let (mut touching, mut worst_pass, mut worst_pen) = (0, 0, 0.0f64);
    let h = p.solver.time_step;
    for _ in 0..(0.5 / h) as usize {
        sim.step(h, 8000.0 * RPM).unwrap();
        let u = sim.state().kinematics.displacement;
        let pen = (u[RUB_NODE] - c[0]).hypot(u[RUB_NODE + 1] - c[1]) - p.rub.clearance;
        if sim.outputs().rub_contact {
            touching += 1;
            worst_pen = worst_pen.max(pen.abs());
            assert!(pen.abs() < zeta, "penetration {pen} m with tolerance {zeta} m");
            worst_pass = worst_pass.max(sim.last_step_stats().multiplier_passes);
        }
    }
    println!("AL: {touching} steps in contact, worst |penetration| {worst_pen:.3e} m, worst passes {worst_pass}");
    assert!(touching > 100, "the test must see sustained contact, saw {touching} steps");
    assert!(worst_pass <= 5);
    // Plain penalty (ζ = ∞) on the same case penetrates beyond ζ: the loop is
    // what keeps the tolerance.
    p.rub.tolerance = f64::INFINITY;
    let mut penalty = Simulator::new(p).unwrap();
    let mut deepest: f64 = 0.0;
    for _ in 0..(0.5 / h) as usize {
        penalty.step(h, 8000.0 * RPM).unwrap();
        let u = penalty.state().kinematics.displacement;
        deepest = deepest.max((u[RUB_NODE] - c[0]).hypot(u[RUB_NODE + 1] - c[1]) - p.rub.clearance);
    }
    assert!(deepest > zeta, "penalty alone penetrated only {deepest} m");
}

/// The rigid casing's impact law (plastic, velocity level): after every
/// step in which the contact carries load, disc 2 has no velocity normal
/// to the casing, on the first touch as in sustained rub. And the reported
/// `rub.normal_force` is a force, not an impulse per step: at 3000 rpm,
/// where disc 2 rubs all round, its mean over 0.2 s from one state is the
/// same at h and h/2 (an impulse-per-step artefact would differ by 2×; a
/// rebound the trapezoidal rule left in would show as a normal velocity).
#[test]
fn rub_contact_is_plastic_and_its_force_independent_of_the_step() {
    let mut p = Parameters::default();
    p.rub.tolerance = RIGID_CASING_TOLERANCE;
    p.initial_speed = 3000.0 * RPM;
    let mut sim = Simulator::new(p).unwrap();
    let c = sim.casing_centre();
    let h = p.solver.time_step;
    let mut loaded = 0;
    for _ in 0..(1.0 / h) as usize {
        sim.step(h, p.initial_speed).unwrap();
        let s = sim.state();
        let (u, v) = (s.kinematics.displacement, s.kinematics.velocity);
        let (x, y) = (u[RUB_NODE] - c[0], u[RUB_NODE + 1] - c[1]);
        let r = x.hypot(y);
        let normal_velocity = (x * v[RUB_NODE] + y * v[RUB_NODE + 1]) / r;
        if s.multiplier > 0.0 {
            loaded += 1;
            assert!(normal_velocity.abs() < 1e-12, "normal velocity {normal_velocity} m/s at t = {}", s.time);
        }
    }
    assert!(loaded > 1000, "only {loaded} loaded steps");
    let start = sim.state();
    let mean_force = |h: f64| {
        let mut q = p;
        q.solver.time_step = h;
        let mut s = Simulator::new(q).unwrap();
        s.set_state(start);
        let n = (0.2 / h).round() as usize;
        (0..n)
            .map(|_| {
                s.step(h, p.initial_speed).unwrap();
                s.outputs().rub_normal_force
            })
            .sum::<f64>()
            / n as f64
    };
    let (whole, half) = (mean_force(h), mean_force(0.5 * h));
    println!("mean rub normal force over 0.2 s: {whole:.4} N at h, {half:.4} N at h/2");
    assert!(whole > 1.0, "disc 2 must rub: mean force {whole} N");
    assert!((whole - half).abs() < 0.01 * whole, "{whole} N at h vs {half} N at h/2");
}

/// A rotor at rest with the casing centred on the bearing axis lies on the
/// casing (its static sag exceeds c_r, docs/model.md). The rigid rub, stepped in
/// time, settles to the casing's static reaction, which an independent
/// route gives: the static-equilibrium solver with a stiff penalty casing
/// (k_r = 1e9 N/m, ζ = ∞; its 19 nm of penetration changes the reaction by
/// ~1e-6). A `rub.normal_force` that reported the step's multiplier rather
/// than the mean force (`λ = 2F` in sustained contact) would be 2× off.
#[test]
fn rotor_at_rest_on_the_casing_carries_the_static_reaction() {
    let mut p = Parameters::default();
    p.rub.tolerance = RIGID_CASING_TOLERANCE;
    p.rub.casing_auto = false;
    p.rub.casing_centre = [0.0, 0.0];
    let mut stiff = p;
    stiff.rub.stiffness = 1e9;
    stiff.rub.tolerance = f64::INFINITY;
    let reaction = Simulator::new(stiff).unwrap().outputs().rub_normal_force;
    let mut sim = Simulator::new(p).unwrap();
    sim.step(1.0, 0.0).unwrap();
    let o = sim.outputs();
    println!("at rest on the casing: {} N stepped, {reaction} N static", o.rub_normal_force);
    assert!(reaction > 1.0 && o.rub_contact);
    assert!((o.rub_normal_force - reaction).abs() < 1e-5 * reaction, "{} N vs {reaction} N", o.rub_normal_force);
}

/// The static equilibrium balances the weight: the vertical oil-film forces
/// of both bearings carry the whole rotor (shaft mass from the element
/// matrices, independent of the reduction) at 3000 rpm with faults off.
#[test]
fn static_equilibrium_carries_the_weight() {
    let mut p = Parameters::default();
    p.initial_speed = 3000.0 * RPM;
    p.rub.enabled = false;
    p.looseness.enabled = false;
    let sim = Simulator::new(p).unwrap();
    let u = sim.state().kinematics.displacement;
    let b = rotorbed_core::forces::oil_film::ShortBearing::from(&p.bearing);
    let left = b.force([u[0], u[1]], [0.0; 2], p.initial_speed);
    let right = b.force([u[2] - u[6], u[3] - u[7]], [0.0; 2], p.initial_speed);
    let shaft_mass: f64 =
        rotorbed_core::assembly::shaft_elements().iter().map(|e| e.area() * e.length * e.material.density).sum();
    let weight = shaft_mass * p.gravity;
    assert!(
        ((left[1] + right[1]) - weight).abs() < 1e-8 * weight,
        "films carry {} N of {weight} N",
        left[1] + right[1]
    );
    assert!((left[0] + right[0]).abs() < 1e-8 * weight, "net horizontal film force {}", left[0] + right[0]);
    // The pedestal sits on the foundation under the right film's load plus its own weight.
    let seat = -(right[1] + p.pedestal.mass * p.gravity) / p.looseness.foundation_stiffness;
    assert!((u[7] - seat).abs() < 1e-6 * seat.abs());
}

/// A state taken out as bytes and put into a fresh simulator continues bit
/// for bit.
#[test]
fn state_round_trips_through_bytes_bit_for_bit() {
    let mut a = at_speed(4500.0);
    for _ in 0..100 {
        a.step(1e-3, 4500.0 * RPM).unwrap();
    }
    let bytes = a.state().to_bytes();
    let mut b = at_speed(0.0);
    b.set_state(State::from_bytes(&bytes).unwrap());
    for k in 0..200 {
        let w = (4500.0 + k as f64) * RPM;
        a.step(1e-3, w).unwrap();
        b.step(1e-3, w).unwrap();
        assert_eq!(a.state().to_bytes(), b.state().to_bytes(), "diverged after {k} steps");
    }
    assert!(State::from_bytes(&bytes[1..]).is_err());
    let mut bad = bytes;
    bad[0] ^= 1;
    assert!(State::from_bytes(&bad).is_err());
    let mut nan = bytes;
    nan[8..16].copy_from_slice(&f64::NAN.to_le_bytes());
    assert!(State::from_bytes(&nan).is_err());
}

/// Bad values are refused with an error that names the parameter.
#[test]
fn bad_parameters_are_refused_by_name() {
    let cases: &[(&str, f64)] = &[
        ("bearing.clearance", 0.0),
        ("bearing.clearance", -1e-3),
        ("bearing.viscosity", -0.01),
        ("pedestal.mass", -1.0),
        ("unbalance", -1e-6),
        ("rub.stiffness", f64::NAN),
        ("solver.time_step", 0.0),
        ("solver.time_step", -1e-5),
        ("solver.time_step", f64::INFINITY),
        ("gravity", f64::NAN),
        ("rayleigh.xi1", 1.5),
        // Checked although the default automatic casing does not use it.
        ("rub.casing_x", f64::NAN),
    ];
    for &(name, value) in cases {
        let mut p = Parameters::default();
        assert!(p.set_real(name, value), "{name} is a parameter");
        let err = Simulator::new(p).err().unwrap_or_else(|| panic!("{name} = {value} accepted"));
        let text = err.to_string();
        assert!(text.contains(name), "error for {name} does not name it: {text}");
    }
    // Every real parameter's default passes its own requirement, and the
    // table names are unique.
    let p = Parameters::default();
    p.validate().unwrap();
    for (i, a) in REAL_PARAMETERS.iter().enumerate() {
        assert!(REAL_PARAMETERS[i + 1..].iter().all(|b| b.name != a.name));
        assert!(BOOLEAN_PARAMETERS.iter().all(|b| b.name != a.name));
    }
    assert!(!Parameters::default().set_real("no.such", 1.0));
    let mut fixed = Parameters::default();
    fixed.rub.casing_auto = false;
    fixed.rub.casing_centre = [1e-5, -4e-4];
    assert_eq!(Simulator::new(fixed).unwrap().casing_centre(), [1e-5, -4e-4]);
}

/// Bad step arguments are refused and leave the state as it was.
#[test]
fn bad_steps_are_refused_without_touching_the_state() {
    let mut sim = at_speed(3000.0);
    let before = sim.state();
    for (dt, w) in
        [(0.0, 100.0), (-1e-3, 100.0), (f64::NAN, 100.0), (1e-3, f64::NAN), (1e-3, f64::INFINITY), (1e300, 1.0)]
    {
        assert!(sim.step(dt, w).is_err(), "step({dt}, {w}) accepted");
        assert_eq!(sim.state(), before);
    }
}

/// Sub-stepping: one interval of 10 h gives the same state as ten steps of h
/// at constant speed (the split is into equal steps, none longer than h).
#[test]
fn an_interval_is_split_into_equal_internal_steps() {
    let mut a = at_speed(3000.0);
    let mut b = a.clone();
    let h = a.parameters().solver.time_step;
    a.step(10.0 * h, 3000.0 * RPM).unwrap();
    for _ in 0..10 {
        b.step(h, 3000.0 * RPM).unwrap();
    }
    let (ua, ub) = (a.state().kinematics.displacement, b.state().kinematics.displacement);
    assert!((ua - ub).amax() <= 1e-12 * ua.amax(), "{:e}", (ua - ub).amax());
}

/// `Outputs::values` lists each field under its output name.
#[test]
fn output_values_follow_their_names() {
    let o = rotorbed_core::Outputs {
        disc1_x: 1.0,
        disc1_y: 2.0,
        disc2_x: 3.0,
        disc2_y: 4.0,
        journal_left_x: 5.0,
        journal_left_y: 6.0,
        journal_right_x: 7.0,
        journal_right_y: 8.0,
        pedestal_x: 9.0,
        pedestal_y: 10.0,
        rub_normal_force: 11.0,
        rub_contact: true,
        rotor_angle: 13.0,
        drive_torque: 14.0,
    };
    let v = o.values();
    let at = |name: &str| v[rotorbed_core::Outputs::NAMES.iter().position(|n| *n == name).unwrap()];
    assert_eq!((at("disc1.x"), at("disc2.y"), at("journal_right.x"), at("pedestal.y")), (1.0, 4.0, 7.0, 10.0));
    assert_eq!((at("rub.normal_force"), at("rub.contact"), at("rotor_angle")), (11.0, 1.0, 13.0));
    assert_eq!(at("drive.torque"), 14.0);
    let unit = |name: &str| {
        rotorbed_core::Outputs::UNITS[rotorbed_core::Outputs::NAMES.iter().position(|n| *n == name).unwrap()]
    };
    assert_eq!((unit("rub.normal_force"), unit("drive.torque")), ("N", "N.m"));
}

/// The simulator keeps the shaft as one plane's matrices; assembled again
/// for all coordinates (the reference stepper and linear analyses use
/// them) they are the committed reduction's tables entry for entry, with
/// the pedestal from the parameters and the Rayleigh damping of the shaft.
#[test]
fn assembled_matrices_are_the_committed_reduction() {
    use rotorbed_core::reduced::{matrices, model_index, rayleigh_coefficients, N_SHAFT, PEDESTAL};
    let p = Parameters::default();
    let d = Simulator::new(p).unwrap().dynamics();
    let [w1, w2] = matrices::RAYLEIGH_OMEGA;
    let (alpha, beta) = rayleigh_coefficients(p.rayleigh_xi1, p.rayleigh_xi2, w1, w2);
    for i in 0..N_SHAFT {
        for j in 0..N_SHAFT {
            let (r, c) = (model_index(i), model_index(j));
            let (m, k) = (matrices::SHAFT_MASS[i][j], matrices::SHAFT_STIFFNESS[i][j]);
            assert_eq!(d.mass[(r, c)], m, "M at {i},{j}");
            assert_eq!(d.stiffness[(r, c)], k, "K at {i},{j}");
            assert_eq!(d.gyroscopic[(r, c)], matrices::SHAFT_GYROSCOPIC[i][j], "G at {i},{j}");
            assert!((d.damping[(r, c)] - (alpha * m + beta * k)).abs() <= 1e-12 * (alpha * m + beta * k).abs());
        }
    }
    let (px, py) = (PEDESTAL, PEDESTAL + 1);
    for (r, c) in [(px, px), (py, py)] {
        assert_eq!(d.mass[(r, c)], p.pedestal.mass);
        assert_eq!(d.damping[(r, c)], p.pedestal.damping);
    }
    assert_eq!(d.stiffness[(px, px)], p.looseness.foundation_stiffness);
    assert_eq!(d.stiffness[(py, py)], 0.0, "the vertical support is the looseness law");
    let pedestal_row =
        |m: &nalgebra::SMatrix<f64, 26, 26>, r: usize| (0..26).filter(|&c| c != r).all(|c| m[(r, c)] == 0.0);
    assert!([px, py].iter().all(|&r| pedestal_row(&d.mass, r) && pedestal_row(&d.stiffness, r)));
}

/// A simulator built in place (`new_in`) or rebuilt in place (`rebuild`) is
/// the one `new` builds, and steps the same bits; a refused parameter
/// leaves the slot empty and a rebuilt simulator as it was.
#[test]
fn simulators_built_in_place_are_the_ones_new_builds() {
    let p = Parameters { initial_speed: 3000.0 * RPM, ..Parameters::default() };
    let mut reference = Simulator::new(p).unwrap();
    let mut slot = None;
    let in_place = Simulator::new_in(&mut slot, p).unwrap();
    let mut rebuilt = at_speed(8000.0);
    rebuilt.rebuild(p).unwrap();
    for _ in 0..50 {
        for sim in [&mut reference, &mut *in_place, &mut rebuilt] {
            sim.step(1e-3, 3100.0 * RPM).unwrap();
        }
        let bytes = reference.state().to_bytes();
        assert_eq!(in_place.state().to_bytes(), bytes);
        assert_eq!(rebuilt.state().to_bytes(), bytes);
    }
    let mut bad = p;
    bad.bearing.clearance = -1.0;
    let mut slot = None;
    assert!(Simulator::new_in(&mut slot, bad).is_err() && slot.is_none());
    let before = rebuilt.state();
    assert!(rebuilt.rebuild(bad).is_err());
    assert_eq!(rebuilt.state(), before);
    assert_eq!(rebuilt.parameters(), &p);
}
