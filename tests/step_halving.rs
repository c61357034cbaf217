//! The default internal step against the accuracy contract: halving it
//! changes the ½X, 1X and 2X peaks of disc 2 by less than 0.5 % at every
//! validation speed, with the default compliant casing: faults off at 500,
//! 1000, … 10000 rpm (each from its static equilibrium), both faults at
//! 3000, 4500 and 8000 rpm (both steps continuing from one settled state,
//! as `rotorbed validate` compares the models). A peak below 1 % of the 1X
//! peak is compared on that floor, as in `rotorbed validate` (the ½X of a
//! period-1 motion is rounding noise, ~1e-13 m). `--nocapture` prints the
//! table that docs/performance.md quotes.

use rotorbed::signal::order_peaks;
use rotorbed_core::params::{Parameters, RPM};
use rotorbed_core::{Simulator, State};

/// The contract: relative change of a peak under step halving.
const LIMIT: f64 = 5e-3;
/// Output sampling, Hz (as `rotorbed validate`).
const SAMPLE_RATE: f64 = 3200.0;
/// Settling before a record, and its length, s.
const SETTLE: f64 = 2.0;
const RECORD: f64 = 2.0;

/// ½X, 1X, 2X of disc 2's x after settling at `rpm` from `start` (or from
/// the static equilibrium), with internal step `h`.
fn peaks(mut p: Parameters, rpm: f64, h: f64, start: Option<State>) -> [f64; 3] {
    p.initial_speed = rpm * RPM;
    p.solver.time_step = h;
    let mut sim = Simulator::new(p).expect("parameters build");
    if let Some(s) = start {
        sim.set_state(s);
    }
    sim.step(SETTLE, rpm * RPM).expect("settling run");
    let x: Vec<f64> = (0..(RECORD * SAMPLE_RATE) as usize)
        .map(|_| {
            sim.step(1.0 / SAMPLE_RATE, rpm * RPM).expect("recording run");
            sim.outputs().disc2_x
        })
        .collect();
    order_peaks(&x, SAMPLE_RATE, rpm)
}

/// The largest change of the three peaks under halving `h`, relative to
/// each peak or to 1 % of the 1X peak, whichever is larger.
fn halving_change(p: Parameters, rpm: f64, start: Option<State>) -> ([f64; 3], [f64; 3]) {
    let h = p.solver.time_step;
    let (a, b) = (peaks(p, rpm, h, start), peaks(p, rpm, 0.5 * h, start));
    let floor = 0.01 * b[1];
    (b, core::array::from_fn(|i| (a[i] - b[i]).abs() / b[i].max(floor)))
}

fn check(case: &str, (peaks, change): ([f64; 3], [f64; 3])) -> f64 {
    println!(
        "{case:<28} ½X {:.3e} m ({:.2e}), 1X {:.3e} m ({:.2e}), 2X {:.3e} m ({:.2e})",
        peaks[0], change[0], peaks[1], change[1], peaks[2], change[2]
    );
    let worst = change.iter().cloned().fold(0.0, f64::max);
    assert!(worst < LIMIT, "{case}: halving the step changes a peak by {worst:.2e}");
    worst
}

#[test]
fn halving_the_step_keeps_every_peak_within_half_a_percent() {
    let base = Parameters::default();
    println!("h = {} s against h/2 (relative change of each peak in brackets)", base.solver.time_step);
    let mut healthy = base;
    healthy.rub.enabled = false;
    healthy.looseness.enabled = false;
    let mut worst: f64 = 0.0;
    for rpm in (1..=20).map(|i| 500.0 * i as f64) {
        worst = worst.max(check(&format!("{rpm} rpm, faults off"), halving_change(healthy, rpm, None)));
    }
    for rpm in [3000.0, 4500.0, 8000.0] {
        let mut p = base;
        p.initial_speed = rpm * RPM;
        let mut settle = Simulator::new(p).expect("parameters build");
        settle.step(2.0 * SETTLE, rpm * RPM).expect("settling run");
        worst = worst.max(check(&format!("{rpm} rpm, both faults"), halving_change(base, rpm, Some(settle.state()))));
    }
    println!("worst change {worst:.2e} (limit {LIMIT:.1e})");
}
