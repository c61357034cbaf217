//! Random parameter sets and speed programs.
//!
//! Every real parameter is drawn by what its declared requirement allows
//! (`params::REAL_PARAMETERS`), each set in one of four modes:
//!
//! * **typical** (50 %): every value log-uniform within two decades of its
//!   default (signed for `Finite` ones, zero sometimes where allowed, the
//!   rigid or the compliant casing, γ ∈ [1/2, 1], β ∈ [γ/2, 1]);
//! * **wide** (25 %): each value with probability 0.3 log-uniform across
//!   twelve decades either side of its default, else typical;
//! * **edge** (10 %): one value at an edge of `f64` its requirement allows
//!   (5e-324, 2.2e-308, 1e-300, 1e300, `f64::MAX`, ∞ where allowed);
//! * **invalid** (15 %): one value outside its requirement (0, negative,
//!   NaN, ±∞, a damping ratio ≥ 1, γ < 1/2, β < γ/2), the rest typical.
//!
//! Booleans are random. A set that builds runs a random speed program
//! within −20000 … 20000 rpm: ramps of any rate, reversals, holds, and
//! holds at 0, in communication steps from a third of the internal step to
//! 50 of them, until a budget of internal steps is spent.
//!
//! Checked: an invalid set fails to build with `BuildError::Parameter`
//! naming exactly the parameter made invalid; a valid set builds, or fails
//! with another `BuildError` (counted, reported: those name no parameter);
//! every step of a built simulator ends with finite outputs and state, the
//! requested speed and time, or returns an error with the state unchanged.

use rand::rngs::StdRng;
use rand::RngExt;
use rotorbed_core::params::{Requirement, BOOLEAN_PARAMETERS, REAL_PARAMETERS, RIGID_CASING_TOLERANCE, RPM};
use rotorbed_core::simulator::BuildError;
use rotorbed_core::{Parameters, Simulator};
use std::collections::BTreeMap;
use std::f64::consts::TAU;
use std::time::Duration;

use crate::cases::{guarded, log_uniform, rng, signed_log_uniform, Findings};
use crate::state_bytes::kind;
use crate::watchdog::Watchdog;

/// Internal steps a parameter set's speed program may use.
pub const STEP_BUDGET: u64 = 1500;
/// Top speed of the programs, rad/s (20000 rpm).
pub const TOP_SPEED: f64 = 20000.0 * RPM;

/// The outcome of a run.
#[derive(Debug, Default)]
pub struct Report {
    /// Parameter sets tried, by mode.
    pub sets: BTreeMap<&'static str, u64>,
    /// Sets that built.
    pub built: u64,
    /// Invalid sets refused with the right parameter named.
    pub refused_named: u64,
    /// Valid sets refused with an error that names no parameter, by kind.
    pub refused_unnamed: BTreeMap<String, u64>,
    /// Steps (calls of `step`) made, and internal steps they took.
    pub steps: u64,
    /// Internal steps of the successful calls.
    pub internal_steps: u64,
    /// Step errors by kind.
    pub step_errors: BTreeMap<String, u64>,
    /// An invalid value accepted, a valid one refused, or the wrong name.
    pub validation: Findings,
    /// Panics.
    pub panics: Findings,
    /// An `Ok` step with a NaN or infinite value, a wrong time or speed.
    pub bad_step: Findings,
    /// A failed step that changed the state.
    pub state_changed_on_error: Findings,
    /// Examples of valid sets refused without a parameter named.
    pub unnamed_examples: Findings,
}

impl Report {
    /// Whether nothing went wrong (refusals without a name are reported, not failures).
    pub fn clean(&self) -> bool {
        self.validation.count + self.panics.count + self.bad_step.count + self.state_changed_on_error.count == 0
    }

    /// Prints the report.
    pub fn print(&self) {
        let total: u64 = self.sets.values().sum();
        println!("parameter space: {total} sets {:?}, {} built", self.sets, self.built);
        println!("  invalid sets refused naming the parameter: {}", self.refused_named);
        println!("  valid sets refused naming no parameter: {:?}", self.refused_unnamed);
        println!(
            "  steps: {} calls, {} internal steps; errors {:?}",
            self.steps, self.internal_steps, self.step_errors
        );
        self.validation.print("validation findings");
        self.panics.print("panics");
        self.bad_step.print("Ok steps with NaN/inf, wrong time or speed");
        self.state_changed_on_error.print("state changed by a failed step");
        self.unnamed_examples.print("examples of sets refused without a parameter named");
    }
}

/// The scale of a parameter whose default is 0, by unit.
fn scale(default: f64, unit: &str) -> f64 {
    if default != 0.0 {
        default.abs()
    } else {
        match unit {
            "m" => 1e-4,
            "rad/s" => TOP_SPEED,
            _ => 1.0,
        }
    }
}

