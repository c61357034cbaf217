//! Any rotor file in the core's own simulator (`src/core_model.rs`): the
//! paper's rotor read from its file runs as the paper's simulator does, and
//! every rotor in `rotors/` starts from the static equilibrium that the
//! independent linear model finds, and runs.

use std::path::Path;

use rotorbed::core_model::core_model;
use rotorbed::linear_model::{LinearModel, Order};
use rotorbed::rotor::{ProbeAt, Rotor};
use rotorbed_core::params::{Parameters, RPM};
use rotorbed_core::Simulator;

fn with_big_stack<T: Send + 'static>(f: impl FnOnce() -> T + Send + 'static) -> T {
    std::thread::Builder::new().stack_size(64 << 20).spawn(f).unwrap().join().unwrap()
}

fn rotor(name: &str) -> Rotor {
    Rotor::from_file(&Path::new(env!("CARGO_MANIFEST_DIR")).join("rotors").join(name)).unwrap()
}

/// The paper's rotor from its file, padded into the general simulator,
/// follows the paper's simulator (the committed reduction, exact sizes)
/// through half a second of the faulted run at 3000 rpm and of a run-up
/// from rest to 3000 rpm: the padding's dummy coordinates change the
/// rounding only.
#[test]
fn the_paper_rotor_from_its_file_runs_as_the_paper_simulator() {
    with_big_stack(|| {
        for (from, to) in [(3000.0, 3000.0), (0.0, 3000.0)] {
            let mut p = Parameters::default();
            p.initial_speed = from * RPM;
            let model = core_model(&rotor("paper.toml"), &p).unwrap();
            let mut general = model.simulator().unwrap();
            let mut paper = Simulator::new(p).unwrap();
            let (dt, n) = (1.0 / 3200.0, 1600);
            let mut worst: f64 = 0.0;
            for k in 1..=n {
                let speed = (from + (to - from) * k as f64 / n as f64) * RPM;
                general.step(dt, speed).unwrap();
                paper.step(dt, speed).unwrap();
                let (g, r) = (general.readings(), paper.readings());
                for (a, b) in g.probes.iter().zip(&r.probes) {
                    worst = worst.max((a[0] - b[0]).abs()).max((a[1] - b[1]).abs());
                }
                let torque = (general.outputs().drive_torque - paper.outputs().drive_torque).abs();
                assert!(
                    torque < 1e-6 * (1.0 + paper.outputs().drive_torque.abs()),
                    "{from}→{to} rpm: torque off by {torque}"
                );
            }
            assert!(worst < 1e-9, "{from}→{to} rpm: the probes differ by {worst} m");
        }
    });
}

/// Every rotor's simulator starts where the linear model's own static
/// solver puts it (faults off, a casing centred where the rotor sits):
/// two independent solvers of `K u = W + F(u)` on the same reduction.
#[test]
fn every_rotor_starts_at_the_linear_models_static_equilibrium() {
    with_big_stack(|| {
        for name in ["overhung.toml", "three-bearing.toml", "loose-left.toml", "ross-example.toml", "paper.toml"] {
            let mut r = rotor(name);
            for rub in &mut r.rubs {
                rub.enabled = false;
            }
            for ped in &mut r.pedestals {
                if let Some(l) = &mut ped.looseness {
                    l.enabled = false;
                }
            }
            let speed = 3000.0 * RPM;
            let mut p = Parameters::default();
            p.initial_speed = speed;
            let sim = core_model(&r, &p).unwrap().simulator().unwrap_or_else(|e| panic!("{name}: {e}"));
            let linear = LinearModel::new(&r, Order::Reduced);
            let u = linear.equilibrium(speed, p.gravity).unwrap();
            let readings = sim.readings();
            for (i, probe) in r.probes.iter().enumerate() {
                let xs = linear.probe_indices(i);
                let mean = |d: usize| xs.iter().map(|&x| u[x + d]).sum::<f64>() / xs.len() as f64;
                let expected = [mean(0), mean(1)];
                let got = readings.probes[i];
                let scale = expected[0].abs().max(expected[1].abs()).max(1e-9);
                for d in 0..2 {
                    assert!(
                        (got[d] - expected[d]).abs() < 1e-6 * scale + 1e-12,
                        "{name} probe {} {:?}: {:?} against the linear model's {:?}",
                        probe.name,
                        match probe.at {
                            ProbeAt::Nodes(_) => "nodes",
                            ProbeAt::Pedestal(_) => "pedestal",
                        },
                        got,
                        expected
                    );
                }
            }
        }
    });
}

