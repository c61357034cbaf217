//! `rotorbed modes` and `campbell`: whirl directions, gyroscopic splitting,
//! oil whirl, critical speeds, and the JSON the CLI prints.

use rotorbed::cli::campbell::{self, critical_speeds};
use rotorbed::cli::modes::{compute, Args};
use rotorbed::cli::ModelKind;
use rotorbed::full::FullShaft;
use rotorbed::linear::{natural_frequencies_hz, Whirl};

fn args(model: ModelKind, rpm: f64, supports: Option<f64>) -> Args {
    Args { model, speed_rpm: rpm, supports, max_hz: 1500.0, params: None, json: false, rotor: None }
}

/// On stiff supports at speed, each bending pair splits by gyroscopic
/// coupling: the backward mode below, the forward one above, and the split
/// grows with speed (forward stiffens, backward softens).
#[test]
fn gyroscopic_split_puts_backward_below_forward_and_grows_with_speed() {
    for model in [ModelKind::Reduced, ModelKind::Full] {
        let slow = compute(&args(model, 3000.0, Some(1e7))).unwrap();
        let fast = compute(&args(model, 10000.0, Some(1e7))).unwrap();
        assert_eq!(slow.len(), fast.len());
        for (k, pair) in fast.chunks(2).enumerate() {
            assert_eq!(pair[0].whirl, Whirl::Backward, "pair {k}: {pair:?}");
            assert_eq!(pair[1].whirl, Whirl::Forward, "pair {k}: {pair:?}");
            let split_fast = pair[1].frequency_hz - pair[0].frequency_hz;
            let split_slow = slow[2 * k + 1].frequency_hz - slow[2 * k].frequency_hz;
            assert!(split_fast > split_slow && split_slow > 0.0, "pair {k}: {split_slow} then {split_fast}");
        }
    }
}

/// At rest the damped frequencies are the undamped ones of `K φ = ω² M φ`
/// times `sqrt(1 − ζ²)`.
#[test]
fn at_rest_the_damped_frequencies_are_the_undamped_ones() {
    let shaft = FullShaft::new();
    let undamped: Vec<f64> = natural_frequencies_hz(&shaft.mass, &shaft.stiffness_on_supports(1e9))
        .into_iter()
        .filter(|&f| f < 1500.0)
        .collect();
    let damped = compute(&args(ModelKind::Full, 0.0, Some(1e9))).unwrap();
    assert_eq!(undamped.len(), damped.len());
    for (u, d) in undamped.iter().zip(&damped) {
        let expected = u * (1.0 - d.damping_ratio * d.damping_ratio).sqrt();
        // 1e-4: the accuracy of the non-symmetric eigen solver on the full
        // model (2e-5 seen); leaving out sqrt(1 − ζ²) would be 3e-3 off at
        // the fourth bending mode (ζ = 0.077).
        assert!((d.frequency_hz - expected).abs() < 1e-4 * u, "{} vs {expected}", d.frequency_hz);
    }
}

/// On the linearised short-bearing films the rotor has the classic oil-whirl
/// mode: forward, at a little over half the running speed at 3000 rpm, and
/// near-constant in frequency at high speed (the paper's oil whip at
/// 27.5 Hz); full and reduced models agree on it.
#[test]
fn oil_film_gives_a_forward_half_speed_whirl_mode() {
    for model in [ModelKind::Reduced, ModelKind::Full] {
        let m = compute(&args(model, 3000.0, None)).unwrap();
        let whirl = m.iter().find(|m| m.whirl == Whirl::Forward).unwrap();
        let ratio = whirl.frequency_hz / 50.0;
        assert!((0.4..0.6).contains(&ratio), "{model:?}: whirl ratio {ratio}");
        let high = compute(&args(model, 10000.0, None)).unwrap();
        let whip = high.iter().find(|m| m.whirl == Whirl::Forward).unwrap();
        assert!((20.0..35.0).contains(&whip.frequency_hz), "{model:?}: whip at {} Hz", whip.frequency_hz);
    }
}

