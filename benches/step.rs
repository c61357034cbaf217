//! The reduced core's step, each case with the simulator's own algorithm
//! (`lean`) and the reference implementation (`reference`, the dense
//! Newmark–Newton step) in the same run, so that their ratio is measured on
//! one machine at one time: `cargo bench --bench step`.
//!
//! * `step/8000rpm_steady`: constant speed; after the start-up the disc
//!   stays clear of the casing.
//! * `step/3000rpm_rubbing`: constant speed with disc 2 on the (compliant)
//!   casing all round.
//! * `step/ramp`: the speed changes every step (a run-up at 8000 rpm).
//! * `runup/readme`: the README's main job without the CSV: from rest to
//!   10000 rpm in 10 s with both faults, outputs read at 3.2 kHz.
//!
//! Each `step/…` iteration is one internal step (`solver.time_step`), so
//! real time is `time_step / time`.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use rotorbed_core::params::RPM;
use rotorbed_core::{Parameters, Reference, Simulator};

fn settled(rpm: f64, settle: f64) -> Simulator {
    let mut p = Parameters::default();
    p.initial_speed = rpm * RPM;
    let mut sim = Simulator::new(p).expect("default parameters build");
    sim.step(settle, rpm * RPM).expect("settling run");
    sim
}

/// Benchmarks `next_speed` stepping from `start`, both ways.
fn both(c: &mut Criterion, name: &str, start: &Simulator, mut next_speed: impl FnMut(f64) -> f64) {
    let h = start.parameters().solver.time_step;
    let mut group = c.benchmark_group(format!("step/{name}"));
    let mut sim = start.clone();
    let mut speed = sim.state().speed;
    group.bench_function("lean", |b| {
        b.iter(|| {
            speed = next_speed(speed);
            sim.step(black_box(h), speed).unwrap()
        })
    });
    let mut sim = start.clone();
    let mut reference = Reference::new(&sim);
    let mut speed = sim.state().speed;
    group.bench_function("reference", |b| {
        b.iter(|| {
            speed = next_speed(speed);
            reference.step(&mut sim, black_box(h), speed).unwrap()
        })
    });
    group.finish();
}

fn bench_step(c: &mut Criterion) {
    both(c, "8000rpm_steady", &settled(8000.0, 2.0), |w| w);
    both(c, "3000rpm_rubbing", &settled(3000.0, 1.0), |w| w);
    both(c, "ramp", &settled(8000.0, 0.2), |w| w + 1e-3);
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
        sum += sim.outputs().disk2_x;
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

criterion_group!(benches, bench_step, bench_run_up);
criterion_main!(benches);
