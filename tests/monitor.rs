//! The monitor's online indicators on the paper rotor against the offline
//! readers of the same run's recorded outputs (3.2 kHz, as a user records
//! them): the order vectors against `signal::order_vector_in_angle_window`
//! and `signal::fourier_amplitude`, the gap and Smax against their
//! definitions on the samples, the journals' attitude against Ocvirk's
//! short bearing; and a run-up against the offline order tracks.

use std::f64::consts::{PI, TAU};

use rotorbed::signal::{fourier_amplitude, order_vector_in_angle_window, unwrap_angle};
use rotorbed_core::monitor::{AlarmSettings, Monitor};
use rotorbed_core::params::RPM;
use rotorbed_core::{Parameters, Simulator};

type Mon = Monitor<8, 64>;

const RATE: f64 = 3200.0;
/// Revolutions of the window: whole periods of motions of period 1, 2, 4, 5, 8.
const WINDOW: usize = 40;

fn healthy() -> Parameters {
    let mut p = Parameters::default();
    p.rub.enabled = false;
    p.looseness.enabled = false;
    p
}

/// The record of a steady run: each probe's x and y at 3.2 kHz, the rotor
/// angle, and the monitor fed at every internal step.
struct Record {
    angle: Vec<f64>,
    probes: Vec<[Vec<f64>; 2]>,
    monitor: Mon,
}

fn steady(params: Parameters, rpm: f64, settle: f64) -> Record {
    let omega = rpm * RPM;
    let mut sim = Simulator::new(Parameters { initial_speed: omega, ..params }).unwrap();
    sim.step(settle, omega).unwrap();
    let mut monitor: Mon = sim.monitor(WINDOW, AlarmSettings::default()).unwrap();
    let revolutions = 2.0 * WINDOW as f64 + 3.0;
    let samples = (revolutions * 60.0 / rpm * RATE) as usize;
    let mut r = Record { angle: vec![], probes: vec![[vec![], vec![]]; 5], monitor: Mon::clone(&monitor) };
    for _ in 0..samples {
        sim.step_monitored(1.0 / RATE, omega, &mut monitor).unwrap();
        r.angle.push(sim.state().rotor_angle);
        for (p, xy) in r.probes.iter_mut().zip(sim.readings().probes) {
            p[0].push(xy[0]);
            p[1].push(xy[1]);
        }
    }
    r.monitor = monitor;
    r
}

fn dphase(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(TAU);
    if d > PI {
        d - TAU
    } else {
        d
    }
}

