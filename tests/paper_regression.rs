//! The paper rotor's figures do not move: the README's run-up and the
//! validation cases, run now, give bit for bit the outputs recorded in
//! `tests/fixtures/paper-regression.json`.
//!
//! Each case is a fingerprint of its record: a 64-bit FNV-1a hash over the
//! bits of every output at every sample, the sample count, and a few
//! outputs as numbers (so that a miss says by how much). The fixture is the
//! record of the code as it stood when it was written; a change that is
//! meant to move the paper rotor's motion (and says so, with the figures it
//! moves re-measured) writes it again with
//! `ROTORBED_BLESS=1 cargo test --release --test paper_regression`.

use std::path::Path;

use rotorbed::core_model::{exact_core_model, exact_full_core_model};
use rotorbed::full::{rotor_model, FullSimulator};
use rotorbed::rotor::Rotor;
use rotorbed_core::params::{Parameters, RIGID_CASING_TOLERANCE, RPM};
use rotorbed_core::{Outputs, Simulator};

const FIXTURE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/paper-regression.json");

/// The fingerprint of a record of outputs.
#[derive(Default)]
struct Fingerprint {
    hash: u64,
    samples: u64,
    /// Disc 2's x and the drive torque at the last sample, and the largest
    /// rub force met.
    last_disc2_x: f64,
    last_drive_torque: f64,
    max_rub_force: f64,
}

impl Fingerprint {
    fn new() -> Self {
        Self { hash: 0xcbf2_9ce4_8422_2325, ..Self::default() }
    }

    fn add(&mut self, o: &Outputs) {
        for v in o.values() {
            for byte in v.to_bits().to_le_bytes() {
                self.hash ^= byte as u64;
                self.hash = self.hash.wrapping_mul(0x0000_0100_0000_01b3);
            }
        }
        self.samples += 1;
        self.last_disc2_x = o.disc2_x;
        self.last_drive_torque = o.drive_torque;
        self.max_rub_force = self.max_rub_force.max(o.rub_normal_force);
    }

    fn json(&self) -> serde_json::Value {
        serde_json::json!({
            "hash": format!("{:016x}", self.hash),
            "samples": self.samples,
            "last_disc2_x": self.last_disc2_x,
            "last_drive_torque": self.last_drive_torque,
            "max_rub_force": self.max_rub_force,
        })
    }
}

/// Steps `step(interval, speed)` through the record of a run: `settle`
/// samples at the start speed unrecorded, then `samples` recorded, the
/// speed at sample `k` given by `speed(k)`, at 3.2 kHz.
fn record(
    mut step: impl FnMut(f64, f64) -> Outputs,
    settle: usize,
    samples: usize,
    speed: impl Fn(usize) -> f64,
) -> Fingerprint {
    let dt = 1.0 / 3200.0;
    for _ in 0..settle {
        step(dt, speed(0));
    }
    let mut f = Fingerprint::new();
    for k in 1..=samples {
        f.add(&step(dt, speed(k)));
    }
    f
}

/// Where the paper rotor comes from: the core's built-in reduction and
/// parameters, or `rotors/paper.toml` read, reduced and laid out.
#[derive(Clone, Copy, PartialEq)]
enum Source {
    BuiltIn,
    File,
}

/// The paper rotor from its file with the parameters `p` of a case (its
/// rub's casing rigid where `p`'s is).
fn from_file(p: &Parameters) -> Rotor {
    let mut rotor = Rotor::paper();
    rotor.rubs[0].tolerance = p.rub.tolerance;
    rotor
}

fn reduced(p: Parameters, source: Source) -> impl FnMut(f64, f64) -> Outputs {
    let mut sim = match source {
        Source::BuiltIn => Simulator::new(p).expect("builds"),
        Source::File => {
            let m = exact_core_model::<12>(&from_file(&p), &p, (3, 1)).expect("the paper's sizes");
            Simulator::with_layout(m.params, m.rotor, m.layout).expect("builds")
        }
    };
    move |dt, speed| {
        sim.step(dt, speed).expect("steps");
        sim.outputs()
    }
}

