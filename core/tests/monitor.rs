//! The monitor on synthetic signals whose indicators are known in closed
//! form: a sum of orders with an offset, a rotated ellipse, a journal at a
//! known eccentricity, contacts and lifts over known arcs; and a run-up
//! whose amplitude changes across the window (the stated error).

use core::f64::consts::{PI, TAU};

use rotorbed_core::monitor::{AlarmSettings, Channels, DirectLevels, Levels, Monitor, Sample};

type Mon = Monitor<4, 16>;

/// The signals at rotor angle `theta` (rad from the keyphasor).
struct Signals {
    probes: Vec<[f64; 2]>,
    journal: [f64; 2],
    contact: bool,
    lifted: bool,
}

const CLEARANCE: f64 = 100e-6;

fn channels(probes: usize) -> Channels {
    let mut clearances = heapless::Vec::new();
    clearances.push(CLEARANCE).unwrap();
    Channels { probes, clearances, rubs: 1, pedestals: 1 }
}

/// Runs the monitor through `revolutions` at constant `speed` (rad/s),
/// sampled every `h` s, from rotor angle `start`.
fn run(f: &dyn Fn(f64) -> Signals, speed: f64, h: f64, start: f64, revolutions: f64, window: usize) -> Mon {
    let s0 = f(start);
    let mut m = Mon::new(channels(s0.probes.len()), window, AlarmSettings::default(), start).unwrap();
    let (mut theta, end) = (start, start + TAU * revolutions);
    let feed = |m: &mut Mon, s: &Signals, dt: f64, dtheta: f64| {
        m.sample(&Sample {
            time_step: dt,
            angle_step: dtheta,
            probes: &s.probes,
            journals: &[s.journal],
            contacts: &[s.contact],
            lifted: &[s.lifted],
        })
        .unwrap();
    };
    feed(&mut m, &s0, 0.0, 0.0);
    while theta < end {
        let d = speed * h;
        theta += d;
        feed(&mut m, &f(theta), h, d);
    }
    m
}

fn near(a: f64, b: f64, tol: f64, what: &str) {
    assert!((a - b).abs() <= tol, "{what}: {a:e} against {b:e} (tolerance {tol:e})");
}

/// Phase difference wrapped to (−π, π].
fn dphase(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(TAU);
    if d > PI {
        d - TAU
    } else {
        d
    }
}

/// A probe reading an offset plus ½X, 1X, 2X and 3X of known amplitudes
/// and lags, sampled at 3.2 kHz (a non-whole 67.6 samples a revolution at
/// 2840 rpm) from an angle that is no keyphasor: every vector and gap to
/// 1.5e-4 of the largest amplitude (the trapezoid's error at the window's
/// ends, which fall between samples; it falls as the cube of the step,
/// 2e-5 at twice the rate), every phase to that error over its
/// amplitude.
#[test]
fn orders_and_gap_of_a_steady_signal_are_read_exactly() {
    let orders = [(0.5, 3e-6, 1.1), (1.0, 20e-6, 0.4), (2.0, 5e-6, 5.0), (3.0, 2e-6, 2.5)];
    let signal = move |theta: f64, offset: f64, shift: f64| {
        offset + orders.iter().map(|&(k, a, p)| a * (k * theta - p - shift).cos()).sum::<f64>()
    };
    let f = move |t: f64| Signals {
        probes: vec![[signal(t, 7e-6, 0.0), signal(t, -40e-6, 0.7)]],
        journal: [0.0; 2],
        contact: false,
        lifted: false,
    };
    let speed = 2840.0 * TAU / 60.0;
    let m = run(&f, speed, 1.0 / 3200.0, 0.9, 30.3, 8);
    assert!(m.ready());
    let ind = m.indicators();
    assert_eq!(ind.revolutions, 8);
    near(ind.speed, speed, 1e-12 * speed, "mean speed");
    let p = &ind.probes[0];
    near(p.axes[0].gap, 7e-6, 3e-9, "gap x");
    near(p.axes[1].gap, -40e-6, 3e-9, "gap y");
    for (axis, shift) in [(0, 0.0), (1, 0.7)] {
        for (i, &(k, a, lag)) in orders.iter().enumerate() {
            let v = p.axes[axis].orders[i];
            near(v.amplitude, a, 3e-9, &format!("{k}X amplitude, axis {axis}"));
            // (a lag of ½X's shift: the half angle's)
            let want = lag + shift;
            near(dphase(v.phase, want), 0.0, 3e-9 / a, &format!("{k}X phase, axis {axis}"));
            assert!((0.0..TAU).contains(&v.phase));
        }
    }
}

