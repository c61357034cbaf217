//! The reduced core's step, each case with the simulator's own algorithm
//! (`lean`) and the reference implementation (`reference`, the dense
//! Newmark–Newton step) in the same run, so that their ratio is measured on
//! one machine at one time: `cargo bench --bench step`.
//!
//! Each `step/…` case also has `monitored`: the simulator's step with the
//! monitor (`rotorbed_core::monitor`, a window of 8 revolutions) sampling
//! it, so that the monitor's cost is the ratio to `lean` in one run.
//!
//! * `step/8000rpm_steady`: constant speed; after the start-up the disc
//!   stays clear of the casing.
//! * `step/3000rpm_rubbing`: constant speed with disc 2 on the (compliant)
//!   casing all round.
//! * `step/ramp`: the speed changes every step, up and down between 8000
//!   and 8100 rpm at 1e-3 rad/s a step (a run-up's cost, kept in range
//!   however many steps the benchmark takes).
//! * `runup/readme`: the README's main job without the CSV: from rest to
//!   10000 rpm in 10 s with both faults, outputs read at 3.2 kHz.
//! * `model/{reduced,full}`: 100 internal steps at 3000 rpm with both
//!   faults, the core's reduced model against the full-order one (100 shaft
//!   DOF), both with the simulator's own step.
//!
//! * `rotor/<name>/{exact,padded}`: one internal step at 3000 rpm of each
//!   rotor file in `rotors/`, with its faults, settled 0.1 s first: in a
//!   simulator of the rotor's own sizes (what the firmware compiles) and in
//!   the general one padded to 32 shaft pairs (what `simulate --rotor` and
//!   the FMU of a rotor file run).
//!
//! Each `step/…` and `rotor/…` iteration is one internal step
//! (`solver.time_step`), so real time is `time_step / time`.

use std::path::Path;

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use rotorbed::core_model::{core_model, exact_core_model};
use rotorbed::full::{self, FullSimulator};
use rotorbed::rotor::Rotor;
use rotorbed_core::layout::MAX_PROBES;
use rotorbed_core::monitor::{AlarmSettings, Monitor};
use rotorbed_core::params::RPM;
use rotorbed_core::{cases, Parameters, Reference, Simulator};

/// The speed of step `k` of a benchmark from `start`: constant, or (`ramp`)
/// a triangle wave of 1e-3 rad/s a step between `start` and `start + 100 rpm`.
fn speed_of(start: f64, ramp: bool, k: u64) -> f64 {
    if !ramp {
        return start;
    }
    let period = (2.0 * 100.0 * RPM / 1e-3) as u64;
    let phase = k % period;
    start + 1e-3 * phase.min(period - phase) as f64
}

/// Benchmarks stepping from `start` (a ramp or not), both ways.
fn both(c: &mut Criterion, name: &str, start: &Simulator, ramp: bool) {
    let h = start.parameters().solver.time_step;
    let mut group = c.benchmark_group(format!("step/{name}"));
    let (mut sim, mut k) = (start.clone(), 0);
    let w0 = sim.state().speed;
    group.bench_function("lean", |b| {
        b.iter(|| {
            k += 1;
            sim.step(black_box(h), speed_of(w0, ramp, k)).unwrap()
        })
    });
    // The simulator's step with the monitor sampling it (8 revolutions,
    // the firmware's window).
    let (mut sim, mut k) = (start.clone(), 0);
    let mut monitor: Monitor<MAX_PROBES, 8> = sim.monitor(8, AlarmSettings::default()).unwrap();
    group.bench_function("monitored", |b| {
        b.iter(|| {
            k += 1;
            sim.step_monitored(black_box(h), speed_of(w0, ramp, k), &mut monitor).unwrap()
        })
    });
    let (mut sim, mut k) = (start.clone(), 0);
    let mut reference = Reference::new(&sim);
    group.bench_function("reference", |b| {
        b.iter(|| {
            k += 1;
            reference.step(&mut sim, black_box(h), speed_of(w0, ramp, k)).unwrap()
        })
    });
    group.finish();
}

