//! A linear bearing's coefficient table as the core's time step reads it
//! (`rotorbed_core::layout::coefficients_in`, no heap) and as the linear
//! analyses do (`rotor::BearingLaw::coefficients_at`): one rule each of the
//! rotor file's three, inside the table, between its rows and beyond both
//! ends; and ROSS's own evaluation of its tables (the fixtures' info files).

use std::path::{Path, PathBuf};
use std::process::Command;

use rotorbed::rotor::{BearingLaw, Coefficients, Interpolation, Rotor};
use rotorbed_core::layout::{self, coefficients_in};

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/ross").join(name)
}

/// The core's rule of a rotor file's, as `core_model` gives it.
fn core_rule(rule: Interpolation) -> layout::Interpolation {
    match rule {
        Interpolation::Linear => layout::Interpolation::Linear,
        Interpolation::RossLinear => layout::Interpolation::LinearExtended,
        Interpolation::RossPchip => layout::Interpolation::Pchip,
    }
}

fn rows(table: &[Coefficients]) -> Vec<layout::Coefficients> {
    table.iter().map(|c| layout::Coefficients { speed: c.speed, stiffness: c.stiffness, damping: c.damping }).collect()
}

fn entries(k: [[f64; 2]; 2], c: [[f64; 2]; 2]) -> [f64; 8] {
    [k[0][0], k[0][1], k[1][0], k[1][1], c[0][0], c[0][1], c[1][0], c[1][1]]
}

/// Speeds at which to read a table: 500 to 1e-3 rad/s below it, every
/// row and five points between every two, 1e-3 to 2000 rad/s above it.
fn probes(table: &[Coefficients]) -> Vec<f64> {
    let (lo, hi) = (table[0].speed, table[table.len() - 1].speed);
    let mut s = vec![lo - 500.0, lo - 100.0, lo - 10.0, lo - 1e-3, hi + 1e-3, hi + 1.0, hi + 300.0, hi + 2000.0];
    for w in table.windows(2) {
        let (a, b) = (w[0].speed, w[1].speed);
        s.push(a);
        s.extend([0.1, 1.0 / 3.0, 0.5, 0.77, 0.99].map(|t| a + t * (b - a)));
    }
    s.push(hi);
    s
}

/// Tables to read: the tapered ROSS fixture's two (6 rows against speed,
/// 5 against frequency), one of two rows, and one whose coefficients rise
/// and fall (the pchip's zero slopes at a turn and its bounded end slopes).
fn tables() -> Vec<Vec<Coefficients>> {
    let rotor = Rotor::from_file(&fixture("tapered_three_bearing.toml")).unwrap();
    let mut tables: Vec<Vec<Coefficients>> = rotor
        .bearings
        .iter()
        .filter_map(|b| match &b.law {
            BearingLaw::Linear { table, .. } if table.len() > 1 => Some(table.clone()),
            _ => None,
        })
        .collect();
    assert_eq!(tables.iter().map(Vec::len).collect::<Vec<_>>(), [6, 5]);
    let row = |speed: f64, k: f64, c: f64| Coefficients {
        speed,
        stiffness: [[k, 0.3 * k], [-0.2 * k * k / 1e7, 2.0 * k]],
        damping: [[c, -c / 3.0], [c * c / 1e4, 0.5 * c]],
    };
    tables.push(vec![row(100.0, 1e7, 2e3), row(400.0, 2e7, 1e3)]);
    tables.push(vec![
        row(0.0, 1e7, 1e3),
        row(50.0, 3e7, 1.2e3),
        row(200.0, 2e7, 5e3),
        row(260.0, 2.1e7, 4e3),
        row(700.0, 0.5e7, 4e3),
    ]);
    tables
}