/// The first critical speed on stiff supports is where the first forward
/// mode (≈ 47.4 Hz, nearly speed-independent there) meets 1X: ≈ 2845 rpm.
#[test]
fn critical_speed_is_where_the_forward_mode_meets_1x() {
    let a = campbell::Args {
        supports: Some(1e9),
        model: ModelKind::Reduced,
        max_rpm: 4000.0,
        step_rpm: 200.0,
        max_hz: 300.0,
        params: None,
        json: false,
        rotor: None,
        out: None,
    };
    let diagram = campbell::diagram(&a).unwrap();
    assert!(diagram.skipped.is_empty());
    let data = diagram.speeds;
    let crit = critical_speeds(&data);
    assert_eq!(crit.len(), 1, "{crit:?}");
    let f = data
        .iter()
        .find(|(rpm, _)| (*rpm - 2800.0).abs() < 1.0)
        .unwrap()
        .1
        .iter()
        .find(|m| m.whirl == Whirl::Forward)
        .unwrap()
        .frequency_hz;
    assert!((crit[0].rpm - 60.0 * f).abs() < 5.0, "{} rpm vs {} Hz", crit[0].rpm, f);
}

/// The CLI's `--json` is one object with the documented keys.
#[test]
fn modes_json_has_the_documented_shape() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_rotorbed"))
        .args(["modes", "--model", "reduced", "--speed-rpm", "3000", "--supports", "1e9", "--json"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["model"], "reduced");
    assert_eq!(v["speed_rpm"], 3000.0);
    assert_eq!(v["supports"], 1e9);
    let modes = v["modes"].as_array().unwrap();
    assert!(!modes.is_empty());
    let mut last = 0.0;
    for m in modes {
        let f = m["frequency_hz"].as_f64().unwrap();
        assert!(f >= last);
        last = f;
        assert!(m["damping_ratio"].as_f64().unwrap() > 0.0);
        assert!(["forward", "backward"].contains(&m["whirl"].as_str().unwrap()));
    }
    let bad = std::process::Command::new(env!("CARGO_BIN_EXE_rotorbed"))
        .args(["modes", "--speed-rpm", "3000", "--supports=-5"])
        .output()
        .unwrap();
    assert!(!bad.status.success());
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(err.contains("--supports") && !err.contains("panicked"), "{err}");
}

/// Free decay in time of the least-damped forward mode, from the nonlinear
/// simulator given a small kick at its static equilibrium (faults off, no
/// unbalance): the peaks of the journal's motion shrink by the logarithmic
/// decrement that `campbell` computes from the linearised films, and come
/// at its frequency. Once with the defaults (decaying) and once with the
/// Rayleigh damping on the stiffness only (α = 0), where the whirl mode
/// grows (negative decrement) at 11000 rpm, above its onset (9905 rpm).
#[test]
fn log_decrement_of_the_whirl_mode_matches_the_free_decay_in_time() {
    use rotorbed::cli::campbell::{least_damped_forward, log_decrement};
    use rotorbed_core::params::{Parameters, RPM};
    use rotorbed_core::Simulator;
    let shaft = FullShaft::new();
    let [w1, w2] = shaft.rayleigh_omega();
    for (rpm, alpha_zero) in [(3000.0, false), (11000.0, true)] {
        let mut p = Parameters::default();
        p.rub.enabled = false;
        p.looseness.enabled = false;
        p.unbalance = 0.0;
        p.initial_speed = rpm * RPM;
        if alpha_zero {
            // ξ(ω) = α/(2ω) + βω/2 with α = 0: ξ1 = ξ2 ω1/ω2.
            p.rayleigh_xi1 = p.rayleigh_xi2 * w1 / w2;
        }
        let mut sim = Simulator::new(p).unwrap();
        let modes = rotorbed::cli::modes::film_modes(&sim, 300.0);
        let whirl = least_damped_forward(&modes).unwrap();
        let x0 = sim.outputs().journal_right_x;
        let mut state = sim.state();
        for i in 0..4 {
            state.kinematics.velocity[i] += 1e-5;
        }
        sim.set_state(state);
        let fs = 20_000.0;
        let d: Vec<f64> = (0..(0.6 * fs) as usize)
            .map(|_| {
                sim.step(1.0 / fs, p.initial_speed).unwrap();
                sim.outputs().journal_right_x - x0
            })
            .collect();
        // Peaks (parabolic through three samples) after the faster modes died.
        let mut peaks = Vec::new();
        for k in (0.2 * fs) as usize..d.len() - 1 {
            if d[k] > d[k - 1] && d[k] >= d[k + 1] {
                let (a, b, c) = (d[k - 1], d[k], d[k + 1]);
                let s = 0.5 * (a - c) / (a - 2.0 * b + c);
                peaks.push(((k as f64 + s) / fs, b - 0.25 * (a - c) * s));
            }
        }
        let n = peaks.len() as f64;
        let (mt, ml) = (peaks.iter().map(|p| p.0).sum::<f64>() / n, peaks.iter().map(|p| p.1.ln()).sum::<f64>() / n);
        let slope = peaks.iter().map(|p| (p.0 - mt) * (p.1.ln() - ml)).sum::<f64>()
            / peaks.iter().map(|p| (p.0 - mt).powi(2)).sum::<f64>();
        let period = (peaks.last().unwrap().0 - peaks[0].0) / (n - 1.0);
        let delta_time = -slope * period;
        let delta_modes = log_decrement(whirl.damping_ratio);
        println!(
            "{rpm} rpm (α = 0: {alpha_zero}): modes δ = {delta_modes:.4} at {:.3} Hz; free decay δ = {delta_time:.4} at {:.3} Hz",
            whirl.frequency_hz,
            1.0 / period
        );
        assert_eq!(delta_modes < 0.0, alpha_zero, "the α = 0 case is the unstable one");
        assert!((delta_time - delta_modes).abs() < 0.03 * delta_modes.abs(), "{delta_time} vs {delta_modes}");
        assert!((1.0 / period - whirl.frequency_hz).abs() < 0.005 * whirl.frequency_hz);
    }
}