/// A rotated elliptical 1X orbit, semi-axes `a` > `b`, whirling forward:
/// Smax is `a` (ISO 7919-1: the largest distance from the mean position),
/// the forward and backward radii `(a ± b)/2`, the direct peak-to-peak of
/// x `2 √(a² cos²α + b² sin²α)`; the reverse orbit swaps forward and
/// backward.
#[test]
fn smax_direct_and_whirl_of_an_ellipse() {
    let (a, b, alpha): (f64, f64, f64) = (30e-6, 12e-6, 0.6);
    for sense in [1.0, -1.0] {
        let f = move |t: f64| {
            let (u, v) = (a * t.cos(), sense * b * t.sin());
            let (c, s) = (alpha.cos(), alpha.sin());
            Signals {
                probes: vec![[3e-6 + c * u - s * v, -5e-6 + s * u + c * v]],
                journal: [0.0; 2],
                contact: false,
                lifted: false,
            }
        };
        // 10000 rpm at 16 kHz: 96 samples a revolution.
        let m = run(&f, 10000.0 * TAU / 60.0, 62.5e-6, 0.0, 20.5, 8);
        let p = m.indicators().probes[0];
        // Sampling misses the peak by at most a (1 − cos(Δθ/2)).
        let dtheta = 10000.0 * TAU / 60.0 * 62.5e-6;
        let tol = a * (1.0 - (0.5 * dtheta).cos()) + 1e-11;
        near(p.smax, a, tol, "Smax");
        let direct_x = 2.0 * (a * a * alpha.cos().powi(2) + b * b * alpha.sin().powi(2)).sqrt();
        near(p.axes[0].direct, direct_x, 2.0 * tol, "direct x");
        let (forward, backward) = if sense > 0.0 { (a + b, a - b) } else { (a - b, a + b) };
        near(p.forward, 0.5 * forward, 1e-10, "forward 1X");
        near(p.backward, 0.5 * backward, 1e-10, "backward 1X");
    }
}

/// A journal at (0.3 c, −0.4 c) in its clearance: ε = 0.5, ψ =
/// atan2(0.3, 0.4) from the load line; contact over the arc cos θ > 0.8
/// and lift over sin θ > 0.5 of every revolution: fractions acos(0.8)/π
/// and 1/3, one contact begun a revolution.
#[test]
fn journal_position_and_fault_fractions() {
    let f = |t: f64| Signals {
        probes: vec![],
        journal: [0.3 * CLEARANCE + 1e-6 * t.cos(), -0.4 * CLEARANCE + 1e-6 * t.sin()],
        contact: t.cos() > 0.8,
        lifted: t.sin() > 0.5,
    };
    let m = run(&f, 3000.0 * TAU / 60.0, 1.0 / 16000.0, 0.1, 12.2, 10);
    let ind = m.indicators();
    let j = ind.journals[0];
    near(j.eccentricity, 0.5, 1e-7, "eccentricity ratio");
    near(j.attitude, 0.3f64.atan2(0.4), 1e-7, "attitude angle");
    // The flags are sampled: the arcs' ends are found to within a sample.
    let dtheta = 3000.0 * TAU / 60.0 / 16000.0;
    near(ind.contact[0], 0.8f64.acos() / PI, dtheta / TAU, "contact fraction");
    near(ind.lift[0], 1.0 / 3.0, dtheta / TAU, "lift fraction");
    assert_eq!(ind.impacts[0], 10, "one contact begun each revolution of the window");
}