/// At 15 speeds or more a table (inside it, between its rows, beyond both
/// ends), for each rule, the core's K and C are the linear analyses' to
/// 1e-12 of the entry's largest value in the table.
#[test]
fn the_core_reads_a_table_by_the_files_rule_as_the_linear_analyses_do() {
    for table in tables() {
        let speeds = probes(&table);
        assert!(speeds.len() >= 15, "{}", speeds.len());
        let scale: Vec<f64> = (0..8)
            .map(|e| table.iter().map(|c| entries(c.stiffness, c.damping)[e].abs()).fold(0.0, f64::max))
            .collect();
        for rule in [Interpolation::Linear, Interpolation::RossLinear, Interpolation::RossPchip] {
            let law = BearingLaw::Linear { table: table.clone(), interpolation: rule };
            let core_rows = rows(&table);
            let mut beyond = 0.0f64;
            for &speed in &speeds {
                let want = law.coefficients_at(speed).unwrap();
                let got = coefficients_in(&core_rows, core_rule(rule), speed);
                let (want, got) = (entries(want.stiffness, want.damping), entries(got.stiffness, got.damping));
                for e in 0..8 {
                    assert!(
                        (got[e] - want[e]).abs() <= 1e-12 * scale[e],
                        "{rule:?}, {} rows, entry {e} at {speed} rad/s: core {}, linear analyses {}",
                        table.len(),
                        got[e],
                        want[e]
                    );
                }
                if speed > table[table.len() - 1].speed {
                    let last = entries(table[table.len() - 1].stiffness, table[table.len() - 1].damping);
                    beyond = beyond.max((0..8).map(|e| (got[e] - last[e]).abs()).fold(0.0, f64::max));
                }
            }
            // Held beyond the table by "linear" alone: the rules differ there.
            assert_eq!(beyond == 0.0, rule == Interpolation::Linear, "{rule:?}: {beyond}");
        }
    }
}

/// The core's coefficients of the imported tapered rotor's bearings, at
/// every speed ROSS evaluated them (inside, between the points, beyond the
/// ends), are ROSS's (`bearing.K(speed)`, `bearing.C(speed)`) to 1e-9.
#[test]
fn the_cores_coefficients_are_rosss() {
    let rotor = Rotor::from_file(&fixture("tapered_three_bearing.toml")).unwrap();
    let info: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(fixture("tapered_three_bearing.info.json")).unwrap()).unwrap();
    let mut checked = 0;
    for (b, ross) in rotor.bearings.iter().zip(info["bearing_elements"].as_array().unwrap()) {
        let BearingLaw::Linear { table, interpolation } = &b.law else { panic!("{} is linear", b.name) };
        for row in ross["evaluated"]["rows"].as_array().unwrap() {
            let speed = row["speed"].as_f64().unwrap();
            let c = coefficients_in(&rows(table), core_rule(*interpolation), speed);
            let names = ["kxx", "kxy", "kyx", "kyy", "cxx", "cxy", "cyx", "cyy"];
            for (name, got) in names.iter().zip(entries(c.stiffness, c.damping)) {
                let want = row[*name].as_f64().unwrap();
                assert!(
                    (got - want).abs() <= 1e-9 * want.abs().max(1.0),
                    "{} {name} at {speed}: {got}, ROSS {want}",
                    b.name
                );
                checked += 1;
            }
        }
    }
    assert!(checked >= 100, "{checked}");
}

/// The tapered ROSS rotor (11 rows of coefficients in all) simulates: its
/// tables fit the core's capacity of 16.
#[test]
fn a_rotor_of_eleven_rows_of_coefficients_simulates() {
    let dir = std::env::temp_dir().join(format!("rotorbed-tables-{}", std::process::id()));
    let o = Command::new(env!("CARGO_BIN_EXE_rotorbed"))
        .args(["simulate", "--rotor", fixture("tapered_three_bearing.toml").to_str().unwrap()])
        .args(["--speed-rpm", "9000", "--duration", "0.05", "--settle", "0.05", "--out", dir.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(dir.join("outputs.csv")).unwrap();
    assert!(csv.lines().count() > 10);
    const { assert!(layout::Capacities::FULL.coefficients == 16 && layout::Capacities::COMPACT.coefficients == 1) };
    let _ = std::fs::remove_dir_all(&dir);
}