/// Checks every probe's online indicators against the offline readers
/// over the monitor's window.
fn check(r: &Record, what: &str) {
    assert!(r.monitor.ready(), "{what}: the window is full");
    let u = unwrap_angle(&r.angle);
    // The window ends at the last keyphasor the record passed.
    let end = TAU * (u[u.len() - 1] / TAU).floor();
    let (start, half) = (end - TAU * WINDOW as f64, PI * WINDOW as f64);
    let ind = r.monitor.indicators();
    let names = ["disc1", "disc2", "journal_left", "journal_right", "pedestal"];
    let inside: Vec<usize> = (0..u.len()).filter(|&i| u[i] >= start && u[i] <= end).collect();
    for (p, name) in names.iter().enumerate() {
        let online = &ind.probes[p];
        for axis in 0..2 {
            let signal = &r.probes[p][axis];
            let largest = (0..4).map(|k| online.axes[axis].orders[k].amplitude).fold(0.0, f64::max);
            for (k, order) in [0.5, 1.0, 2.0, 3.0].iter().enumerate() {
                let v = online.axes[axis].orders[k];
                let (amplitude, phase) = order_vector_in_angle_window(&u, signal, *order, end - half, half).unwrap();
                let tag = format!("{what}, {name} {} {order}X", ["x", "y"][axis]);
                // Components above 2 % of the largest: amplitude within
                // 0.5 %, phase within 0.5°; below, within 0.5 % of the largest.
                if amplitude > 0.02 * largest {
                    assert!(
                        (v.amplitude - amplitude).abs() <= 5e-3 * amplitude,
                        "{tag}: {:e} against {amplitude:e}",
                        v.amplitude
                    );
                    // (½X's lag is from the keyphasor of every other
                    // revolution, counted from the monitor's start here and
                    // from the record's start offline: the two may differ by
                    // a revolution, half a ½X period)
                    let dp = if k == 0 {
                        dphase(2.0 * v.phase, 2.0 * phase).abs() / 2.0
                    } else {
                        dphase(v.phase, phase).abs()
                    };
                    assert!(
                        dp <= 0.5f64.to_radians(),
                        "{tag}: phase {:.3}° against {:.3}°",
                        v.phase.to_degrees(),
                        phase.to_degrees()
                    );
                } else {
                    assert!(
                        (v.amplitude - amplitude).abs() <= 5e-3 * largest,
                        "{tag}: {:e} against {amplitude:e}",
                        v.amplitude
                    );
                }
            }
            // The Fourier sum over the window's samples (Hann in time).
            let samples: Vec<f64> = inside.iter().map(|&i| signal[i]).collect();
            let f1 = ind.speed / TAU;
            let once = fourier_amplitude(&samples, RATE, f1);
            let v = online.axes[axis].orders[1].amplitude;
            assert!(
                (v - once).abs() <= 5e-3 * once.max(0.02 * largest),
                "{what}, {name}: 1X {v:e} against the time-domain {once:e}"
            );
            // The gap: the samples' mean.
            let mean = samples.iter().sum::<f64>() / samples.len() as f64;
            let gap = online.axes[axis].gap;
            assert!((gap - mean).abs() <= 5e-3 * largest + 1e-9, "{what}, {name}: gap {gap:e} against {mean:e}");
            // The direct: the samples' extremes (3.2 kHz sees no more than
            // the monitor's every internal step).
            let (lo, hi) = samples.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
            let direct = online.axes[axis].direct;
            assert!(
                direct >= hi - lo - 1e-12 && direct <= (hi - lo) * 1.02 + 1e-12,
                "{what}, {name}: direct {direct:e} against {:e}",
                hi - lo
            );
        }
        // Smax: the largest distance of a sample from the mean position.
        let m = [online.axes[0].gap, online.axes[1].gap];
        let offline =
            inside.iter().map(|&i| (r.probes[p][0][i] - m[0]).hypot(r.probes[p][1][i] - m[1])).fold(0.0, f64::max);
        assert!(
            online.smax >= offline * (1.0 - 1e-6) && online.smax <= offline * 1.02,
            "{what}, {name}: Smax {:e} against {offline:e}",
            online.smax
        );
    }
}

#[test]
fn online_indicators_equal_the_offline_readers_at_steady_speed() {
    for rpm in [2000.0, 3000.0, 3500.0] {
        check(&steady(healthy(), rpm, 3.0), &format!("healthy, {rpm} rpm"));
    }
    for rpm in [3000.0, 4500.0, 8000.0] {
        check(&steady(Parameters::default(), rpm, 3.0), &format!("faulted, {rpm} rpm"));
    }
}

/// The journals' mean positions in their films at 2000 rpm with a
/// thousandth of the unbalance (an orbit of a fraction of a micrometre
/// about the static equilibrium): the short π-film bearing under a
/// steady load sits at the attitude angle `tan ψ = π √(1 − ε²) / (4ε)`
/// (Ocvirk), measured from the load line in the direction of rotation;
/// the monitor's ψ at its own ε, within 1°. (With the full unbalance the
/// journals orbit 270 µm in their 300 µm clearance, and their mean lies
/// near the centre.)
#[test]
fn journal_attitude_is_ocvirks() {
    let mut p = healthy();
    p.unbalance *= 1e-3;
    let r = steady(p, 2000.0, 3.0);
    let ind = r.monitor.indicators();
    assert_eq!(ind.journals.len(), 2, "two film journals");
    for j in &ind.journals {
        let e = j.eccentricity;
        assert!(e > 0.05 && e < 0.95, "ε = {e}");
        let want = (PI * (1.0 - e * e).sqrt() / (4.0 * e)).atan();
        assert!(
            (j.attitude - want).abs() < 1f64.to_radians(),
            "ψ = {:.2}° at ε = {e:.3}; Ocvirk: {:.2}°",
            j.attitude.to_degrees(),
            want.to_degrees()
        );
    }
}