/// A run-up through windows whose 1X amplitude grows as a quadratic in
/// angle, `X(θ) = A(θ) e^{−ip}`. The monitor reads each window's
/// synchronous sum (`(1/πn) ∫ x e^{−iθ} dθ`, here by a fine quadrature),
/// and that differs from the vector at the window's middle by the stated
/// error (docs/monitoring.md):
/// `(2πn)² X''/24 + i (X̄(end) − X̄(start))/(4πn) + (X̄'(end) − X̄'(start))/(8πn)`,
/// the window's mean against its middle and the image of the conjugate
/// component (exact for a quadratic).
#[test]
fn a_run_up_reads_the_window_sum_with_the_stated_error() {
    let (a0, slope, curve, lag) = (10e-6, 2e-8, 4e-9, 0.8);
    let amplitude = move |t: f64| a0 + slope * t + curve * t * t;
    let x = move |t: f64| amplitude(t) * (t - lag).cos();
    // Speed ramping 1000 → 4000 rpm in 3 s, sampled at 16 kHz.
    let (w0, w1, duration, h) = (1000.0 * TAU / 60.0, 4000.0 * TAU / 60.0, 3.0, 62.5e-6);
    let window = 8;
    let mut m = Mon::new(channels(1), window, AlarmSettings::default(), 0.0).unwrap();
    let feed = |m: &mut Mon, theta: f64, dt: f64, d: f64| {
        m.sample(&Sample {
            time_step: dt,
            angle_step: d,
            probes: &[[x(theta), 0.0]],
            journals: &[[0.0; 2]],
            contacts: &[false],
            lifted: &[false],
        })
        .unwrap()
    };
    feed(&mut m, 0.0, 0.0, 0.0);
    let (mut theta, mut t, mut seen, mut checked) = (0.0, 0.0, 0, 0);
    // Complex numbers as (re, im).
    let vector = |t: f64| (amplitude(t) * lag.cos(), -amplitude(t) * lag.sin());
    while t < duration {
        let (wa, wb) = (w0 + (w1 - w0) * t / duration, w0 + (w1 - w0) * (t + h) / duration);
        let d = 0.5 * h * (wa + wb);
        theta += d;
        t += h;
        feed(&mut m, theta, h, d);
        if m.revolutions() == seen || !m.ready() {
            continue;
        }
        seen = m.revolutions();
        // The window ends at the keyphasor just passed.
        let end = TAU * (theta / TAU).floor();
        let span = TAU * window as f64;
        let (start, middle) = (end - span, end - 0.5 * span);
        let k = 200_000;
        let (mut re, mut im) = (0.0, 0.0);
        for i in 0..k {
            let u = start + span * (i as f64 + 0.5) / k as f64;
            re += x(u) * u.cos();
            im -= x(u) * u.sin();
        }
        let sum = (re * span / k as f64 / (PI * window as f64), im * span / k as f64 / (PI * window as f64));
        let v = m.indicators().probes[0].axes[0].once();
        let read = (v.amplitude * v.phase.cos(), -v.amplitude * v.phase.sin());
        let size = sum.0.hypot(sum.1);
        near(read.0 - sum.0, 0.0, 1e-5 * size, "the window's sum, real part");
        near(read.1 - sum.1, 0.0, 1e-5 * size, "the window's sum, imaginary part");
        // The stated error: X'' = 2 curve e^{−ip}; X̄ = A e^{ip}.
        let mid = vector(middle);
        let bar = |t: f64| (vector(t).0, -vector(t).1);
        let (e, s) = (bar(end), bar(start));
        let image = (-(e.1 - s.1) / (4.0 * PI * window as f64), (e.0 - s.0) / (4.0 * PI * window as f64));
        // (and the next term of the image, ΔX̄'/(8πn), X̄' = A' e^{ip})
        let slope_at = |t: f64| slope + 2.0 * curve * t;
        let change = (slope_at(end) - slope_at(start)) / (8.0 * PI * window as f64);
        let next = (change * lag.cos(), change * lag.sin());
        let curvature = span * span * 2.0 * curve / 24.0;
        let predicted = (curvature * lag.cos() + image.0 + next.0, -curvature * lag.sin() + image.1 + next.1);
        let error = (read.0 - mid.0, read.1 - mid.1);
        let miss = (error.0 - predicted.0).hypot(error.1 - predicted.1);
        assert!(
            miss < 0.005 * predicted.0.hypot(predicted.1),
            "revolution {seen}: error {error:?} against the stated {predicted:?}"
        );
        checked += 1;
    }
    assert!(checked > 100, "{checked} windows checked");
}