/// Every rotor of `rotors/` runs a faulted second from rest at its speed:
/// every output finite, the rubs and looseness as the file has them.
#[test]
fn every_rotor_runs_with_its_faults() {
    with_big_stack(|| {
        for name in ["overhung.toml", "three-bearing.toml", "loose-left.toml", "ross-example.toml"] {
            let mut p = Parameters::default();
            p.initial_speed = 2000.0 * RPM;
            let model = core_model(&rotor(name), &p).unwrap();
            let mut sim = model.simulator().unwrap_or_else(|e| panic!("{name}: {e}"));
            for k in 0..3200 {
                let speed = (2000.0 + k as f64) * RPM;
                sim.step(1.0 / 3200.0, speed).unwrap_or_else(|e| panic!("{name} at step {k}: {e}"));
                let r = sim.readings();
                assert!(r.probes.iter().flatten().chain(&r.rub_force).all(|v| v.is_finite()), "{name}");
                assert!(sim.outputs().drive_torque.is_finite(), "{name}");
            }
        }
    });
}

/// The 1X of every rotor's faults-off run in the core's simulator (the
/// nonlinear films, stepped in time) is the linear model's synchronous
/// unbalance response (the films linearised at the static equilibrium,
/// solved in frequency): two independent computations of the same motion,
/// which agree as far as the small orbit keeps the films linear. The
/// overhung rotor once more with its elements' own, differing damping
/// (in the time step `C_e`'s own term; in frequency `C = αM + βK + C_e`).
#[test]
fn every_rotors_faults_off_1x_is_its_linear_unbalance_response() {
    use nalgebra::{Complex, DVector};
    use rotorbed::linear::synchronous_response;
    use rotorbed::signal::order_peaks;
    with_big_stack(|| {
        for (name, rpm) in [
            ("overhung.toml", 2950.0),
            ("overhung.toml, elements' own damping", 2950.0),
            ("three-bearing.toml", 3000.0),
            ("loose-left.toml", 1500.0),
            ("ross-example.toml", 1000.0),
            ("paper.toml", 1000.0),
        ] {
            let mut r = match name.split_once(", ") {
                Some((file, _)) => with_element_damping(rotor(file)),
                None => rotor(name),
            };
            r.rubs.iter_mut().for_each(|rub| rub.enabled = false);
            r.pedestals.iter_mut().filter_map(|p| p.looseness.as_mut()).for_each(|l| l.enabled = false);
            let speed = rpm * RPM;
            let mut p = Parameters::default();
            p.initial_speed = speed;
            let mut sim = core_model(&r, &p).unwrap().simulator().unwrap();
            let rate = 3200.0;
            // Settle 3 s, record 2 s (whole revolutions: the reading is exact on a bin or off it).
            for _ in 0..(3.0 * rate) as usize {
                sim.step(1.0 / rate, speed).unwrap();
            }
            let n = (2.0 * rate) as usize;
            let mut xs = vec![(Vec::with_capacity(n), Vec::with_capacity(n)); r.probes.len()];
            for _ in 0..n {
                sim.step(1.0 / rate, speed).unwrap();
                for (c, pr) in xs.iter_mut().zip(sim.readings().probes) {
                    c.0.push(pr[0]);
                    c.1.push(pr[1]);
                }
            }
            let linear = LinearModel::new(&r, Order::Reduced);
            let m = linear.linearized(speed, p.gravity).unwrap();
            let mut f = DVector::from_element(linear.len(), Complex::new(0.0, 0.0));
            for u in &r.unbalances {
                let x = linear.node_x(u.node);
                let load = u.magnitude * speed * speed;
                let e = Complex::from_polar(load, u.phase);
                f[x] += e;
                f[x + 1] += e * Complex::new(0.0, -1.0);
            }
            let response = synchronous_response(&m.m, &m.c, &m.g, &m.k, speed, &f);
            for (i, probe) in r.probes.iter().enumerate() {
                let idx = linear.probe_indices(i);
                let mean = |d: usize| idx.iter().map(|&x| response[x + d]).sum::<Complex<f64>>() / idx.len() as f64;
                let expected = [mean(0).norm(), mean(1).norm()];
                let got = [order_peaks(&xs[i].0, rate, rpm)[1], order_peaks(&xs[i].1, rate, rpm)[1]];
                for d in 0..2 {
                    let rel = (got[d] - expected[d]).abs() / expected[d];
                    assert!(
                        rel < 0.02,
                        "{name} {} {}: 1X {:.4e} m in time, {:.4e} m linear ({:.2} %)",
                        probe.name,
                        ["x", "y"][d],
                        got[d],
                        expected[d],
                        100.0 * rel
                    );
                }
            }
        }
    });
}