/// `campbell` prints the onset of instability and `--json` carries it: with
/// the Rayleigh damping on the stiffness only (α = 0) the whirl mode loses
/// its damping near 9905 rpm, found to 1 rpm whatever the grid's step; with
/// the defaults there is none up to 12000 rpm, and the JSON says so (null).
#[test]
fn campbell_reports_the_onset_of_instability_in_text_and_json() {
    let dir = std::env::temp_dir().join(format!("rotorbed-campbell-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let params = dir.join("alpha0.toml");
    let [w1, w2] = FullShaft::new().rayleigh_omega();
    std::fs::write(&params, format!("rayleigh.xi1 = {}\n", 0.02 * w1 / w2)).unwrap();
    let run = |extra: &[&str]| {
        let out =
            std::process::Command::new(env!("CARGO_BIN_EXE_rotorbed")).arg("campbell").args(extra).output().unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        String::from_utf8(out.stdout).unwrap()
    };
    let p = params.to_str().unwrap();
    let mut onsets = Vec::new();
    for step in ["200", "700"] {
        let v: serde_json::Value =
            serde_json::from_str(&run(&["--params", p, "--max-rpm", "12000", "--step-rpm", step, "--json"])).unwrap();
        let o = &v["onset"];
        let (lo, hi) = (o["bracket_rpm"][0].as_f64().unwrap(), o["bracket_rpm"][1].as_f64().unwrap());
        assert!(hi - lo <= 1.0 && lo <= o["speed_rpm"].as_f64().unwrap());
        assert!((27.0..32.0).contains(&o["frequency_hz"].as_f64().unwrap()), "{o}");
        // Every mode carries its log decrement.
        let m = &v["speeds"][3]["modes"][0];
        let zeta = m["damping_ratio"].as_f64().unwrap();
        assert!((m["log_decrement"].as_f64().unwrap() - campbell::log_decrement(zeta)).abs() < 1e-12);
        onsets.push(o["speed_rpm"].as_f64().unwrap());
    }
    assert!((onsets[0] - onsets[1]).abs() <= 1.0 && (onsets[0] - 9905.0).abs() < 3.0, "{onsets:?}");
    let text = run(&["--params", p, "--max-rpm", "12000", "--out", dir.to_str().unwrap()]);
    assert!(text.contains("onset of instability: 990"), "{text}");
    for f in ["campbell.png", "damping.png", "log_decrement.png", "campbell.csv", "critical_speeds.csv"] {
        assert!(dir.join(f).exists(), "{f}");
    }
    let csv = std::fs::read_to_string(dir.join("campbell.csv")).unwrap();
    assert!(csv.starts_with("speed_rpm,frequency_hz,damping_ratio,log_decrement,whirl"));
    let v: serde_json::Value = serde_json::from_str(&run(&["--max-rpm", "12000", "--json"])).unwrap();
    assert!(v["onset"].is_null() && v["least_damped_forward"].as_array().unwrap().len() == 60, "{}", v["onset"]);
    let _ = std::fs::remove_dir_all(&dir);
}
