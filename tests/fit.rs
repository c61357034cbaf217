//! `rotorbed fit` recovers what made its observations: features and a
//! run-up record computed by rotorbed from known values, noise added, are
//! fitted back from the bounds; two parameters the observations see only
//! together are reported as such; bad observation files are refused by
//! name.

use std::path::Path;
use std::process::Command;

use rotorbed::cli::fit::observations::Observations;
use rotorbed::cli::fit::subject::Subject;
use rotorbed::cli::fit::{features, fit, Fitted};

/// The paper's viscosity free between 0.02 and 0.08 Pa·s, in its logarithm.
const VISCOSITY: &str = r#"
[[free]]
name = "bearing.viscosity"
lower = 0.02
upper = 0.08
scale = "log"
"#;

/// The first two forward modes at 3000 rpm, observed (values set later).
const MODES_AT_3000: &str = r#"
[[feature]]
kind = "natural_frequency"
speed_rpm = 3000
value = 1
[[feature]]
kind = "natural_frequency"
speed_rpm = 3000
mode = 1
value = 1
"#;

/// Standard normal deviates from a fixed seed (a linear congruential
/// generator through Box–Muller): the same noise on every run.
struct Noise(u64);

impl Noise {
    fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    fn normal(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
}

/// Sets each feature's observed value to the model's at `truth` plus
/// `relative × value` times a standard normal deviate, with that as its
/// tolerance.
fn observe(subject: &Subject, obs: &mut Observations, truth: &[f64], relative: f64, noise: &mut Noise) {
    let names: Vec<String> = obs.free.iter().map(|f| f.name.clone()).collect();
    let model = subject.model(&names, truth).unwrap();
    let shared = features::Shared::of(&model, &obs.features);
    for f in &mut obs.features {
        let v = features::value(&model, f, &shared).unwrap();
        f.tolerance = relative * v.abs();
        f.value = v + f.tolerance * noise.normal();
    }
}

/// Each fitted value within `relative` of the truth and within three of
/// its standard errors.
fn assert_recovered(fitted: &Fitted, truth: &[f64], relative: f64) {
    for (j, name) in fitted.problem.names().iter().enumerate() {
        let (got, want) = (fitted.best[j], truth[j]);
        let se = fitted.sensitivity.standard_errors[j].unwrap_or_else(|| panic!("{name} not determined"));
        eprintln!("{name}: fitted {got:e}, truth {want:e}, standard error {se:e} ({:.0} s)", fitted.wall_s);
        assert!((got - want).abs() <= relative * want.abs(), "{name}: fitted {got:e}, truth {want:e}");
        assert!((got - want).abs() <= 3.0 * se, "{name}: fitted {got:e}, truth {want:e}, standard error {se:e}");
    }
}

#[test]
fn features_of_known_values_with_noise_are_fitted_back() {
    let text = VISCOSITY.to_string()
        + r#"
        [[free]]
        name = "bearing.clearance"
        lower = 2e-4
        upper = 4e-4
        [[free]]
        name = "unbalance"
        lower = 5e-5
        upper = 5e-4
        scale = "log"

        "#
        + MODES_AT_3000
        + r#"
        [[feature]]
        kind = "critical_speed"
        mode = 1
        value = 3000
        [[feature]]
        kind = "amplitude"
        speed_rpm = 1200
        channel = "disc2_y_m"
        faults = "none"
        settle = 1.0
        record = 0.5
        value = 1
        [[feature]]
        kind = "amplitude"
        speed_rpm = 1800
        channel = "disc2_x_m"
        faults = "none"
        settle = 1.0
        record = 0.5
        value = 1

        [search]
        particles = 12
        iterations = 8
        local_iterations = 90
    "#;
    let subject = Subject::paper(None).unwrap();
    let mut obs = Observations::from_toml(&text, Path::new(".")).unwrap();
    let truth = [0.052, 2.6e-4, 2.3e-4];
    observe(&subject, &mut obs, &truth, 0.002, &mut Noise(7));
    let fitted = fit(subject, obs, None).unwrap();
    assert_recovered(&fitted, &truth, 0.03);
    assert!(fitted.sensitivity.undetermined.is_empty() && fitted.sensitivity.confounded.is_empty());
    // The residuals at the optimum are of the noise's size, not the bounds'.
    for part in &fitted.parts {
        assert!(part.residuals[0].abs() < 4.0, "{}: residual {}", part.label, part.residuals[0]);
    }
}

#[test]
fn a_rotor_files_element_field_is_fitted_back() {
    let text = String::from(
        r#"
        [[free]]
        name = "journal_right.viscosity"
        lower = 0.01
        upper = 0.1
        scale = "log"
        "#,
    ) + MODES_AT_3000
        + r#"
        [search]
        particles = 6
        iterations = 4
        local_iterations = 30
    "#;
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("rotors/paper.toml");
    let subject = Subject::rotor(&path, None).unwrap();
    let mut obs = Observations::from_toml(&text, Path::new(".")).unwrap();
    let truth = [0.065];
    observe(&subject, &mut obs, &truth, 0.001, &mut Noise(11));
    let fitted = fit(subject, obs, None).unwrap();
    assert_recovered(&fitted, &truth, 0.02);
}

#[test]
fn viscosity_and_bearing_length_which_act_only_as_their_product_are_reported_inseparable() {
    // The short-bearing force of eqs. (10)-(12) scales as σ ∝ η L³ (the
    // diameter fixed): natural frequencies and critical speeds see η L³
    // only, never η and L apart.
    let text = VISCOSITY.to_string()
        + r#"
        [[free]]
        name = "bearing.length"
        lower = 0.008
        upper = 0.0125
        scale = "log"
        "#
        + MODES_AT_3000
        + r#"
        [[feature]]
        kind = "natural_frequency"
        speed_rpm = 5000
        value = 1
        [search]
        particles = 8
        iterations = 5
        local_iterations = 40
    "#;
    let subject = Subject::paper(None).unwrap();
    let mut obs = Observations::from_toml(&text, Path::new(".")).unwrap();
    let truth = [0.05, 0.0105];
    observe(&subject, &mut obs, &truth, 0.0, &mut Noise(1));
    for f in &mut obs.features {
        f.tolerance = 1e-3 * f.value;
    }
    let fitted = fit(subject, obs, None).unwrap();
    let s = &fitted.sensitivity;
    let names = ["bearing.viscosity", "bearing.length"];
    assert!(
        s.undetermined.iter().any(|(_, m)| names.iter().all(|n| m.iter().any(|(name, _)| name == n))),
        "no undetermined direction of both: {:?} (singular values {:?})",
        s.undetermined,
        s.singular_values
    );
    assert!(s.standard_errors.iter().all(Option::is_none));
    // The direction not seen is that of constant η L³: d(ln η) = −3 d(ln L),
    // in the unit cube's coordinates u = ln(p/lower)/ln(upper/lower).
    let (_, members) = &s.undetermined[0];
    let w = |n: &str| members.iter().find(|(name, _)| name == n).unwrap().1;
    let (span_eta, span_l) = ((0.08f64 / 0.02).ln(), (0.0125f64 / 0.008).ln());
    let ratio = (w("bearing.viscosity") * span_eta) / (w("bearing.length") * span_l);
    assert!((ratio + 3.0).abs() < 0.05, "d ln η / d ln L along the unseen direction: {ratio}");
    // What the observations do see, η L³, is recovered.
    let product = |v: &[f64]| v[0] * v[1].powi(3);
    assert!((product(&fitted.best) / product(&truth) - 1.0).abs() < 2e-3, "η L³: {:e}", product(&fitted.best));
}

/// The CSV at `from` with white noise of standard deviation `sigma` added
/// to its `columns`, written to `to`: a measured record.
fn with_noise(from: &Path, columns: &[&str], sigma: f64, mut noise: Noise, to: &Path) {
    let text = std::fs::read_to_string(from).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    let names: Vec<&str> = header.split(',').collect();
    let noisy: Vec<usize> = columns.iter().map(|c| names.iter().position(|h| h == c).unwrap()).collect();
    let mut measured = format!("{header}\n");
    for line in lines {
        let mut cells: Vec<String> = line.split(',').map(str::to_string).collect();
        for &c in &noisy {
            cells[c] = format!("{:e}", cells[c].parse::<f64>().unwrap() + sigma * noise.normal());
        }
        measured.push_str(&cells.join(","));
        measured.push('\n');
    }
    std::fs::write(to, measured).unwrap();
}

fn rotorbed(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_rotorbed")).args(args).output().expect("run rotorbed")
}

#[test]
fn a_runup_record_of_a_perturbed_rotor_with_noise_is_fitted_back() {
    let dir = std::env::temp_dir().join(format!("rotorbed-fit-record-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let truth = [2.0e-4, 0.05];
    std::fs::write(dir.join("truth.toml"), format!("unbalance = {:e}\nbearing.viscosity = {:e}\n", truth[0], truth[1]))
        .unwrap();
    let run = dir.join("run");
    let (truth_file, run_dir) = (dir.join("truth.toml"), run.display().to_string());
    let o = rotorbed(&[
        "runup",
        "--from-rpm",
        "600",
        "--to-rpm",
        "2600",
        "--duration",
        "4",
        "--faults",
        "none",
        "--params",
        truth_file.to_str().unwrap(),
        "--out",
        &run_dir,
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // 5 µm of white noise on disc 2's probes (about 1 % of the 1X at the
    // critical speed), as a measurement would have.
    with_noise(&run.join("runup.csv"), &["disc2_x_m", "disc2_y_m"], 5e-6, Noise(5), &dir.join("measured.csv"));
    std::fs::write(
        dir.join("obs.toml"),
        r#"
        [[free]]
        name = "unbalance"
        lower = 5e-5
        upper = 5e-4
        scale = "log"
        [[free]]
        name = "bearing.viscosity"
        lower = 0.02
        upper = 0.08
        scale = "log"
        [[record]]
        file = "measured.csv"
        channels = ["disc2_x_m", "disc2_y_m"]
        angle_column = "rotor_angle_rad"
        start_s = 0.3
        faults = "none"
        [search]
        particles = 10
        iterations = 5
        local_iterations = 40
        "#,
    )
    .unwrap();
    let out = dir.join("fit");
    let o =
        rotorbed(&["fit", "--observations", dir.join("obs.toml").to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    eprintln!("{}", String::from_utf8_lossy(&o.stdout).lines().last().unwrap_or_default());
    // The fitted parameter file, as every other command reads it.
    let fitted: toml::Table = std::fs::read_to_string(out.join("params.toml")).unwrap().parse().unwrap();
    let value = |k: &str| -> f64 {
        let (table, key) = k.rsplit_once('.').map_or((&fitted, k), |(t, key)| (fitted[t].as_table().unwrap(), key));
        table[key].as_float().unwrap()
    };
    let sensitivity = std::fs::read_to_string(out.join("sensitivity.csv")).unwrap();
    let se = |name: &str| -> f64 {
        let row = sensitivity.lines().find(|l| l.starts_with(&format!("{name},"))).unwrap();
        row.split(',').nth(2).unwrap().parse().unwrap()
    };
    for (name, want) in [("unbalance", truth[0]), ("bearing.viscosity", truth[1])] {
        let got = value(name);
        eprintln!("{name}: fitted {got:e}, truth {want:e}, standard error {:e}", se(name));
        assert!((got - want).abs() <= 0.03 * want, "{name}: fitted {got:e}, truth {want:e}");
        assert!((got - want).abs() <= 3.0 * se(name), "{name}: fitted {got:e}, truth {want:e}, s.e. {:e}", se(name));
    }
    for file in ["report.md", "residuals.csv", "evaluations.csv", "convergence.png"] {
        assert!(out.join(file).is_file(), "{file} written");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_observation_files_are_refused_naming_the_field() {
    let dir = std::env::temp_dir().join(format!("rotorbed-fit-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("short.csv"), "time_s,speed_rpm,disc2_y_m\n0,1000,1e-6\n").unwrap();
    let free = "[[free]]\nname = \"unbalance\"\nlower = 1e-5\nupper = 1e-3\n";
    let feature = "[[feature]]\nkind = \"natural_frequency\"\nspeed_rpm = 3000\nvalue = 26\n";
    let cases: [(String, &str); 14] = [
        (
            format!("{free}[[feature]]\nkind = \"natural_frequency\"\nspeed_rpm = 3000\nvalue = 26\ncolour = 1\n"),
            "colour",
        ),
        ("[[free]]\nname = \"unbalance\"\nupper = 1e-3\n".to_string() + feature, "lower"),
        ("[[free]]\nname = \"unbalance\"\nlower = 1e-3\nupper = 1e-5\n".to_string() + feature, "upper"),
        ("[[free]]\nname = \"unbalance\"\nlower = 0\nupper = 1e-3\nscale = \"log\"\n".to_string() + feature, "scale"),
        ("[[free]]\nname = \"bearing.colour\"\nlower = 0\nupper = 1\n".to_string() + feature, "bearing.colour"),
        (
            "[[free]]\nname = \"solver.time_step\"\nlower = 1e-5\nupper = 1e-4\n".to_string() + feature,
            "solver.time_step",
        ),
        (free.to_string(), "nothing observed"),
        (feature.to_string(), "[[free]]"),
        (format!("{free}[[feature]]\nkind = \"whirl_speed\"\nvalue = 1\n"), "whirl_speed"),
        (format!("{free}[[feature]]\nkind = \"amplitude\"\nspeed_rpm = 3000\nvalue = 1e-4\n"), "channel"),
        (format!("{free}[[feature]]\nkind = \"period\"\nspeed_rpm = 3000\nplace = \"disc2\"\nvalue = 2.5\n"), "value"),
        (format!("{free}[[record]]\nfile = \"none.csv\"\nchannels = [\"disc2_y_m\"]\n"), "none.csv"),
        (format!("{free}[[record]]\nfile = \"short.csv\"\nchannels = [\"disc2_x_m\"]\n"), "disc2_x_m"),
        (
            format!("{free}[[record]]\nfile = \"short.csv\"\nchannels = [\"disc2_y_m\"]\nwindow_revolutions = 3\n"),
            "window_revolutions",
        ),
    ];
    for (i, (text, named)) in cases.iter().enumerate() {
        let path = dir.join(format!("obs{i}.toml"));
        std::fs::write(&path, text).unwrap();
        let o =
            rotorbed(&["fit", "--observations", path.to_str().unwrap(), "--out", dir.join("out").to_str().unwrap()]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "case {i}: {err}");
        assert!(err.contains(named), "case {i}: `{named}` not named in: {err}");
        assert!(!err.contains("panicked"), "case {i}: {err}");
    }
    // A model channel the rotor does not have, named before any run.
    let path = dir.join("channel.toml");
    std::fs::write(
        &path,
        format!("{free}[[record]]\nfile = \"short.csv\"\nchannels = [\"probe_y_m\"]\ncolumns = [\"disc2_y_m\"]\n"),
    )
    .unwrap();
    let o = rotorbed(&["fit", "--observations", path.to_str().unwrap(), "--out", dir.join("out").to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("no channel `probe_y_m`"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

/// The `[[feature]]` value of the paper rotor at its defaults.
fn feature_value(text: &str) -> f64 {
    let free = "[[free]]\nname = \"unbalance\"\nlower = 1e-5\nupper = 1e-3\n";
    let subject = Subject::paper(None).unwrap();
    let obs = Observations::from_toml(&format!("{free}{text}"), Path::new(".")).unwrap();
    let model = subject.model(&["unbalance".into()], &[156e-6]).unwrap();
    let shared = features::Shared::of(&model, &obs.features);
    features::value(&model, &obs.features[0], &shared).unwrap()
}

#[test]
fn steady_run_features_read_what_the_sweep_reads() {
    let dir = std::env::temp_dir().join(format!("rotorbed-fit-sweep-{}", std::process::id()));
    let sweep = |from: &str, to: &str, settle: &str, record: &str, out: &str| -> String {
        let out = dir.join(out);
        let o = rotorbed(&[
            "sweep",
            "--from-rpm",
            from,
            "--to-rpm",
            to,
            "--step-rpm",
            "250",
            "--faults",
            "none",
            "--settle",
            settle,
            "--record",
            record,
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        std::fs::read_to_string(out.join("bands.csv")).unwrap()
            + &std::fs::read_to_string(out.join("peaks.csv")).unwrap()
    };
    // The ½X whirl band's start (2425 rpm on a 25 rpm grid, docs/paper.md):
    // absent at 2250 rpm, present at 2500 and 2750 in the sweep's bands.
    let bands = sweep("2250", "2750", "2", "1", "whirl");
    let row = |signal: &str, from: &str| {
        bands.lines().find(|l| l.starts_with(&format!("{signal},{from},"))).unwrap().to_string()
    };
    assert!(!row("journal_right_y", "2250").contains("1/2fr") && row("journal_right_y", "2500").contains("1/2fr"));
    let onset = feature_value(
        "[[feature]]\nkind = \"appears\"\ncomponent = \"half_x\"\nchannel = \"journal_right_y_m\"\nfrom_rpm = 2250\nto_rpm = 2750\nstep_rpm = 250\nfaults = \"none\"\nsettle = 2\nrecord = 1\nvalue = 2400\n",
    );
    assert_eq!(onset, 2375.0);
    // The motion's period at 2250 and 2500 rpm: the sweep's `disc2_period`.
    for (rpm, period) in [("2250", 1.0), ("2500", 2.0)] {
        let peaks = bands.lines().find(|l| l.starts_with(&format!("{rpm},"))).unwrap();
        let swept: f64 = peaks.split(',').nth(9).unwrap().parse().unwrap();
        assert_eq!(swept, period, "the sweep's period at {rpm} rpm");
        let got = feature_value(&format!(
            "[[feature]]\nkind = \"period\"\nspeed_rpm = {rpm}\nplace = \"disc2\"\nfaults = \"none\"\nsettle = 2\nrecord = 1\nvalue = 1\n"
        ));
        assert_eq!(got, period, "period at {rpm} rpm");
    }
    // The whip at 5000 rpm: fn1 of the sweep's bands, within its 0.5 Hz bins.
    let whip = sweep("5000", "5000", "4", "2", "whip");
    let fn1: f64 =
        whip.lines().find(|l| l.starts_with("disc2_y,")).unwrap().split(',').nth(5).unwrap().parse().unwrap();
    let got = feature_value(
        "[[feature]]\nkind = \"natural_peak\"\nspeed_rpm = 5000\nchannel = \"disc2_y_m\"\nfaults = \"none\"\nsettle = 4\nrecord = 2\nvalue = 30\n",
    );
    assert!((got - fn1).abs() <= 0.5, "fn1 {got} Hz, the sweep's {fn1} Hz");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_steady_records_spectrum_is_fitted_back() {
    let dir = std::env::temp_dir().join(format!("rotorbed-fit-spectrum-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let truth = 1.9e-4;
    std::fs::write(dir.join("truth.toml"), format!("unbalance = {truth:e}\n")).unwrap();
    let sim = dir.join("sim");
    let o = rotorbed(&[
        "simulate",
        "--speed-rpm",
        "2000",
        "--duration",
        "1",
        "--settle",
        "1",
        "--faults",
        "none",
        "--params",
        dir.join("truth.toml").to_str().unwrap(),
        "--out",
        sim.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // 2 µm of white noise on disc 2's y.
    with_noise(&sim.join("outputs.csv"), &["disc2_y_m"], 2e-6, Noise(9), &dir.join("measured.csv"));
    let obs = format!(
        "[[free]]\nname = \"unbalance\"\nlower = 5e-5\nupper = 5e-4\nscale = \"log\"\n\
         [[record]]\nfile = \"{}\"\nchannels = [\"disc2_y_m\"]\nquantity = \"spectrum\"\nmax_hz = 120\nsettle = 1\nfaults = \"none\"\n\
         [search]\nparticles = 6\niterations = 3\nlocal_iterations = 20\n",
        dir.join("measured.csv").display()
    );
    let subject = Subject::paper(None).unwrap();
    let fitted = fit(subject, Observations::from_toml(&obs, Path::new("/")).unwrap(), None).unwrap();
    assert_recovered(&fitted, &[truth], 0.01);
    std::fs::remove_dir_all(&dir).ok();
}

/// The observations file shown in docs/fit.md reads as it says: every field
/// it lists is one the reader knows.
#[test]
fn the_observations_file_of_the_docs_reads() {
    let doc = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/fit.md")).unwrap();
    let block = doc.split("```toml\n").nth(1).and_then(|b| b.split("```").next()).expect("a toml block");
    let obs = Observations::from_toml(block, Path::new(".")).unwrap();
    assert_eq!((obs.free.len(), obs.features.len(), obs.records.len()), (1, 1, 1));
    let r = &obs.records[0];
    assert_eq!((r.window_revolutions, r.tolerance, r.max_hz), (8, Some(5e-6), Some(150.0)));
    assert_eq!((obs.search.particles, obs.search.local_iterations), (16, 120));
}

/// The onset features find the onset `rotorbed campbell` brackets, and its
/// frequency; both read from one search.
#[test]
fn the_onset_features_read_what_campbell_brackets() {
    let o = rotorbed(&["campbell", "--max-rpm", "20000", "--step-rpm", "100", "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let campbell: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let bracket: Vec<f64> =
        campbell["onset"]["bracket_rpm"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
    let grid = "max_rpm = 20000\nstep_rpm = 500\n";
    let rpm = feature_value(&format!("[[feature]]\nkind = \"stability_onset\"\nvalue = 14000\n{grid}"));
    assert!(bracket[0] <= rpm && rpm <= bracket[1], "onset {rpm} rpm, campbell's bracket {bracket:?}");
    let hz = feature_value(&format!("[[feature]]\nkind = \"onset_frequency\"\nvalue = 60\n{grid}"));
    let want = campbell["onset"]["frequency_hz"].as_f64().unwrap();
    assert!((hz - want).abs() < 0.05, "{hz} Hz, campbell's {want} Hz");
}
