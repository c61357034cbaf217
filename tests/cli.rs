//! `rotorbed simulate`, `sweep` and `runup` through the built binary: the
//! files they write, and one-line errors for bad input.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn rotorbed(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rotorbed")).args(args).output().expect("run rotorbed")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rotorbed-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn assert_png(path: &Path) {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert!(bytes.starts_with(&[0x89, b'P', b'N', b'G', 0x0D, 0x0A, 0x1A, 0x0A]), "{} is not a PNG", path.display());
    // IHDR: width and height.
    let w = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
    let h = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
    assert!(w >= 800 && h >= 600, "{}: {w}×{h}", path.display());
    assert!(bytes.len() > 10_000, "{} is suspiciously small", path.display());
}

#[test]
fn simulate_writes_the_csv_and_the_pictures() {
    let dir = scratch("simulate");
    let out = rotorbed(&[
        "simulate",
        "--speed-rpm",
        "4500",
        "--duration",
        "2",
        "--faults",
        "both",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let csv = std::fs::read_to_string(dir.join("outputs.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for name in [
        "time_s",
        "speed_rpm",
        "disc1_x_m",
        "disc1_y_m",
        "disc2_x_m",
        "disc2_y_m",
        "journal_left_x_m",
        "journal_left_y_m",
        "journal_right_x_m",
        "journal_right_y_m",
        "pedestal_x_m",
        "pedestal_y_m",
        "rub_normal_force_N",
        "rub_contact",
        "rotor_angle_rad",
        "drive_torque_Nm",
    ] {
        assert!(header.contains(&name), "no column {name} in {header:?}");
    }
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect()).collect();
    // 2 s at 3.2 kHz after the default 2 s of settling.
    assert_eq!(rows.len(), 6400);
    assert!(rows.iter().all(|r| r.len() == header.len() && r.iter().all(|v| v.is_finite())));
    assert!((rows[0][0] - (2.0 + 1.0 / 3200.0)).abs() < 1e-6, "first sample at {}", rows[0][0]);
    assert!((rows[6399][0] - 4.0).abs() < 1e-6);
    assert!(rows.iter().all(|r| r[1] == 4500.0));
    for loc in ["disc2", "journal_right"] {
        for kind in ["waveform", "orbit", "spectrum", "poincare"] {
            assert_png(&dir.join(format!("{loc}_{kind}.png")));
        }
    }
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("disc 2") && stdout.contains("right journal"), "{stdout}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn sweep_writes_the_waterfalls_and_the_peaks() {
    let dir = scratch("sweep");
    let out = rotorbed(&[
        "sweep",
        "--from-rpm",
        "500",
        "--to-rpm",
        "1000",
        "--step-rpm",
        "250",
        "--settle",
        "0.5",
        "--record",
        "1",
        "--faults",
        "none",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let csv = std::fs::read_to_string(dir.join("peaks.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for name in
        ["speed_rpm", "disc2_y_half_x_m", "disc2_y_1x_m", "disc2_y_2x_m", "disc2_period_count", "journal_right_x_1x_m"]
    {
        assert!(header.contains(&name), "no column {name} in {header:?}");
    }
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect()).collect();
    assert_eq!(rows.iter().map(|r| r[0]).collect::<Vec<_>>(), [500.0, 750.0, 1000.0]);
    // The healthy rotor this slow is periodic (period 1) at disc 2.
    let period = header.iter().position(|h| *h == "disc2_period").unwrap();
    assert!(rows.iter().all(|r| r[period] == 1.0), "{rows:?}");
    let one_x = header.iter().position(|h| *h == "disc2_y_1x_m").unwrap();
    let half_x = header.iter().position(|h| *h == "disc2_y_half_x_m").unwrap();
    for r in &rows {
        // Healthy rotor well below its first critical speed: unbalance
        // response at 1X, little at ½X.
        assert!(r[one_x] > 1e-6 && r[half_x] < 0.1 * r[one_x], "{r:?}");
    }
    for name in [
        "disc2_x_waterfall",
        "disc2_y_waterfall",
        "journal_right_x_waterfall",
        "journal_right_y_waterfall",
        "disc2_peaks",
        "journal_right_peaks",
        "bifurcation",
    ] {
        assert_png(&dir.join(format!("{name}.png")));
    }
    // One once-per-revolution sample of disc 2 a revolution recorded.
    let bif = std::fs::read_to_string(dir.join("bifurcation.csv")).unwrap();
    let revs = header.iter().position(|h| *h == "disc2_revolutions").unwrap();
    assert_eq!(bif.lines().count() - 1, rows.iter().map(|r| r[revs] as usize).sum::<usize>());
    assert!(bif.starts_with("speed_rpm,disc2_x_m,disc2_y_m\n"));
    // Bands of all four signals; the printed table is the right journal's y.
    let bands = std::fs::read_to_string(dir.join("bands.csv")).unwrap();
    assert!(bands.starts_with("signal,from_rpm,to_rpm,speeds,components,fn1_min_hz,fn1_max_hz\n"));
    for signal in ["disc2_x", "disc2_y", "journal_right_x", "journal_right_y"] {
        let speeds: usize = bands
            .lines()
            .filter(|l| l.starts_with(&format!("{signal},")))
            .map(|l| l.split(',').nth(3).unwrap().parse::<usize>().unwrap())
            .sum();
        assert_eq!(speeds, 3, "{signal}: {bands}");
    }
    // Synchronous response: 1X is present at every speed.
    assert!(bands.lines().skip(1).all(|l| l.split(',').nth(4).unwrap().split(' ').any(|c| c == "fr")), "{bands}");
    let components = std::fs::read_to_string(dir.join("components.csv")).unwrap();
    assert_eq!(components.lines().count(), 1 + 3 * 4);
    assert!(components.lines().next().unwrap().starts_with("speed_rpm,signal,fn1_hz,1/5fr_m,"));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("frequency bands at right journal y") && stdout.contains("500 – 1000"), "{stdout}");
    let _ = std::fs::remove_dir_all(&dir);
}

fn assert_runup_outputs(dir: &Path, samples: usize, to_rpm: f64) {
    let csv = std::fs::read_to_string(dir.join("runup.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header[..2], ["time_s", "speed_rpm"]);
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect()).collect();
    assert_eq!(rows.len(), samples);
    assert!(rows.iter().all(|r| r.len() == header.len() && r.iter().all(|v| v.is_finite())));
    // The speed rises linearly to the end speed.
    let last = rows.last().unwrap();
    assert!((last[1] - to_rpm).abs() < 1e-6, "{}", last[1]);
    let mid = &rows[samples / 2 - 1];
    assert!((mid[1] - to_rpm / 2.0).abs() < 1e-6 * to_rpm, "{}", mid[1]);
    for name in [
        "disc2_x_waterfall",
        "disc2_y_waterfall",
        "journal_right_x_waterfall",
        "journal_right_y_waterfall",
        "disc2_tracks",
        "journal_right_tracks",
        "bode",
        "polar",
        "centreline",
        "full-spectrum",
        "orbits",
    ] {
        assert_png(&dir.join(format!("{name}.png")));
    }
    let monitor = std::fs::read_to_string(dir.join("monitor.csv")).unwrap();
    assert!(monitor.starts_with("time_s,window_revolutions,speed_rpm,disc1_x_gap_m,"), "{}", &monitor[..80]);
    let tracks = std::fs::read_to_string(dir.join("tracks.csv")).unwrap();
    assert!(tracks.starts_with("time_s,speed_rpm,disc2_x_half_x_m,disc2_x_1x_m,disc2_x_2x_m,"));
    assert!(tracks.lines().count() > 5);
    assert!(dir.join("bands.csv").exists() && dir.join("components.csv").exists());
}

/// A short healthy run-up: every sample, the ramp, the pictures; the 1X
/// track grows with speed (unbalance load ∝ Ω²).
#[test]
fn runup_writes_the_csv_waterfalls_and_tracks() {
    let dir = scratch("runup");
    let out =
        rotorbed(&["runup", "--to-rpm", "2400", "--duration", "4", "--faults", "none", "--out", dir.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_runup_outputs(&dir, 12800, 2400.0);
    let tracks = std::fs::read_to_string(dir.join("tracks.csv")).unwrap();
    let one_x: Vec<f64> = tracks.lines().skip(1).map(|l| l.split(',').nth(6).unwrap().parse().unwrap()).collect();
    assert!(one_x.last().unwrap() > &(2.0 * one_x[0]), "{one_x:?}");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("frequency bands at right journal y"), "{stdout}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The main job exactly as `scripts/run` runs it (its default arguments
/// read from the script): the CSV and the waterfalls.
#[test]
fn the_main_job_writes_the_runup_csv_and_its_waterfalls() {
    let script = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/scripts/run")).unwrap();
    let line = script.lines().find(|l| l.starts_with("defaults=(")).expect("scripts/run sets its default arguments");
    let defaults = line.trim_start_matches("defaults=(").trim_end_matches(')');
    let mut args: Vec<String> = defaults.split_whitespace().map(String::from).collect();
    let dir = scratch("main-job");
    let at = args.iter().position(|a| a == "--out").unwrap();
    args[at + 1] = dir.to_str().unwrap().to_string();
    let mut all = vec!["runup".to_string()];
    all.extend(args.iter().cloned());
    let out = rotorbed(&all.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let value = |flag: &str| args[args.iter().position(|a| a == flag).unwrap() + 1].parse::<f64>().unwrap();
    assert_runup_outputs(&dir, (value("--duration") * 3200.0) as usize, value("--to-rpm"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// Runs a bad command line: non-zero exit, no panic, and (for our own
/// errors) one line on stderr naming `needle`.
fn refused(args: &[&str], needle: &str, one_line: bool) {
    let out = rotorbed(args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{args:?} succeeded");
    assert!(!stderr.contains("panicked") && !stderr.contains("backtrace"), "{args:?}: {stderr}");
    assert!(stderr.contains(needle), "{args:?}: {stderr:?} does not name {needle}");
    if one_line {
        assert_eq!(stderr.trim_end().lines().count(), 1, "{args:?}: {stderr:?}");
    }
}

fn cat<'a>(a: &[&'a str], b: &[&'a str]) -> Vec<&'a str> {
    a.iter().chain(b).copied().collect()
}

#[test]
fn bad_input_gets_a_one_line_error() {
    let dir = scratch("bad");
    let out = dir.to_str().unwrap();
    // clap's own message for an unknown value lists the choices.
    refused(
        &cat(&["simulate", "--out", out], &["--speed-rpm", "3000", "--duration", "1", "--faults", "crack"]),
        "crack",
        false,
    );
    refused(&cat(&["simulate", "--out", out], &["--speed-rpm", "3000", "--duration", "-1"]), "--duration", true);
    refused(&cat(&["simulate", "--out", out], &["--speed-rpm", "3000", "--duration", "0"]), "--duration", true);
    refused(&cat(&["simulate", "--out", out], &["--speed-rpm", "NaN", "--duration", "1"]), "--speed-rpm", true);
    refused(
        &cat(&["simulate", "--out", out], &["--speed-rpm", "3000", "--duration", "1", "--sample-rate", "0"]),
        "--sample-rate",
        true,
    );
    refused(
        &cat(&["simulate", "--out", out], &["--speed-rpm", "3000", "--duration", "1", "--settle", "-2"]),
        "--settle",
        true,
    );

    let unknown = dir.join("unknown.toml");
    std::fs::write(&unknown, "[bearing]\nclerance = 3e-4\n").unwrap();
    refused(
        &cat(
            &["simulate", "--out", out],
            &["--speed-rpm", "3000", "--duration", "1", "--params", unknown.to_str().unwrap()],
        ),
        "bearing.clerance",
        true,
    );
    let range = dir.join("range.toml");
    std::fs::write(&range, "bearing.clearance = -3e-4\n").unwrap();
    refused(
        &cat(
            &["simulate", "--out", out],
            &["--speed-rpm", "3000", "--duration", "1", "--params", range.to_str().unwrap()],
        ),
        "bearing.clearance",
        true,
    );
    let missing = dir.join("missing.toml");
    refused(
        &cat(
            &["simulate", "--out", out],
            &["--speed-rpm", "3000", "--duration", "1", "--params", missing.to_str().unwrap()],
        ),
        "missing.toml",
        true,
    );
    let broken = dir.join("broken.toml");
    std::fs::write(&broken, "bearing.clearance = = 1\n").unwrap();
    refused(
        &cat(
            &["simulate", "--out", out],
            &["--speed-rpm", "3000", "--duration", "1", "--params", broken.to_str().unwrap()],
        ),
        "parameter file",
        true,
    );

    refused(
        &cat(&["sweep", "--out", out], &["--from-rpm", "500", "--to-rpm", "1000", "--step-rpm", "0"]),
        "--step-rpm",
        true,
    );
    refused(
        &cat(&["sweep", "--out", out], &["--from-rpm", "500", "--to-rpm", "1000", "--record", "-1"]),
        "--record",
        true,
    );
    refused(&cat(&["sweep", "--out", out], &["--from-rpm", "inf", "--to-rpm", "1000"]), "--from-rpm", true);
    refused(
        &cat(&["sweep", "--out", out], &["--from-rpm", "500", "--to-rpm", "1000", "--band-threshold", "0"]),
        "--band-threshold",
        true,
    );
    refused(&cat(&["runup", "--out", out], &["--to-rpm", "3000", "--duration", "0"]), "--duration", true);
    refused(&cat(&["runup", "--out", out], &["--to-rpm", "nan", "--duration", "1"]), "--to-rpm", true);
    refused(
        &cat(&["runup", "--out", out], &["--to-rpm", "3000", "--duration", "1", "--track-revolutions", "5"]),
        "--track-revolutions",
        true,
    );
    refused(
        &cat(&["runup", "--out", out], &["--to-rpm", "3000", "--duration", "1", "--sample-rate", "90"]),
        "--sample-rate",
        true,
    );
    refused(
        &cat(&["runup", "--out", out], &["--to-rpm", "3000", "--duration", "1", "--window", "5"]),
        "--window",
        true,
    );
    refused(
        &cat(
            &["sweep", "--out", out],
            &["--from-rpm", "500", "--to-rpm", "1000", "--params", unknown.to_str().unwrap()],
        ),
        "bearing.clerance",
        true,
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn reverse_rotation_is_allowed() {
    let dir = scratch("reverse");
    let out = rotorbed(&[
        "simulate",
        "--speed-rpm",
        "-3000",
        "--duration",
        "0.2",
        "--settle",
        "0.1",
        "--faults",
        "none",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_png(&dir.join("disc2_poincare.png"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// `rotorbed validate` as a user runs it: exit status 0 with either casing,
/// and the summary line counts every target met (the targets themselves are
/// asserted one by one in tests/validate.rs).
#[test]
fn validate_exits_zero_with_either_casing() {
    for casing in [&["validate"][..], &["validate", "--casing", "rigid"][..]] {
        let out = rotorbed(casing);
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(out.status.success(), "{casing:?}: {}\n{stdout}", String::from_utf8_lossy(&out.stderr));
        let summary = stdout.lines().last().unwrap_or_default();
        assert!(summary.starts_with("44 checks, 0 missed"), "{casing:?}: {summary}");
        assert_eq!(stdout.lines().filter(|l| l.ends_with("  pass")).count(), 44, "{casing:?}\n{stdout}");
    }
}

/// `rotorbed rotor FILE`: the summary of the paper's rotor and its picture.
#[test]
fn the_rotor_command_summarises_and_draws_a_rotor() {
    let dir = scratch("rotor");
    let out = rotorbed(&["rotor", "rotors/paper.toml", "--out", dir.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    for needle in [
        "24 elements, 25 nodes (1 to 25), 0.860 m",
        "bearing journal_right at node 25",
        "on pedestal pedestal",
        "rub rub at node 19",
        "full-order model: 102 coordinates; nonlinear coordinates: 8",
        "damping: Rayleigh, ξ₁ = 0.02, ξ₂ = 0.02 (reference supports 1e9 N/m)",
        "12 boundary translations + 12 modes",
        ": 26 coordinates",
    ] {
        assert!(text.contains(needle), "`{needle}` not in:\n{text}");
    }
    assert_png(&dir.join("rotor.png"));
    let out = rotorbed(&["rotor", "rotors/three-bearing.toml", "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["nodes"], 21);
    assert_eq!(v["bearings"].as_array().unwrap().len(), 3);
    assert_eq!(v["bearings"][1]["type"], "linear");
    // 3 bearing nodes and one pedestal: (3 + 1) × 2 nonlinear coordinates.
    assert_eq!(v["nonlinear_coordinates"], 8);
}

/// A bad rotor file: exit code 2 and one line naming the file, the line,
/// the element and the field; never a panic.
#[test]
fn a_bad_rotor_file_is_one_line_naming_where_and_what() {
    let dir = scratch("bad-rotor");
    let paper = std::fs::read_to_string("rotors/paper.toml").unwrap();
    let file = dir.join("bad.toml");
    let cases = [
        ("viscosity = 0.04           # Pa·s", "viscosty = 0.04", "[[bearing]] 1 \"journal_left\": `viscosty` is not a field"),
        ("node = 19", "node = 40", "[[rub]] 1 \"rub\": `node` is node 40, which does not exist"),
        ("length = 0.010\nouter_diameter = 0.020\nmaterial = \"steel\"\n\n[[shaft]]\ncount = 5", "length = 40\nouter_diameter = 0.020\nmaterial = \"steel\"\n\n[[shaft]]\ncount = 5", "[[shaft]] 1: `length` is 40: it must be more than 0 and at most 20 m (40 m is out of all proportion for this field: a unit slip?)"),
    ];
    for (from, to, expected) in cases {
        std::fs::write(&file, paper.replacen(from, to, 1)).unwrap();
        for command in [
            vec!["rotor", file.to_str().unwrap()],
            vec!["modes", "--rotor", file.to_str().unwrap(), "--speed-rpm", "3000"],
        ] {
            let out = rotorbed(&command);
            assert_eq!(out.status.code(), Some(2), "{command:?}");
            let err = String::from_utf8_lossy(&out.stderr);
            assert_eq!(err.lines().count(), 1, "{err}");
            assert!(err.contains(&format!("{}:", file.display())), "{err}");
            assert!(err.contains(expected), "`{expected}` not in {err}");
            assert!(!err.contains("panicked"), "{err}");
        }
    }
}

/// `modes --rotor`: any rotor file's modes, and a paper parameter beside
/// a rotor file is refused (the rotor file holds the rotor's values).
#[test]
fn modes_of_a_rotor_file() {
    let out =
        rotorbed(&["modes", "--rotor", "rotors/overhung.toml", "--speed-rpm", "2950", "--model", "full", "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let modes = v["modes"].as_array().unwrap();
    assert!(modes.len() >= 3, "{v}");
    let f: Vec<f64> = modes.iter().map(|m| m["frequency_hz"].as_f64().unwrap()).collect();
    assert!(f.windows(2).all(|w| w[0] <= w[1]), "{f:?}");
    let dir = scratch("rotor-params");
    let params = dir.join("p.toml");
    std::fs::write(&params, "bearing.clearance = 2e-4\n").unwrap();
    let out = rotorbed(&[
        "modes",
        "--rotor",
        "rotors/overhung.toml",
        "--speed-rpm",
        "2950",
        "--params",
        params.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("`bearing.clearance` describes the paper's rotor"));
}

/// `simulate --rotor`: a rotor file's run, its CSV columns named from its
/// probes and rubs, the pictures of every probe.
#[test]
fn simulate_runs_a_rotor_file() {
    let dir = scratch("simulate-rotor");
    let out = rotorbed(&[
        "simulate",
        "--rotor",
        "rotors/three-bearing.toml",
        "--speed-rpm",
        "3000",
        "--duration",
        "0.5",
        "--settle",
        "0.5",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let csv = std::fs::read_to_string(dir.join("outputs.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let expected = [
        "time_s",
        "speed_rpm",
        "wheel1_x_m",
        "wheel1_y_m",
        "wheel2_x_m",
        "wheel2_y_m",
        "middle_x_m",
        "middle_y_m",
        "pedestal_right_x_m",
        "pedestal_right_y_m",
        "rotor_angle_rad",
        "drive_torque_Nm",
    ];
    assert_eq!(header, expected);
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), 1600);
    assert!(rows.iter().flatten().all(|v| v.is_finite()));
    for probe in ["wheel1", "wheel2", "middle", "pedestal_right"] {
        for kind in ["waveform", "orbit", "spectrum", "poincare"] {
            assert_png(&dir.join(format!("{probe}_{kind}.png")));
        }
    }
}

/// `validate --rotor F` exits 0 for every rotor in `rotors/`: its
/// reduction meets the targets that hold for any rotor.
#[test]
fn validate_passes_for_every_rotor_file() {
    let mut files: Vec<_> = std::fs::read_dir("rotors").unwrap().map(|e| e.unwrap().path()).collect();
    files.sort();
    assert!(files.len() >= 5);
    for file in files {
        let out = rotorbed(&["validate", "--rotor", file.to_str().unwrap()]);
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(out.status.success(), "{}: {}\n{text}", file.display(), String::from_utf8_lossy(&out.stderr));
        assert!(text.contains(" 0 missed"), "{}: {text}", file.display());
        for target in ["damped natural frequency", "faults-off 1X", "1X, h against h/2"] {
            assert!(text.contains(target), "{}: no `{target}` check", file.display());
        }
    }
}

/// `simulate --rotor rotors/paper.toml` is `simulate` of the built-in
/// paper rotor: every column the same to the last digit printed (the
/// shortest text that reads back as the same double).
#[test]
fn simulate_of_the_paper_rotor_file_is_the_built_in_run() {
    let (a, b) = (scratch("sim-paper-file"), scratch("sim-paper-built-in"));
    let args = ["--speed-rpm", "3000", "--duration", "0.5", "--settle", "0.5"];
    run_paper_both_ways("simulate", &args, &a, &b);
    // Every output of the built-in run.
    assert_eq!(assert_same_columns(&a, &b, "outputs.csv"), 16);
}

/// `rotorbed fmu` without the prebuilt binaries says where they come from;
/// with a rotor file that is not one, it names the file.
#[test]
fn fmu_errors_name_what_is_missing() {
    let dir = scratch("fmu");
    let out = dir.join("x.fmu");
    let o = rotorbed(&[
        "fmu",
        "--rotor",
        "rotors/overhung.toml",
        "--out",
        out.to_str().unwrap(),
        "--binaries",
        dir.join("none").to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("rotorbed_rotor.so") && err.contains("cargo xtask fmu"), "{err}");
    assert!(!out.exists());
    let o = rotorbed(&["fmu", "--rotor", "Cargo.toml", "--out", out.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("Cargo.toml") && err.lines().count() == 1, "{err}");
}

/// Runs the command `line` (words apart) with `--out dir`; it must succeed.
fn succeeds_into(dir: &Path, line: &str) -> Output {
    let mut args: Vec<&str> = line.split_whitespace().collect();
    args.extend(["--out", dir.to_str().unwrap()]);
    let out = rotorbed(&args);
    assert!(out.status.success(), "{line}: {}", String::from_utf8_lossy(&out.stderr));
    out
}

/// A CSV file as its header and rows of text.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    (header, lines.map(|l| l.split(',').map(String::from).collect()).collect())
}

/// Runs `command` twice, once with `--rotor rotors/paper.toml` into `a`
/// and once built in into `b`.
fn run_paper_both_ways(command: &str, args: &[&str], a: &Path, b: &Path) {
    for (dir, file) in [(a, true), (b, false)] {
        let mut all = vec![command];
        all.extend(args);
        all.extend(["--out", dir.to_str().unwrap()]);
        if file {
            all.extend(["--rotor", "rotors/paper.toml"]);
        }
        let out = rotorbed(&all);
        assert!(out.status.success(), "{all:?}: {}", String::from_utf8_lossy(&out.stderr));
    }
}

/// Every column of the built-in run's `file` in `b` equals the column of
/// the same name in the paper file's run `a` (its probes are named as the
/// built-in outputs: `disc2`, `journal_right`, …), text for text (the
/// shortest text that reads back as the same double); returns how many
/// columns were compared.
fn assert_same_columns(a: &Path, b: &Path, file: &str) -> usize {
    let ((ha, ra), (hb, rb)) = (read_csv(&a.join(file)), read_csv(&b.join(file)));
    assert_eq!(ra.len(), rb.len(), "{file}: rows");
    assert!(!ra.is_empty(), "{file} is empty");
    let mut compared = 0;
    for (j, name) in hb.iter().enumerate() {
        let i = ha.iter().position(|h| h == name).unwrap_or_else(|| panic!("{file}: no {name} in {ha:?}"));
        for (p, q) in ra.iter().zip(&rb) {
            assert_eq!(p[i], q[j], "{file}: {name}");
        }
        compared += 1;
    }
    compared
}

/// `sweep --rotor rotors/paper.toml` is `sweep` of the built-in paper
/// rotor: the peaks, the bifurcation samples and the components of disc 2
/// and the right journal the same to the last digit, faults on.
#[test]
fn sweep_of_the_paper_rotor_file_is_the_built_in_sweep() {
    let (a, b) = (scratch("sweep-paper-file"), scratch("sweep-paper-built-in"));
    let args = ["--from-rpm", "2000", "--to-rpm", "4000", "--step-rpm", "2000", "--settle", "0.2", "--record", "0.3"];
    run_paper_both_ways("sweep", &args, &a, &b);
    assert_eq!(assert_same_columns(&a, &b, "peaks.csv"), 19);
    assert_eq!(assert_same_columns(&a, &b, "bifurcation.csv"), 3);
    // components.csv: one row a speed and signal; the file's rows of disc 2
    // and the right journal are the built-in run's rows.
    let ((_, ra), (hb, rb)) = (read_csv(&a.join("components.csv")), read_csv(&b.join("components.csv")));
    assert!(hb.len() > 10 && rb.len() == 2 * 4 && ra.len() == 2 * 10, "{} {}", rb.len(), ra.len());
    for q in &rb {
        let p = ra.iter().find(|p| p[0] == q[0] && p[1] == q[1]).unwrap_or_else(|| panic!("no {} at {}", q[1], q[0]));
        assert_eq!(p[2..], q[2..], "{} at {} rpm", q[1], q[0]);
    }
    let (_, revs) = read_csv(&a.join("bifurcation.csv"));
    assert!(revs.len() >= 2 * 8, "{} once-per-revolution samples", revs.len());
    for probe in ["disc1", "disc2", "journal_left", "journal_right", "pedestal"] {
        assert_png(&a.join(format!("{probe}_bifurcation.png")));
    }
}

/// `runup --rotor rotors/paper.toml` is `runup` of the built-in paper
/// rotor: every sample and every order track of disc 2 and the right
/// journal the same to the last digit.
#[test]
fn runup_of_the_paper_rotor_file_is_the_built_in_runup() {
    let (a, b) = (scratch("runup-paper-file"), scratch("runup-paper-built-in"));
    let args = ["--from-rpm", "600", "--to-rpm", "1800", "--duration", "0.6", "--track-revolutions", "4"];
    run_paper_both_ways("runup", &args, &a, &b);
    // Every output, faults on.
    assert_eq!(assert_same_columns(&a, &b, "runup.csv"), 16);
    assert_eq!(read_csv(&a.join("runup.csv")).1.len(), 1920);
    assert_eq!(assert_same_columns(&a, &b, "tracks.csv"), 2 + 4 * 3);
}

/// `sweep` and `runup` of `rotors/overhung.toml`: the CSV columns named
/// from its probes and its rub, the pictures of every probe.
#[test]
fn sweep_and_runup_run_a_rotor_file() {
    let probes = ["impeller", "bearing_drive", "bearing_pump"];
    let dir = scratch("sweep-overhung");
    let line =
        "sweep --rotor rotors/overhung.toml --from-rpm 1500 --to-rpm 3000 --step-rpm 1500 --settle 0.3 --record 0.3";
    let out = succeeds_into(&dir, line);
    // The monitor: one row a speed, the probes' columns, its pictures.
    let (monitor_header, monitor_rows) = read_csv(&dir.join("monitor.csv"));
    assert_eq!(monitor_rows.len(), 2);
    assert!(monitor_header.contains(&"impeller_y_1x_m".to_string()), "{monitor_header:?}");
    for name in ["bode", "polar", "centreline"] {
        assert_png(&dir.join(format!("{name}.png")));
    }
    let (header, rows) = read_csv(&dir.join("peaks.csv"));
    let mut expected = vec!["speed_rpm".to_string()];
    for p in probes {
        for axis in ["x", "y"] {
            expected.extend(["half_x", "1x", "2x"].map(|o| format!("{p}_{axis}_{o}_m")));
        }
        expected.extend(["period_count", "revolutions", "period"].map(|c| format!("{p}_{c}")));
    }
    expected.extend(["wear_ring_contact_fraction".into(), "wear_ring_peak_normal_force_N".into()]);
    assert_eq!(header, expected);
    assert_eq!(rows.iter().map(|r| r[0].as_str()).collect::<Vec<_>>(), ["1500", "3000"]);
    let one_x = header.iter().position(|h| h == "impeller_y_1x_m").unwrap();
    for r in &rows {
        let v: Vec<f64> = r.iter().map(|v| v.parse().unwrap()).collect();
        assert!(v.iter().all(|v| v.is_finite()), "{r:?}");
        // The unbalance drives 1X.
        assert!(v[one_x] > 1e-8, "{r:?}");
        assert!((0.0..=1.0).contains(&v[v.len() - 2]), "{r:?}");
    }
    let (bif, _) = read_csv(&dir.join("bifurcation.csv"));
    assert_eq!(bif.len(), 1 + 2 * probes.len());
    for p in probes {
        for name in ["x_waterfall", "y_waterfall", "peaks", "bifurcation"] {
            assert_png(&dir.join(format!("{p}_{name}.png")));
        }
    }
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("frequency bands at bearing_pump y (vertical)"), "{stdout}");

    let dir = scratch("runup-overhung");
    succeeds_into(
        &dir,
        "runup --rotor rotors/overhung.toml --from-rpm 1000 --to-rpm 3000 --duration 0.5 --track-revolutions 4",
    );
    let (header, rows) = read_csv(&dir.join("runup.csv"));
    let mut expected = vec!["time_s".to_string(), "speed_rpm".to_string()];
    for p in probes {
        expected.extend([format!("{p}_x_m"), format!("{p}_y_m")]);
    }
    expected.extend(
        ["wear_ring_normal_force_N", "wear_ring_contact", "rotor_angle_rad", "drive_torque_Nm"].map(String::from),
    );
    assert_eq!(header, expected);
    assert_eq!(rows.len(), 1600);
    let speed = |k: usize| rows[k][1].parse::<f64>().unwrap();
    assert!((speed(799) - 2000.0).abs() < 1e-6 && (speed(1599) - 3000.0).abs() < 1e-6);
    assert!(rows.iter().flatten().all(|v| v.parse::<f64>().unwrap().is_finite()));
    let (tracks, track_rows) = read_csv(&dir.join("tracks.csv"));
    assert_eq!(tracks.len(), 2 + 2 * 3 * probes.len());
    assert!(tracks.contains(&"bearing_drive_y_1x_m".to_string()), "{tracks:?}");
    assert!(!track_rows.is_empty());
    for p in probes {
        for name in ["x_waterfall", "y_waterfall", "tracks"] {
            assert_png(&dir.join(format!("{p}_{name}.png")));
        }
    }
    let (bands, _) = read_csv(&dir.join("bands.csv"));
    assert_eq!(bands[0], "signal");
}

/// With `--rotor`, an option that belongs to the built-in paper rotor is
/// refused in one line (exit code 2), not ignored.
#[test]
fn sweep_and_runup_refuse_paper_options_with_a_rotor_file() {
    let dir = scratch("rotor-refused");
    let out = dir.to_str().unwrap();
    let sweep = ["sweep", "--rotor", "rotors/overhung.toml", "--from-rpm", "1000", "--to-rpm", "2000", "--out", out];
    let runup = ["runup", "--rotor", "rotors/overhung.toml", "--to-rpm", "2000", "--duration", "1", "--out", out];
    for command in [&sweep[..], &runup[..]] {
        for (extra, needle) in [
            (&["--model", "full"][..], "--rotor runs the rotor's reduced model"),
            (&["--bands-at", "disc2-y"][..], "--bands-at names a signal of the built-in paper rotor"),
        ] {
            let args = cat(command, extra);
            refused(&args, needle, true);
            assert_eq!(rotorbed(&args).status.code(), Some(2));
        }
    }
    let params = dir.join("p.toml");
    std::fs::write(&params, "bearing.clearance = 2e-4\n").unwrap();
    refused(
        &cat(&sweep, &["--params", params.to_str().unwrap()]),
        "`bearing.clearance` describes the paper's rotor",
        true,
    );
    let not_a_rotor = ["runup", "--rotor", "Cargo.toml", "--to-rpm", "2000", "--duration", "1", "--out", out];
    refused(&not_a_rotor, "Cargo.toml", true);
    // Refused before any work.
    assert!(!dir.join("peaks.csv").exists() && !dir.join("runup.csv").exists());
}