/// A valid value, within `decades` of the default's scale.
fn valid(r: &mut StdRng, req: Requirement, default: f64, unit: &str, decades: f64) -> f64 {
    let s = scale(default, unit);
    let k = 10f64.powf(decades);
    match req {
        Requirement::Positive => log_uniform(r, s / k, s * k),
        Requirement::NonNegative => {
            if r.random_bool(0.1) {
                0.0
            } else {
                log_uniform(r, s / k, s * k)
            }
        }
        Requirement::PositiveOrInfinite => {
            if r.random_bool(0.5) {
                f64::INFINITY
            } else {
                log_uniform(r, RIGID_CASING_TOLERANCE / k, RIGID_CASING_TOLERANCE * k)
            }
        }
        Requirement::Finite => {
            if r.random_bool(0.1) {
                0.0
            } else {
                signed_log_uniform(r, s / k, s)
            }
        }
        Requirement::DampingRatio => {
            if decades > 2.0 {
                r.random_range(0.0..1.0)
            } else {
                r.random_range(0.0..0.5)
            }
        }
    }
}

/// A valid value at an edge of `f64`.
fn edge(r: &mut StdRng, req: Requirement) -> f64 {
    let positive = [5e-324, f64::MIN_POSITIVE, 1e-300, 1e300, f64::MAX];
    let pick = |r: &mut StdRng, v: &[f64]| v[r.random_range(0..v.len())];
    match req {
        Requirement::Positive => pick(r, &positive),
        Requirement::NonNegative => pick(r, &[0.0, 5e-324, 1e-300, 1e300, f64::MAX]),
        Requirement::PositiveOrInfinite => pick(r, &[5e-324, 1e-300, 1e300, f64::MAX, f64::INFINITY]),
        Requirement::Finite => pick(r, &[0.0, -0.0, 1e300, -1e300, f64::MAX, f64::MIN, 5e-324]),
        Requirement::DampingRatio => pick(r, &[0.0, 1.0 - f64::EPSILON / 2.0, 5e-324]),
    }
}

/// A value the requirement refuses.
fn invalid(r: &mut StdRng, req: Requirement, default: f64) -> f64 {
    let pick = |r: &mut StdRng, v: &[f64]| v[r.random_range(0..v.len())];
    let d = default.abs().max(1.0);
    match req {
        Requirement::Positive => pick(r, &[0.0, -0.0, -d, f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -5e-324]),
        Requirement::NonNegative => pick(r, &[-d, -5e-324, f64::NAN, f64::INFINITY, f64::NEG_INFINITY]),
        Requirement::PositiveOrInfinite => pick(r, &[0.0, -1.0, f64::NAN, f64::NEG_INFINITY]),
        Requirement::Finite => pick(r, &[f64::NAN, f64::INFINITY, f64::NEG_INFINITY]),
        Requirement::DampingRatio => pick(r, &[1.0, 1.5, -0.01, f64::NAN, f64::INFINITY]),
    }
}

const BETA: &str = "solver.newmark_beta";
const GAMMA: &str = "solver.newmark_gamma";

/// A parameter set, its mode, and the parameter made invalid (if any).
pub fn draw(r: &mut StdRng) -> (Parameters, &'static str, Option<&'static str>) {
    let defaults = Parameters::default();
    let mode = match r.random_range(0..100) {
        0..50 => "typical",
        50..75 => "wide",
        75..85 => "edge",
        _ => "invalid",
    };
    let mut p = defaults;
    for b in BOOLEAN_PARAMETERS.iter() {
        (b.set)(&mut p, r.random_bool(0.5));
    }
    for param in REAL_PARAMETERS.iter() {
        let d = (param.get)(&defaults);
        let decades = if mode == "wide" && r.random_bool(0.3) { 12.0 } else { 2.0 };
        let v = match param.name {
            GAMMA => r.random_range(0.5..=1.0),
            BETA => 0.0, // drawn below, with γ
            "solver.time_step" => log_uniform(r, 1e-6, 1e-3),
            _ => valid(r, param.requirement, d, param.unit, decades),
        };
        (param.set)(&mut p, v);
    }
    p.solver.beta = r.random_range(0.5 * p.solver.gamma..=1.0);
    let pick = |r: &mut StdRng| &REAL_PARAMETERS[r.random_range(0..REAL_PARAMETERS.len())];
    let bad = match mode {
        "edge" => {
            let param = pick(r);
            if ![BETA, GAMMA].contains(&param.name) {
                (param.set)(&mut p, edge(r, param.requirement));
            }
            None
        }
        "invalid" => {
            let param = pick(r);
            match param.name {
                GAMMA => p.solver.gamma = r.random_range(0.0..0.5),
                BETA => p.solver.beta = r.random_range(0.0..0.5 * p.solver.gamma),
                _ => (param.set)(&mut p, invalid(r, param.requirement, (param.get)(&defaults))),
            }
            Some(param.name)
        }
        _ => None,
    };
    (p, mode, bad)
}

