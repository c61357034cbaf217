//! `State::from_bytes` on random and mutated blobs.
//!
//! The blobs start from real states (runs with both faults, compliant and
//! rigid casing, at rest, in the run-up and at speed) and are mutated: bits
//! flipped, doubles overwritten with NaN, ±∞, ±1e300, subnormals or random
//! bits, truncated or extended, resized as if from a model with more or
//! fewer coordinates (by whole doubles and by the 24 bytes of one more
//! coordinate's displacement, velocity and acceleration), the header
//! altered, or replaced by random bytes. Only the public API is used, and
//! nothing of the byte layout but its 8-byte header (the doc of
//! `State::to_bytes`), so the fuzzer follows the format as it changes.
//!
//! Checked for every blob: `from_bytes` does not panic; a state it accepts,
//! set into a simulator with the parameters of the run it came from,
//! steps (two steps of 1 ms) to finite outputs and a finite state, or the
//! step returns an error (and then the state is unchanged).

use rand::rngs::StdRng;
use rand::RngExt;
use rotorbed_core::params::{RIGID_CASING_TOLERANCE, RPM};
use rotorbed_core::{Parameters, Simulator, State};
use std::collections::BTreeMap;
use std::time::Duration;

use crate::cases::{any_double, guarded, rng, special, Findings};
use crate::watchdog::Watchdog;

/// The outcome of a run.
#[derive(Debug, Default)]
pub struct Report {
    /// Blobs tried.
    pub blobs: u64,
    /// Blobs `from_bytes` accepted.
    pub accepted: u64,
    /// Refusals by their message's kind.
    pub refused: BTreeMap<String, u64>,
    /// Steps of accepted states that ended finite.
    pub steps_ok: u64,
    /// Steps of accepted states that returned an error, by kind.
    pub step_errors: BTreeMap<String, u64>,
    /// Panics (in `from_bytes`, `set_state`, `step` or `outputs`).
    pub panics: Findings,
    /// A step that returned `Ok` with a NaN or infinite output or state.
    pub non_finite: Findings,
    /// A failed step that changed the state.
    pub state_changed_on_error: Findings,
    /// Accepted bytes that do not serialize back to themselves, or an
    /// unchanged valid blob refused.
    pub round_trip: Findings,
}

impl Report {
    /// Whether nothing went wrong.
    pub fn clean(&self) -> bool {
        self.panics.count + self.non_finite.count + self.state_changed_on_error.count + self.round_trip.count == 0
    }

    /// Prints the report.
    pub fn print(&self) {
        println!("state bytes: {} blobs, {} accepted", self.blobs, self.accepted);
        println!("  refused: {:?}", self.refused);
        println!("  steps of accepted states: {} finite, errors {:?}", self.steps_ok, self.step_errors);
        self.panics.print("panics");
        self.non_finite.print("NaN or infinite after an Ok step");
        self.state_changed_on_error.print("state changed by a failed step");
        self.round_trip.print("accepted bytes that are not the state's bytes, valid bytes refused");
    }
}

/// A source of real states: a simulator and states taken along its run.
struct Source {
    sim: Simulator,
    states: Vec<State>,
}

fn sources() -> Vec<Source> {
    let cases: [(f64, f64, f64); 4] = [
        (0.0, f64::INFINITY, 3000.0),
        (3000.0, f64::INFINITY, 3000.0),
        (10000.0, f64::INFINITY, 10000.0),
        (8000.0, RIGID_CASING_TOLERANCE, 8000.0),
    ];
    cases
        .iter()
        .map(|&(start, tolerance, target)| {
            let mut p = Parameters::default();
            p.initial_speed = start * RPM;
            p.rub.tolerance = tolerance;
            let mut sim = Simulator::new(p).expect("default parameters build");
            let mut states = vec![sim.state()];
            for k in 1..=200 {
                sim.step(1e-3, (start + (target - start) * (k as f64 / 200.0).min(1.0)) * RPM)
                    .expect("the reference runs step");
                if k % 10 == 0 {
                    states.push(sim.state());
                }
            }
            Source { sim, states }
        })
        .collect()
}

/// Overwrites the double at `slot` (after the 8-byte header) if it exists.
fn put_double(b: &mut [u8], slot: usize, v: f64) {
    let at = 8 + 8 * slot;
    if at + 8 <= b.len() {
        b[at..at + 8].copy_from_slice(&v.to_le_bytes());
    }
}