/// `rotor` with a damping pair of its own on every shaft element, differing
/// from element to element (non-proportional: no one Rayleigh pair).
fn with_element_damping(mut r: Rotor) -> Rotor {
    let pairs = [[0.0, 2e-4], [20.0, 1e-3], [40.0, 5e-4]];
    for (i, e) in r.elements.iter_mut().enumerate() {
        e.damping = pairs[i % pairs.len()];
    }
    r
}

/// A shaft whose elements have their own, differing damping `C_e` (the
/// step's extra term `(1 − a₁β/c_K) Vᵀ(C_e y)`, `A = c_M M + c_K K + a₁C_e`)
/// follows the reference step, which factorises the dense operator with
/// `C = αM + βK + C_e` assembled: within 1e-12 m on every probe (measured
/// 4e-16 m) through a run-up of the overhung rotor, rub off, from 1500 to
/// 2950 rpm in half a second, where the elements' damping moves the probes
/// by 4e-7 m.
#[test]
fn the_elements_own_damping_steps_as_the_reference_step() {
    use rotorbed_core::Reference;
    with_big_stack(|| {
        let (dt, n, from, to) = (1.0 / 3200.0, 1600, 1500.0 * RPM, 2950.0 * RPM);
        let run = |r: &Rotor, reference: bool| -> Vec<[f64; 2]> {
            let mut p = Parameters::default();
            p.initial_speed = from;
            let mut sim = core_model(r, &p).unwrap().simulator().unwrap();
            let mut stepper = reference.then(|| Reference::new(&sim));
            let mut probes = Vec::new();
            for k in 1..=n {
                let speed = from + (to - from) * k as f64 / n as f64;
                match stepper.as_mut() {
                    Some(s) => s.step(&mut sim, dt, speed).unwrap(),
                    None => sim.step(dt, speed).unwrap(),
                }
                probes.extend(sim.readings().probes.iter().copied());
            }
            probes
        };
        let worst = |a: &[[f64; 2]], b: &[[f64; 2]]| {
            a.iter().zip(b).map(|(a, b)| (a[0] - b[0]).abs().max((a[1] - b[1]).abs())).fold(0.0, f64::max)
        };
        let mut healthy = rotor("overhung.toml");
        healthy.rubs.iter_mut().for_each(|rub| rub.enabled = false);
        let damped = with_element_damping(healthy.clone());
        let lean = run(&damped, false);
        let agreement = worst(&lean, &run(&damped, true));
        let effect = worst(&lean, &run(&healthy, false));
        eprintln!("element damping: lean vs reference {agreement:.2e} m; its effect on the probes {effect:.2e} m");
        assert!(agreement < 1e-12, "the step differs from the reference by {agreement:e} m");
        assert!(effect > 1e-8, "the elements' damping changes the run by {effect:e} m only: no test of it");
    });
}