/// A window that is odd, zero or beyond the capacity is refused, as is a
/// sample that does not match the channels.
#[test]
fn bad_windows_and_samples_are_refused() {
    for window in [0, 1, 7, 18] {
        assert!(Mon::new(channels(1), window, AlarmSettings::default(), 0.0).is_err(), "{window}");
    }
    let mut m = Mon::new(channels(1), 2, AlarmSettings::default(), 0.0).unwrap();
    let bad = Sample {
        time_step: 1e-4,
        angle_step: 0.1,
        probes: &[],
        journals: &[[0.0; 2]],
        contacts: &[false],
        lifted: &[false],
    };
    assert!(m.sample(&bad).is_err());
    let nan = Sample { time_step: f64::NAN, probes: &[[0.0; 2]], ..bad };
    assert!(m.sample(&nan).is_err());
    let levels =
        AlarmSettings { direct: DirectLevels::Fixed(Levels { alert: -1.0, danger: 0.0 }), ..Default::default() };
    assert!(Mon::new(channels(1), 2, levels, 0.0).is_err());
}

/// The alarms through a growing then shrinking 1X: alert and danger on
/// after the delay once over their levels, off after the delay once below
/// the dead band, never chattering while the value sits between.
#[test]
fn alarms_follow_the_levels_with_delay_and_dead_band() {
    let settings = AlarmSettings {
        direct: DirectLevels::Fixed(Levels::default()),
        once: Levels { alert: 10e-6, danger: 20e-6 },
        delay: 2,
        hysteresis: 0.1,
    };
    // The 1X amplitude stepped once a revolution: revolution r has a(r).
    let profile =
        [5.0, 5.0, 12.0, 12.0, 12.0, 25.0, 25.0, 25.0, 19.0, 19.0, 19.0, 16.5, 16.5, 16.5, 8.5, 8.5, 8.5, 8.5];
    let speed = 3000.0 * TAU / 60.0;
    let h = TAU / speed / 64.0; // 64 samples a revolution
    let mut m = Mon::new(channels(1), 2, settings, 0.0).unwrap();
    let signal = |theta: f64, r: usize| [profile[r.min(profile.len() - 1)] * 1e-6 * theta.cos(), 0.0];
    let feed = |m: &mut Mon, p: [f64; 2], dt: f64, d: f64| {
        m.sample(&Sample {
            time_step: dt,
            angle_step: d,
            probes: &[p],
            journals: &[[0.0; 2]],
            contacts: &[false],
            lifted: &[false],
        })
        .unwrap()
    };
    feed(&mut m, signal(0.0, 0), 0.0, 0.0);
    // Samples half a step off the keyphasors: revolution r's all read a(r),
    // and its keyphasor is passed by the first sample of the next.
    let mut states = Vec::new();
    let mut last = 0.0;
    for r in 0..=profile.len() {
        for i in 0..64 {
            let theta = TAU * (r as f64 + (i as f64 + 0.5) / 64.0);
            feed(&mut m, signal(theta, r), h, theta - last);
            last = theta;
            if i == 0 && r > 0 {
                let a = m.alarms().probes[0];
                states.push((a.alert(), a.danger()));
            }
        }
    }
    // The window holds two revolutions (its 1X the mean of theirs),
    // updated at each revolution's end. Alert (10 µm, off below 9): the
    // window 8.5 at 2, 12 at 3 and 4 → on at 4 (two in a row). Danger
    // (20 µm, off below 18): 18.5 at 5, 25 at 6 and 7 → on at 7; 22 and
    // 19 (inside the dead band) keep it on; 17.75 at 11, 16.5 at 12 → off
    // at 12. Alert: 12.5 at 14, 8.5 at 15 and 16 → off at 16.
    let want: Vec<(bool, bool)> = (0..profile.len()).map(|r| ((4..16).contains(&r), (7..12).contains(&r))).collect();
    assert_eq!(states, want);
}