/// A blob made from `valid`, and what was done to it.
fn mutate(r: &mut StdRng, valid: &[u8]) -> (Vec<u8>, String) {
    let mut b = valid.to_vec();
    let doubles = (b.len() - 8) / 8;
    let what = match r.random_range(0..100) {
        0..5 => "unchanged".to_string(),
        5..35 => {
            let n = r.random_range(1..=8);
            for _ in 0..n {
                let i = r.random_range(0..b.len() * 8);
                b[i / 8] ^= 1 << (i % 8);
            }
            format!("{n} bits flipped")
        }
        35..60 => {
            let n = r.random_range(1..=3);
            let mut slots = Vec::new();
            for _ in 0..n {
                let slot = r.random_range(0..doubles);
                let v = if r.random_bool(0.5) { special(r) } else { any_double(r) };
                put_double(&mut b, slot, v);
                slots.push(format!("#{slot} = {v:e}"));
            }
            format!("doubles {}", slots.join(", "))
        }
        60..70 => {
            let len = match r.random_range(0..3) {
                0 => r.random_range(0..b.len()),
                1 => b.len() + r.random_range(1..=64),
                _ => (b.len() as i64 + r.random_range(-16..=16i64)).max(0) as usize,
            };
            b.resize(len, r.random());
            format!("length {len}")
        }
        70..80 => {
            // Another model size: whole coordinates (3 doubles each) or single doubles more or fewer.
            let extra = r.random_range(-12..=12i64);
            let unit = if r.random_bool(0.5) { 24 } else { 8 };
            let len = (b.len() as i64 + extra * unit).max(8) as usize;
            b.resize(len, 0);
            if r.random_bool(0.5) {
                let m = u32::from_le_bytes(b[4..8].try_into().expect("4 bytes"));
                let m = (m as i64 + extra).max(0) as u32;
                b[4..8].copy_from_slice(&m.to_le_bytes());
            }
            format!("resized by {extra} x {unit} bytes")
        }
        80..85 => {
            let i = r.random_range(0..8);
            b[i] = r.random();
            format!("header byte {i} = {}", b[i])
        }
        85..95 => {
            for v in b[8..].iter_mut() {
                *v = r.random();
            }
            "random bytes after the header".to_string()
        }
        _ => {
            for slot in 0..doubles {
                put_double(&mut b, slot, crate::cases::signed_log_uniform(r, 1e-300, 1e300));
            }
            "random finite doubles after the header".to_string()
        }
    };
    (b, what)
}

fn finite_run(sim: &Simulator) -> bool {
    let s = sim.state();
    let k = &s.kinematics;
    sim.outputs().values().iter().all(|v| v.is_finite())
        && k.displacement.iter().chain(k.velocity.iter()).chain(k.acceleration.iter()).all(|v| v.is_finite())
        && [s.rotor_angle, s.speed, s.time, s.multiplier, s.contact_force, s.drive_torque].iter().all(|v| v.is_finite())
}

/// The kind of an error: the variant names in its `Debug` form, without
/// the numbers (`Solver { time: 0.1, cause: NewtonDiverged }` →
/// `Solver/NewtonDiverged`).
pub fn kind(error: &impl std::fmt::Debug) -> String {
    let debug = format!("{error:?}");
    let names: Vec<&str> = debug
        .split(|c: char| !c.is_alphanumeric() && c != '_')
        .filter(|t| t.starts_with(|c: char| c.is_ascii_uppercase()))
        .collect();
    names.join("/")
}

/// Tries one blob; `source` gives the simulator to step an accepted state in.
fn try_blob(report: &mut Report, case: u64, blob: &[u8], what: &str, source: &Source) {
    let label = what;
    let what = || format!("{what} ({} bytes)", blob.len());
    let parsed = match guarded(|| State::from_bytes(blob)) {
        Ok(p) => p,
        Err(panic) => return report.panics.add(case, format!("from_bytes on {}: {panic}", what())),
    };
    let state = match parsed {
        Ok(s) => s,
        Err(e) => {
            if label == "unchanged" {
                report.round_trip.add(case, format!("valid bytes refused: {e}"));
            }
            *report.refused.entry(kind(&e)).or_default() += 1;
            return;
        }
    };
    report.accepted += 1;
    if state.to_bytes()[..] != blob[..] {
        report.round_trip.add(case, format!("{}: accepted, but its state serializes to other bytes", what()));
    }
    let mut sim = source.sim.clone();
    let result = guarded(|| {
        sim.set_state(state);
        let speed = sim.state().speed;
        let mut out = Vec::new();
        for _ in 0..2 {
            let before = sim.state();
            let r = sim.step(1e-3, speed);
            out.push((r, before, sim.state(), finite_run(&sim)));
            if out.last().is_some_and(|o| o.0.is_err()) {
                break;
            }
        }
        out
    });
    match result {
        Err(panic) => report.panics.add(case, format!("stepping the state of {}: {panic}", what())),
        Ok(steps) => {
            for (r, before, after, finite) in steps {
                match r {
                    Ok(()) if finite => report.steps_ok += 1,
                    Ok(()) => report.non_finite.add(case, format!("{}: {:?}", what(), after)),
                    Err(e) => {
                        *report.step_errors.entry(kind(&e)).or_default() += 1;
                        if before.to_bytes() != after.to_bytes() {
                            report.state_changed_on_error.add(case, what());
                        }
                    }
                }
            }
        }
    }
}

/// Runs `blobs` blobs from `seed`.
pub fn run(seed: u64, blobs: u64) -> Report {
    let sources = sources();
    let dog = Watchdog::start("state bytes", seed, Duration::from_secs(60));
    let mut report = Report::default();
    for case in 0..blobs {
        dog.case(case);
        let mut r = rng(seed, case);
        let source = &sources[r.random_range(0..sources.len())];
        let valid = source.states[r.random_range(0..source.states.len())].to_bytes();
        let (blob, what) = mutate(&mut r, &valid);
        report.blobs += 1;
        try_blob(&mut report, case, &blob, &what, source);
    }
    report
}
