//! The reduced core against the full-order model through the same simulator
//! and stepper (nonlinear supports, faults as stated): a first cut of the
//! validation that the harness issue asks for.

use rotorbed::full::{rotor_model, FullShaft, FullSimulator};
use rotorbed_core::params::{Parameters, RPM};
use rotorbed_core::Simulator;

/// Runs `f` on a thread with a stack large enough for the 102-coordinate
/// simulator's temporaries.
fn big_stack<T: Send + 'static>(f: impl FnOnce() -> T + Send + 'static) -> T {
    std::thread::Builder::new().stack_size(64 << 20).spawn(f).unwrap().join().unwrap()
}

fn amplitude(signal: &[f64], fs: f64, f: f64) -> f64 {
    let (mut re, mut im) = (0.0, 0.0);
    for (k, v) in signal.iter().enumerate() {
        let p = std::f64::consts::TAU * f * k as f64 / fs;
        re += v * p.cos();
        im += v * p.sin();
    }
    2.0 * re.hypot(im) / signal.len() as f64
}

/// Static equilibria (oil film, wall, pedestal) of the full and the reduced
/// model agree: journals, discs and pedestal within 0.1 % of the sag.
#[test]
fn static_equilibria_agree() {
    big_stack(|| {
        for rpm in [0.0, 3000.0, 8000.0] {
            let mut p = Parameters::default();
            p.initial_speed = rpm * RPM;
            let reduced = Simulator::new(p).unwrap().outputs();
            let full = FullSimulator::with_model(p, rotor_model()).unwrap().outputs();
            let pairs = [
                (reduced.journal_left_y, full.journal_left_y),
                (reduced.journal_right_y, full.journal_right_y),
                (reduced.disc1_y, full.disc1_y),
                (reduced.disc2_y, full.disc2_y),
                (reduced.disc2_x, full.disc2_x),
            ];
            for (r, f) in pairs {
                assert!((r - f).abs() < 1e-3 * full.disc2_y.abs(), "{rpm} rpm: reduced {r} vs full {f}");
            }
        }
    });
}

/// Steady unbalance response with the penalty rub and looseness at
/// 3000 rpm: the 1X amplitude at disc 2 of reduced and full model within 2 %.
#[test]
fn faulted_steady_state_1x_agrees_at_3000_rpm() {
    big_stack(|| {
        let mut p = Parameters::default();
        p.initial_speed = 3000.0 * RPM;
        p.rub.tolerance = f64::INFINITY;
        let mut reduced = Simulator::new(p).unwrap();
        let mut full = Box::new(FullSimulator::with_model(p, rotor_model()).unwrap());
        let (fs, fr) = (3200.0, 50.0);
        let (mut xr, mut xf) = (Vec::new(), Vec::new());
        for k in 0..(2.5 * fs) as usize {
            reduced.step(1.0 / fs, p.initial_speed).unwrap();
            full.step(1.0 / fs, p.initial_speed).unwrap();
            if k as f64 >= 1.5 * fs {
                xr.push(reduced.outputs().disc2_x);
                xf.push(full.outputs().disc2_x);
            }
        }
        let (ar, af) = (amplitude(&xr, fs, fr), amplitude(&xf, fs, fr));
        println!("1X at disc 2, 3000 rpm, faults on (penalty rub): reduced {ar:.4e} m, full {af:.4e} m");
        assert!((ar - af).abs() < 0.02 * af);
    });
}

/// A reduced state carried into the full model (`Reduction::lift_state`, used by
/// `rotorbed validate` to start both models on one orbit): the journals,
/// discs and pedestal are boundary coordinates of the reduction, so every
/// displacement output is the same number; velocities and accelerations
/// carry over too, so the two models then move together (over 100 internal
/// steps, 6.25 ms at the default step, taken mid-rub at 3000 rpm, disc 2
/// within 0.1 % of the rub clearance of the reduced model, against an
/// orbit of ~400 µm; measured 3.6 nm).
#[test]
fn a_lifted_state_starts_the_full_model_on_the_reduced_orbit() {
    big_stack(|| {
        let mut p = Parameters::default();
        p.initial_speed = 3000.0 * RPM;
        let mut reduced = Simulator::new(p).unwrap();
        reduced.step(0.5, p.initial_speed).unwrap();
        let shaft = FullShaft::new();
        let reduction = rotorbed::reduction::Reduction::new(&shaft, rotorbed::reduction::N_MODES);
        let mut full = FullSimulator::with_model(p, rotor_model()).unwrap();
        full.set_state(reduction.lift_state(&reduced.state()));
        let (a, b) = (reduced.outputs().values(), full.outputs().values());
        for (i, (x, y)) in a.iter().zip(&b).enumerate() {
            assert!((x - y).abs() <= 1e-15 * x.abs().max(1e-6), "output {i}: {x} vs {y}");
        }
        let mut worst: f64 = 0.0;
        for _ in 0..100 {
            reduced.step(p.solver.time_step, p.initial_speed).unwrap();
            full.step(p.solver.time_step, p.initial_speed).unwrap();
            let (r, f) = (reduced.outputs(), full.outputs());
            worst = worst.max((r.disc2_x - f.disc2_x).hypot(r.disc2_y - f.disc2_y));
        }
        println!("lifted: worst disc-2 difference over 100 steps {worst:.3e} m");
        assert!(worst < 1e-3 * p.rub.clearance, "{worst} m");
    })
}