/// A monitor saved as bytes mid-run and read into another continues bit
/// for bit (with the simulator's own state); one of another window is
/// read with the revolutions that window holds; a byte form of another
/// capacity, cut short or holding a NaN is refused.
#[test]
fn a_saved_monitor_continues_bit_for_bit() {
    use rotorbed_core::params::RPM;
    use rotorbed_core::{Parameters, Simulator};
    let omega = 3000.0 * RPM;
    let params = Parameters { initial_speed: omega, ..Parameters::default() };
    let mut a = Simulator::new(params).unwrap();
    let mut ma: Monitor<8, 16> = a.monitor(8, AlarmSettings::default()).unwrap();
    a.step_monitored(0.23, omega, &mut ma).unwrap();
    let mut bytes = vec![0; ma.byte_len()];
    ma.write_bytes(&mut bytes).unwrap();
    let state = a.state();
    let mut b = Simulator::new(params).unwrap();
    let mut mb: Monitor<8, 16> = b.monitor(8, AlarmSettings::default()).unwrap();
    b.set_state(state);
    mb.read_bytes(&bytes).unwrap();
    for _ in 0..50 {
        a.step_monitored(0.01, omega, &mut ma).unwrap();
        b.step_monitored(0.01, omega, &mut mb).unwrap();
    }
    assert!(ma.ready());
    assert_eq!(ma.indicators(), mb.indicators());
    assert_eq!(ma.alarms(), mb.alarms());
    assert_eq!(ma.revolutions(), mb.revolutions());
    let mut again = vec![0; mb.byte_len()];
    let mut first = vec![0; ma.byte_len()];
    ma.write_bytes(&mut first).unwrap();
    mb.write_bytes(&mut again).unwrap();
    assert_eq!(first, again, "the same state writes the same bytes");

    // A monitor of another window keeps the last revolutions it holds.
    let mut other: Monitor<8, 16> = b.monitor(4, AlarmSettings::default()).unwrap();
    other.read_bytes(&first).unwrap();
    assert!(other.ready() && other.revolutions() == ma.revolutions());
    let wide: Monitor<8, 32> = b.monitor(8, AlarmSettings::default()).unwrap();
    let mut narrow_bytes = vec![0; wide.byte_len()];
    wide.write_bytes(&mut narrow_bytes).unwrap();
    assert!(mb.read_bytes(&narrow_bytes).is_err(), "another capacity");
    assert!(mb.read_bytes(&bytes[..bytes.len() - 1]).is_err(), "cut short");
    let mut nan = bytes.clone();
    // (the angle, after the header, the kept count and a flag)
    nan[16 + 5..16 + 13].copy_from_slice(&f64::NAN.to_le_bytes());
    let before = mb.indicators();
    assert!(mb.read_bytes(&nan).is_err(), "a NaN");
    assert_eq!(mb.indicators(), before, "a refused form leaves the monitor as it was");
}

/// The indicators piece by piece (a telemetry's: the window's, then each
/// probe's one by one) are those of `indicators()`, to the bit; none
/// before the first whole revolution or for a probe that is not there.
#[test]
fn the_indicators_piece_by_piece_are_the_indicators() {
    let f = |t: f64| Signals {
        probes: vec![
            [2e-6 + 7e-6 * (t - 0.3).cos() + 1e-6 * (0.5 * t).sin(), -4e-6 + 5e-6 * (t + 1.1).sin()],
            [1e-6 * (2.0 * t).cos(), 3e-6 * (3.0 * t - 0.2).cos() + 0.5e-6],
        ],
        journal: [0.3 * CLEARANCE * t.cos(), -0.4 * CLEARANCE],
        contact: t.cos() > 0.8,
        lifted: t.sin() > 0.5,
    };
    let m = run(&f, 3000.0 * TAU / 60.0, 62.5e-6, 0.4, 0.5, 4);
    assert!(m.probe(0).is_none(), "no whole revolution yet");
    for revolutions in [3.2, 11.7] {
        let m = run(&f, 3000.0 * TAU / 60.0, 62.5e-6, 0.4, revolutions, 4);
        let (all, window) = (m.indicators(), m.window_indicators());
        assert_eq!(
            (window.revolutions, window.speed.to_bits(), &window.journals[..], &window.contact[..]),
            (all.revolutions, all.speed.to_bits(), &all.journals[..], &all.contact[..])
        );
        assert_eq!((&window.impacts[..], &window.lift[..]), (&all.impacts[..], &all.lift[..]));
        assert!(window.probes.is_empty());
        for (i, want) in all.probes.iter().enumerate() {
            let p = m.probe(i).expect("a probe's window");
            assert_eq!(p.indicators(), *want, "probe {i}");
            for axis in 0..2 {
                for k in 0..4 {
                    assert_eq!(p.amplitude(axis, k).to_bits(), want.axes[axis].orders[k].amplitude.to_bits());
                }
                assert_eq!(p.direct(axis).to_bits(), want.axes[axis].direct.to_bits());
                assert_eq!(p.gap(axis).to_bits(), want.axes[axis].gap.to_bits());
            }
        }
        assert!(m.probe(all.probes.len()).is_none());
    }
}