fn bench_step(c: &mut Criterion) {
    let steady = cases::steady_8000().expect("the settled 8000 rpm motion");
    both(c, "8000rpm_steady", &steady, false);
    both(c, "3000rpm_rubbing", &cases::rubbing_3000().expect("the settled 3000 rpm motion"), false);
    both(c, "ramp", &steady, true);
}

/// The README's main job, core only: `rotorbed runup` (what `scripts/run` runs) without its CSV and analyses.
fn run_up(step: &mut dyn FnMut(&mut Simulator, f64, f64)) -> f64 {
    let mut sim = Simulator::new(Parameters::default()).expect("default parameters build");
    let (duration, top, rate) = (10.0, 10000.0 * RPM, 3200.0);
    let samples = (duration * rate) as usize;
    let mut sum = 0.0;
    for k in 1..=samples {
        let t = k as f64 / rate;
        step(&mut sim, 1.0 / rate, top * t / duration);
        sum += sim.outputs().disc2_x;
    }
    sum
}

fn bench_run_up(c: &mut Criterion) {
    let mut group = c.benchmark_group("runup/readme");
    group.sample_size(10);
    group.bench_function("lean", |b| b.iter(|| run_up(&mut |sim, dt, w| sim.step(dt, w).unwrap())));
    group.bench_function("reference", |b| {
        b.iter(|| {
            let mut reference = None;
            run_up(&mut |sim, dt, w| {
                reference.get_or_insert_with(|| Reference::new(sim)).step(sim, dt, w).unwrap();
            })
        })
    });
    group.finish();
}

fn bench_models(c: &mut Criterion) {
    let mut p = Parameters::default();
    p.initial_speed = 3000.0 * RPM;
    let h = p.solver.time_step;
    let mut group = c.benchmark_group("model");
    let mut reduced = Simulator::new(p).expect("default parameters build");
    group.bench_function("reduced", |b| b.iter(|| reduced.step(black_box(100.0 * h), 3000.0 * RPM).unwrap()));
    let mut full = Box::new(FullSimulator::with_model(p, full::rotor_model()).expect("full model builds"));
    group.bench_function("full", |b| b.iter(|| full.step(black_box(100.0 * h), 3000.0 * RPM).unwrap()));
    group.finish();
}

/// One rotor file's step: its own sizes `H` pairs, `P` nonlinear pairs, `Q`
/// pedestals (`N = 2(H + Q)`, `NL = 2(P + Q)`), and padded.
fn rotor_file<const N: usize, const H: usize, const NL: usize>(c: &mut Criterion, name: &str, (p, q): (usize, usize)) {
    let rotor = Rotor::from_file(&Path::new(env!("CARGO_MANIFEST_DIR")).join("rotors").join(format!("{name}.toml")))
        .expect("the rotor file reads");
    let mut run = Parameters::default();
    run.initial_speed = 3000.0 * RPM;
    let h = run.solver.time_step;
    let mut group = c.benchmark_group(format!("rotor/{name}"));
    let exact = exact_core_model::<H>(&rotor, &run, (p, q)).expect("the rotor's sizes");
    let mut sim = Box::new(Simulator::<N, H, NL>::with_layout(exact.params, exact.rotor, exact.layout).unwrap());
    sim.step(0.1, 3000.0 * RPM).unwrap();
    group.bench_function("exact", |b| b.iter(|| sim.step(black_box(h), 3000.0 * RPM).unwrap()));
    let padded = core_model(&rotor, &run).expect("the rotor fits the general simulator");
    let mut sim = padded.simulator().unwrap();
    sim.step(0.1, 3000.0 * RPM).unwrap();
    group.bench_function("padded", |b| b.iter(|| sim.step(black_box(h), 3000.0 * RPM).unwrap()));
    group.finish();
}

fn bench_rotors(c: &mut Criterion) {
    rotor_file::<26, 12, 8>(c, "paper", (3, 1));
    rotor_file::<18, 9, 6>(c, "overhung", (3, 0));
    rotor_file::<20, 9, 8>(c, "three-bearing", (3, 1));
    rotor_file::<22, 9, 10>(c, "loose-left", (3, 2));
    rotor_file::<16, 8, 4>(c, "ross-example", (2, 0));
}

criterion_group!(benches, bench_step, bench_run_up, bench_models, bench_rotors);
criterion_main!(benches);
