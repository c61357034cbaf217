//! `rotorbed runup`'s monitor against the offline reader: a short run at a
//! steady speed writes `monitor.csv`, whose last 1X amplitudes equal
//! `signal::order_vector_in_angle_window` of the same run's recorded
//! samples over the same window within 0.5 %; every picture is written.

use std::f64::consts::{PI, TAU};
use std::process::Command;

use rotorbed::signal::{order_vector_in_angle_window, unwrap_angle};

mod common;
use common::csv;

#[test]
fn the_runup_monitor_reads_the_offline_1x_and_draws_every_picture() {
    let dir = std::env::temp_dir().join(format!("rotorbed-runup-monitor-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = Command::new(env!("CARGO_BIN_EXE_rotorbed"))
        .args(["runup", "--from-rpm", "3000", "--to-rpm", "3000", "--duration", "0.4", "--settle", "0.5"])
        .args(["--faults", "none", "--orbit-rpm", "3000", "--out", dir.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    for name in ["bode", "polar", "centreline", "full-spectrum", "orbits"] {
        let bytes = std::fs::read(dir.join(format!("{name}.png"))).unwrap();
        assert!(bytes.starts_with(b"\x89PNG\r\n\x1a\n"), "{name}.png");
    }
    let (mh, monitor) = csv(&dir.join("monitor.csv"));
    let (rh, record) = csv(&dir.join("runup.csv"));
    let col = |h: &[String], name: &str| h.iter().position(|c| c == name).unwrap_or_else(|| panic!("no {name}"));
    let last = monitor.last().unwrap();
    assert_eq!(last[col(&mh, "window_revolutions")], 8.0);
    assert!((last[col(&mh, "speed_rpm")] - 3000.0).abs() < 0.01, "{}", last[col(&mh, "speed_rpm")]);
    // The recorded samples up to the row's, the window the 8 revolutions
    // before the last keyphasor.
    let time = last[col(&mh, "time_s")];
    let n = record.iter().position(|r| (r[0] - time).abs() < 1e-7).unwrap() + 1;
    let angle: Vec<f64> = record[..n].iter().map(|r| r[col(&rh, "rotor_angle_rad")]).collect();
    let u = unwrap_angle(&angle);
    let end = TAU * (u[n - 1] / TAU).floor();
    let half = PI * 8.0;
    let mut checked = 0;
    for (probe, signal) in [("disc2", "disc2"), ("journal_right", "journal_right")] {
        for axis in ["x", "y"] {
            let s: Vec<f64> = record[..n].iter().map(|r| r[col(&rh, &format!("{signal}_{axis}_m"))]).collect();
            let (offline, _) = order_vector_in_angle_window(&u, &s, 1.0, end - half, half).unwrap();
            let online = last[col(&mh, &format!("{probe}_{axis}_1x_m"))];
            assert!((online - offline).abs() <= 5e-3 * offline, "{probe} {axis}: {online:e} against {offline:e}");
            checked += 1;
        }
    }
    assert_eq!(checked, 4);
    let _ = std::fs::remove_dir_all(&dir);
}
