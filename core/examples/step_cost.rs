//! Instructions per internal step, counted by valgrind's callgrind
//! (deterministic, unlike timings on a shared machine): the case's settled
//! start is built outside the counted function, `measured` steps it.
//!
//! ```sh
//! cargo build --release -p rotorbed-core --example step_cost
//! valgrind --tool=callgrind --toggle-collect='*measured*' --callgrind-out-file=/tmp/cg.out \
//!     target/release/examples/step_cost steady 2000
//! callgrind_annotate /tmp/cg.out | head      # total / 2000 = instructions a step
//! ```
//!
//! Cases (those of `benches/step.rs` and `embedded/`, from `rotorbed_core::cases`):
//! `steady` (8000 rpm, settled clear of the casing), `rubbing` (3000 rpm, after 1 s), `ramp` (from the settled
//! 8000 rpm, 1e-3 rad/s more every step), `runup` (the README job from rest:
//! 0 → 10000 rpm in 10 s, steps of 1/3200 s; the argument is ignored).

use rotorbed_core::params::RPM;
use rotorbed_core::stepper::StepStats;
use rotorbed_core::{cases, Parameters, Simulator};

/// `steps` internal steps of `h` at the speed `speed(k)`; their counters.
#[inline(never)]
fn measured(sim: &mut Simulator, steps: u64, h: f64, speed: &dyn Fn(u64) -> f64) -> StepStats {
    let mut stats = StepStats::default();
    for k in 1..=steps {
        sim.step(h, speed(k)).expect("step");
        stats.accumulate(sim.last_step_stats());
    }
    stats
}

/// The README job: its steps of 1/3200 s, outputs read after each.
#[inline(never)]
fn measured_runup(sim: &mut Simulator) -> f64 {
    let (duration, top, rate) = (10.0, 10000.0 * RPM, 3200.0);
    let mut sum = 0.0;
    for k in 1..=(duration * rate) as usize {
        sim.step(1.0 / rate, top * (k as f64 / rate) / duration).expect("step");
        sum += sim.outputs().disc2_x;
    }
    sum
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let case = args.get(1).map(String::as_str).unwrap_or("steady");
    let steps: u64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(2000);
    let h = Parameters::default().solver.time_step;
    let (mut sim, ramp) = match case {
        "steady" => (cases::steady_8000().expect("the settled 8000 rpm motion"), false),
        "rubbing" => (cases::rubbing_3000().expect("the settled 3000 rpm motion"), false),
        "ramp" => (cases::steady_8000().expect("the settled 8000 rpm motion"), true),
        "runup" => {
            let mut sim = Simulator::new(Parameters::default()).expect("default parameters build");
            let sum = measured_runup(&mut sim);
            println!("runup: {} internal steps, checksum {sum:e}", sim.state().time / h);
            return;
        }
        other => panic!("unknown case {other}: steady, rubbing, ramp, runup"),
    };
    let w0 = sim.state().speed;
    let speed = move |k: u64| if ramp { w0 + 1e-3 * k as f64 } else { w0 };
    let stats = measured(&mut sim, steps, h, &speed);
    let per = |n: u32| n as f64 / steps as f64;
    println!(
        "{case}: {steps} steps, node 19 x {:e} m at the end; a step: {:.3} Newton iterations, {:.3} Jacobians, \
         {:.3} multiplier passes",
        sim.state().kinematics.displacement[4],
        per(stats.newton_iterations),
        per(stats.jacobians),
        per(stats.multiplier_passes)
    );
}
