//! One internal step of the reduced core with both faults, and the real-time
//! factor that follows: `cargo bench --bench step`.
//!
//! * `step/8000rpm_steady`: constant speed, the step operator is cached; after
//!   the start-up the disc stays clear of the casing.
//! * `step/3000rpm_rubbing`: constant speed with disc 2 rubbing all round, so
//!   every step takes two augmented-Lagrange passes and the impact law.
//! * `step/ramp`: the speed changes every step (a run-up), so each step
//!   rebuilds and inverts the 26 × 26 step operator.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use rotorbed_core::params::RPM;
use rotorbed_core::{Parameters, Simulator};

fn settled(rpm: f64, settle: f64) -> Simulator {
    let mut p = Parameters::default();
    p.initial_speed = rpm * RPM;
    let mut sim = Simulator::new(p).expect("default parameters build");
    sim.step(settle, rpm * RPM).expect("settling run");
    sim
}

fn bench_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("step");
    let mut sim = settled(8000.0, 2.0);
    let h = sim.parameters().solver.time_step;
    group.bench_function("8000rpm_steady", |b| b.iter(|| sim.step(black_box(h), 8000.0 * RPM).unwrap()));
    let mut rubbing = settled(3000.0, 1.0);
    group.bench_function("3000rpm_rubbing", |b| b.iter(|| rubbing.step(black_box(h), 3000.0 * RPM).unwrap()));
    let mut ramp = settled(8000.0, 0.2);
    let mut speed = 8000.0 * RPM;
    group.bench_function("ramp", |b| {
        b.iter(|| {
            speed += 1e-3;
            ramp.step(black_box(h), speed).unwrap()
        })
    });
    group.finish();
}

criterion_group!(benches, bench_step);
criterion_main!(benches);
