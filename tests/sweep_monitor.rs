//! `rotorbed sweep`'s monitor against the offline reader: a short sweep of
//! two speeds writes `monitor.csv`, one row a speed, whose 1X amplitudes
//! equal `signal::order_vector_in_angle_window` over the same window of the
//! same speed's samples (recorded again by `rotorbed simulate`, the same
//! settling and record) within 0.5 %; the monitor's pictures are written.

use std::f64::consts::{PI, TAU};
use std::process::Command;

use rotorbed::signal::{order_vector_in_angle_window, unwrap_angle};

mod common;
use common::csv;

fn rotorbed(args: &[&str]) {
    let out = Command::new(env!("CARGO_BIN_EXE_rotorbed")).args(args).output().unwrap();
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
}

#[test]
fn the_sweep_monitor_reads_the_offline_1x_at_each_speed() {
    let dir = std::env::temp_dir().join(format!("rotorbed-sweep-monitor-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = dir.join("sweep");
    // 0.4 s is a whole number of pairs of revolutions at both speeds, so
    // the sweep records exactly 0.4 s, as `simulate --duration 0.4` does.
    rotorbed(&[
        "sweep",
        "--from-rpm",
        "2400",
        "--to-rpm",
        "3000",
        "--step-rpm",
        "600",
        "--settle",
        "0.3",
        "--record",
        "0.4",
        "--faults",
        "none",
        "--out",
        out.to_str().unwrap(),
    ]);
    for name in ["bode", "polar", "centreline"] {
        let bytes = std::fs::read(out.join(format!("{name}.png"))).unwrap();
        assert!(bytes.starts_with(b"\x89PNG\r\n\x1a\n"), "{name}.png");
    }
    for name in ["full-spectrum", "orbits"] {
        assert!(!out.join(format!("{name}.png")).exists(), "{name}.png is a run-up's picture");
    }
    let (mh, monitor) = csv(&out.join("monitor.csv"));
    let col = |h: &[String], name: &str| h.iter().position(|c| c == name).unwrap_or_else(|| panic!("no {name}"));
    assert_eq!(monitor.len(), 2, "one row a speed");
    let mut checked = 0;
    for (row, speed) in monitor.iter().zip(["2400", "3000"]) {
        assert_eq!(row[col(&mh, "window_revolutions")], 8.0);
        let rpm: f64 = speed.parse().unwrap();
        assert!((row[col(&mh, "speed_rpm")] - rpm).abs() < 0.01, "{}", row[col(&mh, "speed_rpm")]);
        let alone = dir.join(speed);
        let sim = [
            "simulate",
            "--speed-rpm",
            speed,
            "--duration",
            "0.4",
            "--settle",
            "0.3",
            "--faults",
            "none",
            "--out",
            alone.to_str().unwrap(),
        ];
        rotorbed(&sim);
        let (rh, record) = csv(&alone.join("outputs.csv"));
        // The samples up to the row's, the window the 8 revolutions before
        // the last keyphasor.
        let time = row[col(&mh, "time_s")];
        let n = record.iter().position(|r| (r[0] - time).abs() < 1e-7).unwrap() + 1;
        let angle: Vec<f64> = record[..n].iter().map(|r| r[col(&rh, "rotor_angle_rad")]).collect();
        let u = unwrap_angle(&angle);
        let end = TAU * (u[n - 1] / TAU).floor();
        let half = PI * 8.0;
        for probe in ["disc2", "journal_right"] {
            for axis in ["x", "y"] {
                let s: Vec<f64> = record[..n].iter().map(|r| r[col(&rh, &format!("{probe}_{axis}_m"))]).collect();
                let (offline, _) = order_vector_in_angle_window(&u, &s, 1.0, end - half, half).unwrap();
                let online = row[col(&mh, &format!("{probe}_{axis}_1x_m"))];
                assert!(
                    (online - offline).abs() <= 5e-3 * offline,
                    "{speed} rpm, {probe} {axis}: {online:e} against {offline:e}"
                );
                eprintln!("{speed} rpm {probe} {axis}: monitor {online:e}, offline {offline:e}");
                checked += 1;
            }
        }
    }
    assert_eq!(checked, 8);
    let _ = std::fs::remove_dir_all(&dir);
}

/// A speed whose record is shorter than the window gets the largest even
/// window it holds (said on stderr, and in the row's
/// `window_revolutions`): 0.5 s holds 5 revolutions at 600 rpm (a window
/// of 4 after the first, partial one) and 10 at 1200 rpm (the 8 asked).
#[test]
fn a_record_shorter_than_the_window_gets_the_window_it_holds() {
    let dir = std::env::temp_dir().join(format!("rotorbed-sweep-short-{}", std::process::id()));
    let out = Command::new(env!("CARGO_BIN_EXE_rotorbed"))
        .args(["sweep", "--from-rpm", "600", "--to-rpm", "1200", "--step-rpm", "600", "--record", "0.5"])
        .args(["--faults", "none", "--out", dir.to_str().unwrap()])
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{e}");
    assert!(e.contains("600 rpm") && e.contains("a monitor window of 4, not 8"), "{e}");
    let (header, rows) = csv(&dir.join("monitor.csv"));
    let w = header.iter().position(|h| h == "window_revolutions").unwrap();
    assert_eq!(rows.iter().map(|r| r[w]).collect::<Vec<_>>(), [4.0, 8.0]);
    let _ = std::fs::remove_dir_all(&dir);
}
