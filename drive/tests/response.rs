//! The drive against closed-form responses of its linear equations, its
//! momentum balance, the voltage limit, and its interface's checks.

use rotorbed_drive::{Drive, Parameters, State, StepError};

/// Time of the set-point steps, s: the drive starts at rest in the steady
/// state of the set-point at t = 0, the step comes on a communication point.
const T_S: f64 = 0.01;

/// Steps `drive` over `[t, t_end]` in communication steps of `h` under a
/// constant `load`, calling `check(time, outputs)` after each.
fn run(drive: &mut Drive, t_end: f64, h: f64, load: f64, mut check: impl FnMut(f64, &rotorbed_drive::Outputs)) {
    while drive.state().time < t_end - 1e-12 {
        drive.step(h, load, 0.0).unwrap();
        check(drive.state().time, &drive.outputs());
    }
}

/// `L = 0` and the gains of `tune_by_cancellation(τ)`: a set-point step
/// from rest is followed exactly by the first-order lag
/// `ω = ω_f (1 − e^{−(t − t_s)/τ})`.
#[test]
fn setpoint_step_is_the_first_order_lag() {
    let tau = 0.02;
    let mut p = Parameters { inductance: 0.0, supply_voltage: f64::INFINITY, ..Parameters::default() };
    p.tune_by_cancellation(tau);
    let (t_s, w_f) = (0.0105, 300.0);
    p.setpoint_initial = 0.0;
    p.setpoint_final = w_f;
    p.setpoint_start = t_s;
    p.setpoint_ramp_time = 0.0;
    let mut drive = Drive::new(p).unwrap();
    assert_eq!(drive.state().speed, 0.0);
    let mut worst = 0.0f64;
    run(&mut drive, 0.2, 1e-3, 0.0, |t, o| {
        let expected = if t <= t_s { 0.0 } else { w_f * (1.0 - (-(t - t_s) / tau).exp()) };
        worst = worst.max((o.speed - expected).abs());
    });
    assert!(worst < 1e-9 * w_f, "worst deviation from the first-order lag {worst} rad/s");
}

/// With the same loop at its set-point, a load step `T_L` makes the speed
/// dip by `−(T_L/J)(e^{−b't/J} − e^{−t/τ})/(1/τ − b'/J)`, `b' = b + k²/R`, and
/// the integral action brings it back to the set-point.
#[test]
fn load_step_is_rejected_as_the_closed_form_says() {
    let tau = 0.02;
    let mut p = Parameters { inductance: 0.0, supply_voltage: f64::INFINITY, ..Parameters::default() };
    p.tune_by_cancellation(tau);
    let w_f = 500.0;
    p.setpoint_initial = w_f;
    p.setpoint_final = w_f;
    let mut drive = Drive::new(p).unwrap();
    let load = 0.2;
    let b_eff = p.friction + p.motor_constant * p.motor_constant / p.resistance;
    let (a, c) = (1.0 / tau, b_eff / p.inertia);
    let mut worst = 0.0f64;
    let mut dip = 0.0f64;
    run(&mut drive, 3.0, 2e-3, load, |t, o| {
        let expected = w_f - (load / p.inertia) * ((-c * t).exp() - (-a * t).exp()) / (a - c);
        worst = worst.max((o.speed - expected).abs());
        dip = dip.max(w_f - o.speed);
    });
    assert!(worst < 1e-9 * w_f, "worst deviation {worst} rad/s");
    // Dip of about T_L τ/J = 2.7 rad/s, then back (the lag of b'/J = 0.54 /s).
    assert!(dip > 2.0 && dip < 3.0, "{dip}");
}