/// A speed program: `(interval, speed at its end)` calls from `start`.
pub fn program(r: &mut StdRng, start: f64, time_step: f64) -> Vec<(f64, f64)> {
    let mut calls = Vec::new();
    let (mut speed, mut budget) = (start, STEP_BUDGET as f64);
    while budget > 0.0 && calls.len() < 400 {
        let (target, duration) = match r.random_range(0..4) {
            0 => (r.random_range(-TOP_SPEED..=TOP_SPEED), log_uniform(r, 1e-3, 0.5)),
            1 => (-speed, log_uniform(r, 1e-3, 0.3)),
            2 => (speed, log_uniform(r, 1e-3, 0.2)),
            _ => (0.0, log_uniform(r, 1e-3, 0.2)),
        };
        let h = time_step * log_uniform(r, 1.0 / 3.0, 50.0);
        let n = ((duration / h).ceil() as u64).clamp(1, 1000);
        let zero_hold = target == 0.0 && r.random_bool(0.5);
        for k in 1..=n {
            if budget <= 0.0 {
                break;
            }
            calls.push((h, speed + (target - speed) * (k as f64 / n as f64)));
            budget -= (h / time_step).ceil();
        }
        speed = target;
        if zero_hold {
            for _ in 0..r.random_range(1..20) {
                calls.push((h, 0.0));
                budget -= (h / time_step).ceil();
            }
        }
    }
    calls
}

fn finite_state(sim: &Simulator) -> bool {
    let s = sim.state();
    let k = &s.kinematics;
    sim.outputs().values().iter().all(|v| v.is_finite())
        && k.displacement.iter().chain(k.velocity.iter()).chain(k.acceleration.iter()).all(|v| v.is_finite())
        && [s.rotor_angle, s.speed, s.time, s.multiplier, s.contact_force, s.drive_torque].iter().all(|v| v.is_finite())
}

/// Runs one set's program; returns after 5 failed calls in a row.
fn run_program(report: &mut Report, case: u64, sim: &mut Simulator, calls: &[(f64, f64)]) -> Result<(), String> {
    let mut failures = 0;
    for (i, &(h, speed)) in calls.iter().enumerate() {
        let before = sim.state();
        report.steps += 1;
        match sim.step(h, speed) {
            Ok(()) => {
                failures = 0;
                report.internal_steps += sim.last_step_stats().steps as u64;
                let s = sim.state();
                let time_ok = (s.time - (before.time + h)).abs() <= 1e-9 * s.time.abs().max(h);
                let angle_ok = (0.0..TAU).contains(&s.rotor_angle);
                if !(finite_state(sim) && time_ok && angle_ok && s.speed == speed) {
                    report.bad_step.add(
                        case,
                        format!(
                            "call {i} ({h} s to {speed} rad/s): time {} speed {} outputs {:?}",
                            s.time,
                            s.speed,
                            sim.outputs()
                        ),
                    );
                }
            }
            Err(e) => {
                *report.step_errors.entry(kind(&e)).or_default() += 1;
                if before.to_bytes() != sim.state().to_bytes() {
                    report.state_changed_on_error.add(case, format!("call {i}: {e}"));
                }
                failures += 1;
                if failures >= 5 {
                    break;
                }
            }
        }
    }
    Ok(())
}

/// Runs `sets` parameter sets from `seed`.
pub fn run(seed: u64, sets: u64) -> Report {
    let dog = Watchdog::start("parameter space", seed, Duration::from_secs(120));
    let mut report = Report::default();
    for case in 0..sets {
        dog.case(case);
        let mut r = rng(seed, case);
        let (p, mode, bad) = draw(&mut r);
        *report.sets.entry(mode).or_default() += 1;
        let built = match guarded(|| Simulator::new(p)) {
            Err(panic) => {
                report.panics.add(case, format!("Simulator::new({p:?}): {panic}"));
                continue;
            }
            Ok(b) => b,
        };
        let mut sim = match (built, bad) {
            (Err(BuildError::Parameter(e)), Some(name)) if e.name == name => {
                report.refused_named += 1;
                continue;
            }
            (Err(e), Some(name)) => {
                report.validation.add(case, format!("`{name}` made invalid, but the build said: {e:?}"));
                continue;
            }
            (Ok(_), Some(name)) => {
                report.validation.add(case, format!("`{name}` made invalid, but the set built: {p:?}"));
                continue;
            }
            (Err(BuildError::Parameter(e)), None) => {
                report.validation.add(case, format!("a valid set refused: {e} ({mode}: {p:?})"));
                continue;
            }
            (Err(e), None) => {
                *report.refused_unnamed.entry(format!("{} ({mode})", kind(&e))).or_default() += 1;
                report.unnamed_examples.add(case, format!("{e} ({mode})"));
                continue;
            }
            (Ok(sim), None) => sim,
        };
        report.built += 1;
        let calls = program(&mut r, p.initial_speed, p.solver.time_step);
        if let Err(panic) = guarded(|| run_program(&mut report, case, &mut sim, &calls)) {
            report.panics.add(case, format!("stepping {p:?}: {panic}"));
        }
    }
    report
}