/// Every case: the README's run-up (0 → 10000 rpm in 10 s, both faults,
/// the reduced core), and the validation's steady faulted runs at 3000,
/// 4500 and 8000 rpm with either casing (1 s settled, 0.5 s recorded), and
/// the full-order model at 4500 rpm.
fn cases(source: Source) -> Vec<(String, Fingerprint)> {
    let mut out = Vec::new();
    let top = 10000.0 * RPM;
    let n = 32000;
    out.push((
        "runup".to_string(),
        record(reduced(Parameters::default(), source), 0, n, |k| top * k as f64 / n as f64),
    ));
    for casing in ["compliant", "rigid"] {
        for rpm in [3000.0, 4500.0, 8000.0] {
            let mut p = Parameters::default();
            p.initial_speed = rpm * RPM;
            if casing == "rigid" {
                p.rub.tolerance = RIGID_CASING_TOLERANCE;
            }
            out.push((format!("{casing}_{rpm}"), record(reduced(p, source), 3200, 1600, |_| rpm * RPM)));
        }
    }
    let fingerprint = std::thread::Builder::new()
        .stack_size(256 << 20)
        .spawn(move || {
            let mut p = Parameters::default();
            p.initial_speed = 4500.0 * RPM;
            let mut sim = match source {
                Source::BuiltIn => Box::new(FullSimulator::with_model(p, rotor_model()).expect("builds")),
                Source::File => {
                    let m = exact_full_core_model::<50>(&from_file(&p), &p, (3, 1)).expect("the paper's sizes");
                    Box::new(FullSimulator::with_layout(m.params, m.rotor, m.layout).expect("builds"))
                }
            };
            let step = move |dt, speed| {
                sim.step(dt, speed).expect("steps");
                sim.outputs()
            };
            record(step, 1600, 800, |_| 4500.0 * RPM)
        })
        .unwrap()
        .join()
        .unwrap();
    out.push(("full_4500".to_string(), fingerprint));
    out
}

#[test]
fn the_paper_rotors_runs_are_bit_for_bit_those_recorded() {
    check(Source::BuiltIn);
}

/// The same runs of the paper rotor read from `rotors/paper.toml` (its
/// reduction computed afresh, its layout from the file's bearings, pedestal,
/// rub, unbalances and probes) are the recorded ones, bit for bit.
#[test]
fn the_paper_rotor_from_its_file_runs_bit_for_bit_as_recorded() {
    if std::env::var_os("ROTORBED_BLESS").is_some() {
        return;
    }
    check(Source::File);
}

fn check(source: Source) {
    let cases = cases(source);
    let now: serde_json::Map<String, serde_json::Value> = cases.iter().map(|(k, f)| (k.clone(), f.json())).collect();
    if std::env::var_os("ROTORBED_BLESS").is_some() {
        std::fs::create_dir_all(Path::new(FIXTURE).parent().unwrap()).unwrap();
        std::fs::write(FIXTURE, serde_json::to_string_pretty(&now).unwrap() + "\n").unwrap();
        return;
    }
    let text = std::fs::read_to_string(FIXTURE).expect("the fixture: ROTORBED_BLESS=1 writes it");
    let recorded: serde_json::Map<String, serde_json::Value> = serde_json::from_str(&text).unwrap();
    assert_eq!(recorded.keys().collect::<Vec<_>>(), now.keys().collect::<Vec<_>>());
    // The hash and the count decide (the numbers are for people: JSON's
    // decimal floats need not read back to the last bit).
    let mut moved = Vec::new();
    for (name, value) in &now {
        if recorded[name]["hash"] != value["hash"] || recorded[name]["samples"] != value["samples"] {
            moved.push(format!("{name}: now {value}, recorded {}", recorded[name]));
        }
    }
    assert!(moved.is_empty(), "the paper rotor's motion moved:\n{}", moved.join("\n"));
}