/// `L > 0`, proportional control only, no friction: the loop is the
/// second-order system `J L s² + J R s + k(k + K_p)` with final value
/// `K_p/(k + K_p)` of the set-point, underdamped for these values:
/// `ω = ω_∞ [1 − e^{−ζω_n t}(cos ω_d t + ζ/√(1 − ζ²) sin ω_d t)]`.
#[test]
fn proportional_loop_with_inductance_is_the_second_order_response() {
    let p = Parameters {
        inductance: 0.02,
        friction: 0.0,
        kp: 1.0,
        ki: 0.0,
        supply_voltage: f64::INFINITY,
        setpoint_initial: 0.0,
        setpoint_final: 200.0,
        setpoint_start: T_S,
        setpoint_ramp_time: 0.0,
        ..Parameters::default()
    };
    let mut drive = Drive::new(p).unwrap();
    let (j, l, r, k, kp) = (p.inertia, p.inductance, p.resistance, p.motor_constant, p.kp);
    let wn = (k * (k + kp) / (j * l)).sqrt();
    let zeta = r / l / (2.0 * wn);
    assert!(zeta < 0.9 && zeta > 0.2, "ζ = {zeta}");
    let wd = wn * (1.0 - zeta * zeta).sqrt();
    let w_inf = kp / (k + kp) * p.setpoint_final;
    let mut worst = 0.0f64;
    let mut peak = 0.0f64;
    run(&mut drive, 0.5, 1e-3, 0.0, |t, o| {
        let t = (t - T_S).max(0.0);
        let decay = (-zeta * wn * t).exp();
        let expected = w_inf * (1.0 - decay * ((wd * t).cos() + zeta / (1.0 - zeta * zeta).sqrt() * (wd * t).sin()));
        worst = worst.max((o.speed - expected).abs());
        peak = peak.max(o.speed);
    });
    assert!(worst < 1e-9 * w_inf, "worst deviation {worst} rad/s");
    assert!(peak > 1.1 * w_inf, "an underdamped loop overshoots: {peak} vs {w_inf}");
}

/// While the controller asks for more than the supply, the motor runs on
/// the supply voltage: with `L = 0`, `ω = ω_V (1 − e^{−t/τ_m})`,
/// `ω_V = k V/(R b')`, `τ_m = J/b'`. The integrator does not wind up
/// meanwhile, so the speed then creeps up to the set-point without overshoot.
#[test]
fn voltage_limit_and_anti_windup() {
    let v_max = 10.0;
    let mut p = Parameters { inductance: 0.0, supply_voltage: v_max, ..Parameters::default() };
    p.setpoint_initial = 0.0;
    p.setpoint_final = 300.0;
    p.setpoint_start = T_S;
    p.setpoint_ramp_time = 0.0;
    let mut drive = Drive::new(p).unwrap();
    let b_eff = p.friction + p.motor_constant * p.motor_constant / p.resistance;
    let w_v = p.motor_constant * v_max / (p.resistance * b_eff);
    let tau_m = p.inertia / b_eff;
    let mut worst = 0.0f64;
    let (mut limited_steps, mut peak) = (0, 0.0f64);
    run(&mut drive, 4.0, 1e-3, 0.0, |t, o| {
        assert!(o.voltage.abs() <= v_max);
        if o.voltage_limited && o.speed < 250.0 {
            limited_steps += 1;
            let expected = w_v * (1.0 - (-(t - T_S) / tau_m).exp());
            worst = worst.max((o.speed - expected).abs());
            assert_eq!(o.voltage, v_max);
        }
        peak = peak.max(o.speed);
    });
    assert!(limited_steps > 100, "{limited_steps}");
    assert!(worst < 1e-9 * w_v, "worst deviation while limited {worst} rad/s");
    // A wound-up integrator (z ≈ ∫ e over the saturated run-up, ~100 rad,
    // i.e. K_i z ~ 100 V) would overshoot by tens of rad/s.
    // Out of the limit the integrator still holds less than the ~6 V the
    // set-point needs; that part decays with the cancelled plant pole, τ_m =
    // 1.85 s, from below: no overshoot at all.
    assert!(peak <= 300.0 && peak == drive.state().speed, "peak {peak}");
    assert!((drive.state().speed - 300.0).abs() < 1.5, "{}", drive.state().speed);
}

/// RK4 keeps the shaft's linear momentum balance exactly: over every step,
/// `J Δω = h T̄_m − ∫ T_L dt − b Δθ`, with `T̄_m` the output `torque_mean`,
/// through the voltage limit, a set-point ramp with its kinks inside steps,
/// a time-varying load and uneven steps.
#[test]
fn momentum_balance_holds_to_rounding() {
    let p = Parameters {
        supply_voltage: 24.0,
        setpoint_initial: 50.0,
        setpoint_final: 900.0,
        setpoint_start: 0.0123,
        setpoint_ramp_time: 0.2071,
        ..Parameters::default()
    };
    let mut drive = Drive::new(p).unwrap();
    let mut limited = false;
    let mut worst = 0.0f64;
    for n in 0..600 {
        let h = [1e-3, 2.5e-4, 3.3e-3][n % 3];
        let (load, rate) = (0.05 + 0.02 * (n as f64 * 0.1).sin(), 3.0 * (n as f64 * 0.37).cos());
        let before = drive.state();
        drive.step(h, load, rate).unwrap();
        let after = drive.state();
        let o = drive.outputs();
        limited |= o.voltage_limited;
        let lhs = p.inertia * (after.speed - before.speed);
        let rhs = h * o.torque_mean - (load * h + 0.5 * rate * h * h) - p.friction * (after.angle - before.angle);
        // Scale: the momenta whose difference is taken.
        let scale = p.inertia * (before.speed.abs() + after.speed.abs()) + (h * o.torque_mean).abs();
        worst = worst.max((lhs - rhs).abs() / scale);
    }
    assert!(limited, "the run should meet the voltage limit");
    assert!(worst < 1e-14, "worst relative momentum residual {worst:e}");
}

#[test]
fn state_round_trips_and_continues_bit_for_bit() {
    let mut a = Drive::new(Parameters::default()).unwrap();
    for _ in 0..50 {
        a.step(1e-3, 0.1, 0.0).unwrap();
    }
    let bytes = a.state().to_bytes();
    let mut b = Drive::new(Parameters::default()).unwrap();
    b.set_state(State::from_bytes(&bytes).unwrap());
    for _ in 0..50 {
        a.step(1e-3, 0.12, 1.0).unwrap();
        b.step(1e-3, 0.12, 1.0).unwrap();
    }
    assert_eq!(a.state(), b.state());
    assert_eq!(a.outputs(), b.outputs());
    assert!(State::from_bytes(&bytes[1..]).is_none());
    let mut bad = bytes;
    bad[0] ^= 1;
    assert!(State::from_bytes(&bad).is_none());
    let mut nan = bytes;
    nan[16..24].copy_from_slice(&f64::NAN.to_le_bytes());
    assert!(State::from_bytes(&nan).is_none());
}

#[test]
fn bad_parameters_and_steps_are_refused_by_name() {
    for (name, value) in [
        ("motor.inertia", 0.0),
        ("motor.resistance", -1.0),
        ("motor.inductance", f64::NAN),
        ("supply.voltage", 0.0),
        ("setpoint.ramp_time", -1.0),
        ("solver.time_step", f64::INFINITY),
    ] {
        let mut p = Parameters::default();
        assert!(p.set_real(name, value));
        let e = Drive::new(p).unwrap_err();
        assert_eq!(e.name, name);
        assert!(e.to_string().contains(name));
    }
    let mut p = Parameters::default();
    assert!(!p.set_real("motor.colour", 1.0));
    assert!(p.set_real("supply.voltage", f64::INFINITY));
    assert!(Drive::new(p).is_ok());
    let mut d = Drive::new(Parameters::default()).unwrap();
    let s = d.state();
    assert_eq!(d.step(0.0, 0.0, 0.0), Err(StepError::InvalidInterval(0.0)));
    assert_eq!(d.step(1e-3, f64::NAN, 0.0).unwrap_err().to_string(), "load torque or its rate NaN is not finite");
    assert!(matches!(d.step(1e-3, 0.0, f64::INFINITY), Err(StepError::InvalidLoad(_))));
    assert!(matches!(d.step(1e300, 0.0, 0.0), Err(StepError::IntervalTooLong(_))));
    assert_eq!(d.state(), s);
}
