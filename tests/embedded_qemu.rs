//! The core on a microcontroller gives the host's numbers, bit for bit.
//!
//! Builds the firmware of `embedded/` for the Cortex-M4F (soft double
//! precision) and for the Cortex-M7 with the double-precision FPU, runs each
//! on its QEMU board (`mps2-an386`, `mps2-an500`) with semihosting, and
//! compares every printed output (f64 bit patterns) and the final state
//! bytes with the host core stepped with the same inputs.
//!
//! Needs `qemu-system-arm` and the rustup target `thumbv7em-none-eabihf`
//! (`scripts/setup` installs both). `scripts/test` sets
//! `ROTORBED_REQUIRE_QEMU=1`, which makes the test fail when they are
//! missing; without it (a plain `cargo test` on a machine without QEMU) the
//! test says that it skipped and passes.

use std::path::{Path, PathBuf};
use std::process::Command;

use rotorbed::core_model::{image, ImageSizes};
use rotorbed::rotor::Rotor;
use rotorbed_core::image::Image;
use rotorbed_core::{Outputs, Parameters, RotorModel, Simulator, State};

struct Variant {
    name: &'static str,
    machine: &'static str,
    cpu: &'static str,
    /// Extra rustflags (merged with embedded/.cargo/config.toml's).
    rustflags: &'static [&'static str],
    /// Cargo profile of embedded/Cargo.toml.
    profile: &'static str,
    target_dir: &'static str,
    /// SCB CPUID with the revision nibble masked.
    cpuid: u32,
}

const VARIANTS: [Variant; 2] = [
    Variant {
        name: "Cortex-M4F (mps2-an386)",
        machine: "mps2-an386",
        cpu: "cortex-m4",
        rustflags: &[],
        profile: "release",
        target_dir: "target",
        cpuid: 0x410f_c240,
    },
    Variant {
        name: "Cortex-M7 with FPv5-D16 (mps2-an500)",
        machine: "mps2-an500",
        cpu: "cortex-m7",
        rustflags: &["-C", "target-cpu=cortex-m7", "-C", "target-feature=+fp-armv8d16"],
        profile: "m7",
        target_dir: "target/m7",
        cpuid: 0x410f_c270,
    },
];

fn embedded_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("embedded")
}

fn have(cmd: &str, arg: &str) -> bool {
    Command::new(cmd).arg(arg).output().map(|o| o.status.success()).unwrap_or(false)
}

fn have_target() -> bool {
    Command::new("rustup")
        .args(["target", "list", "--installed"])
        .output()
        .map(|o| String::from_utf8_lossy(&o.stdout).lines().any(|l| l.trim() == "thumbv7em-none-eabihf"))
        .unwrap_or(false)
}

/// Builds the firmware of `v` (its profile) for the model image `image`
/// (`None`: the paper rotor); its ELF.
fn build(v: &Variant, image: Option<&Path>) -> PathBuf {
    let dir = embedded_dir();
    let mut cmd = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()));
    match image {
        Some(path) => cmd.env("ROTORBED_IMAGE", path),
        None => cmd.env_remove("ROTORBED_IMAGE"),
    };
    // From embedded/ so that its .cargo/config.toml (target, link script) applies.
    cmd.current_dir(&dir).args(["build", "--profile", v.profile, "--target-dir", v.target_dir]);
    if !v.rustflags.is_empty() {
        let flags: Vec<String> = v.rustflags.iter().map(|f| format!("{f:?}")).collect();
        cmd.args(["--config", &format!("target.thumbv7em-none-eabihf.rustflags=[{}]", flags.join(","))]);
    }
    for var in
        ["RUSTFLAGS", "CARGO_ENCODED_RUSTFLAGS", "CARGO_BUILD_TARGET", "CARGO_TARGET_DIR", "CARGO_BUILD_RUSTFLAGS"]
    {
        cmd.env_remove(var);
    }
    let status = cmd.status().expect("run cargo for the firmware");
    assert!(status.success(), "building the firmware for {} failed", v.name);
    dir.join(v.target_dir).join("thumbv7em-none-eabihf").join(v.profile).join("rotorbed-embedded")
}

fn run_qemu(v: &Variant, elf: &Path) -> String {
    let out = Command::new("timeout")
        .arg("600")
        .arg("qemu-system-arm")
        .args(["-machine", v.machine, "-cpu", v.cpu, "-nographic", "-monitor", "none", "-serial", "none"])
        .args(["-semihosting-config", "enable=on,target=native"])
        .args(["-icount", "shift=0,align=off,sleep=off"])
        .arg("-kernel")
        .arg(elf)
        .output()
        .expect("run qemu-system-arm");
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    let tail: Vec<&str> = stdout.lines().rev().take(5).collect();
    assert!(
        out.status.success(),
        "firmware on {} exited with {:?}; last lines: {:?}; stderr: {}",
        v.name,
        out.status,
        tail,
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.lines().any(|l| l == "end ok"), "firmware on {} did not end ok: {:?}", v.name, tail);
    stdout
}

fn bits(s: &str) -> u64 {
    u64::from_str_radix(s, 16).unwrap_or_else(|_| panic!("not a bit pattern: {s}"))
}

fn output_bits(o: &Outputs) -> Vec<String> {
    o.values().iter().map(|x| format!("{:016x}", x.to_bits())).collect()
}

/// Replays the firmware's runs on the host; the number of values compared.
fn compare(v: &Variant, text: &str) -> usize {
    let mut h = None;
    let mut sim: Option<(String, Simulator, u32)> = None;
    let mut compared = 0;
    let mut runs = 0;
    for line in text.lines() {
        let w: Vec<&str> = line.split_whitespace().collect();
        match w.first().copied() {
            Some("cpuid") => {
                let id = bits(w[1]) as u32;
                assert_eq!(id & 0xff00_fff0, v.cpuid & 0xff00_fff0, "{}: ran on CPUID {id:#x}", v.name);
            }
            Some("h") => {
                let step = f64::from_bits(bits(w[1]));
                assert_eq!(
                    step.to_bits(),
                    Parameters::default().solver.time_step.to_bits(),
                    "h is the default internal step"
                );
                h = Some(step);
            }
            Some("run") => {
                let params = Parameters { initial_speed: f64::from_bits(bits(w[2])), ..Parameters::default() };
                sim = Some((w[1].to_string(), Simulator::new(params).expect("host simulator"), 0));
                runs += 1;
            }
            Some("start") => {
                let (name, s, _) = sim.as_mut().expect("start before a run line");
                assert_eq!(w[1], name, "start state of another run");
                let bytes: Vec<u8> = (0..w[2].len() / 2).map(|i| bits(&w[2][2 * i..2 * i + 2]) as u8).collect();
                s.set_state(State::from_bytes(&bytes).expect("a state"));
            }
            Some("o") => {
                let (name, s, k) = sim.as_mut().expect("outputs before a run line");
                assert_eq!(w[1], name, "outputs of another run");
                let kk: u32 = w[2].parse().unwrap();
                if kk > 0 {
                    assert_eq!(kk, *k + 1, "{name}: steps out of order");
                    s.step(h.expect("h line"), f64::from_bits(bits(w[3]))).expect("host step");
                }
                *k = kk;
                let host = output_bits(&s.outputs());
                for (i, (got, want)) in w[4..].iter().zip(host.iter()).enumerate() {
                    assert_eq!(
                        got,
                        want,
                        "{}: run {name}, step {kk}, {}: target {got}, host {want}",
                        v.name,
                        Outputs::NAMES[i]
                    );
                }
                assert_eq!(w.len() - 4, Outputs::NAMES.len(), "{name}: a line of outputs has {} values", w.len() - 4);
                compared += Outputs::NAMES.len();
            }
            Some("state") => {
                let (name, s, _) = sim.as_ref().expect("state before a run line");
                assert_eq!(w[1], name);
                let host: String = s.state().to_bytes().iter().map(|b| format!("{b:02x}")).collect();
                assert_eq!(w[2], host, "{}: run {name}: final state bytes differ", v.name);
                compared += 1;
            }
            Some("error") | Some("panic") => panic!("{}: firmware reported: {line}", v.name),
            _ => {}
        }
    }
    assert_eq!(runs, 7, "{}: expected 7 runs", v.name);
    compared
}

#[test]
fn firmware_on_qemu_matches_host_bit_for_bit() {
    let required = std::env::var("ROTORBED_REQUIRE_QEMU").is_ok_and(|v| v == "1");
    if !(have("qemu-system-arm", "--version") && have_target()) {
        assert!(!required, "ROTORBED_REQUIRE_QEMU=1 but qemu-system-arm or the thumbv7em-none-eabihf target is missing (run scripts/setup)");
        eprintln!(
            "SKIPPED firmware_on_qemu_matches_host_bit_for_bit: no qemu-system-arm or thumbv7em-none-eabihf target"
        );
        return;
    }
    for v in &VARIANTS {
        let elf = build(v, None);
        let text = run_qemu(v, &elf);
        let n = compare(v, &text);
        for line in
            text.lines().filter(|l| l.starts_with("ticks") || l.starts_with("stack") || l.starts_with("calibrate"))
        {
            eprintln!("{}: {line}", v.name);
        }
        eprintln!("{}: {n} values bit-identical with the host", v.name);
    }
}

/// The overhung rotor's sizes at its own reduction: shaft pairs H, no
/// pedestal, three nonlinear pairs (two journals, the impeller).
const OVERHUNG: (usize, usize, usize) = (18, 9, 6);
type OverhungSimulator = Simulator<{ OVERHUNG.0 }, { OVERHUNG.1 }, { OVERHUNG.2 }>;

/// What the firmware of an image prints after each step: each probe's x
/// and y, each rub's force and contact, the rotor angle, the drive torque.
fn readings_bits(s: &OverhungSimulator) -> Vec<String> {
    let r = s.readings();
    let o = s.outputs();
    let mut v: Vec<f64> = r.probes.iter().flatten().copied().collect();
    v.extend(r.rub_force.iter());
    v.extend(r.rub_contact.iter().map(|&c| if c { 1.0 } else { 0.0 }));
    v.extend([o.rotor_angle, o.drive_torque]);
    v.iter().map(|x| format!("{:016x}", x.to_bits())).collect()
}

/// The state's numbers as the firmware of an image prints them.
fn state_hex(s: &OverhungSimulator) -> String {
    let st = s.state();
    let k = &st.kinematics;
    let scalars = [st.rotor_angle, st.speed, st.time, st.multiplier, st.contact_force, st.drive_torque];
    k.displacement
        .iter()
        .chain(k.velocity.iter())
        .chain(k.acceleration.iter())
        .chain(scalars.iter())
        .flat_map(|v| v.to_le_bytes())
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// The firmware built from a model image (rotors/overhung.toml at its own
/// sizes, `ROTORBED_IMAGE`) gives the host's numbers bit for bit: every
/// reading after every step of its three runs and the final states, on
/// both cores.
#[test]
fn firmware_of_a_model_image_matches_host_bit_for_bit() {
    let required = std::env::var("ROTORBED_REQUIRE_QEMU").is_ok_and(|v| v == "1");
    if !(have("qemu-system-arm", "--version") && have_target()) {
        assert!(
            !required,
            "ROTORBED_REQUIRE_QEMU=1 but qemu-system-arm or the thumbv7em-none-eabihf target is missing"
        );
        eprintln!("SKIPPED firmware_of_a_model_image_matches_host_bit_for_bit: no qemu-system-arm or target");
        return;
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let rotor = Rotor::from_file(&root.join("rotors/overhung.toml")).expect("the overhung rotor");
    let bytes = image(&rotor, &Parameters::default(), ImageSizes::Exact).expect("its image");
    let path = embedded_dir().join("target").join("overhung-test.img");
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    std::fs::write(&path, &bytes).unwrap();
    let decoded = Image::decode(&bytes).expect("decodes");
    let (n, h, nl) = OVERHUNG;
    let p = decoded.layout.nonlinear_pairs as usize;
    assert_eq!((2 * (decoded.pairs + decoded.layout.pedestals.len()), decoded.pairs, 2 * p), (n, h, nl));
    let mut shaft = Box::new(RotorModel::<{ OVERHUNG.1 }>::ZERO);
    decoded.shaft_into(&mut shaft).expect("the shaft");
    let shaft: &'static RotorModel<{ OVERHUNG.1 }> = Box::leak(shaft);
    for v in &VARIANTS {
        let text = run_qemu(v, &build(v, Some(&path)));
        let (mut sim, mut runs, mut compared, mut h) = (None::<(String, OverhungSimulator, u32)>, 0, 0, 0.0);
        for line in text.lines() {
            let w: Vec<&str> = line.split_whitespace().collect();
            match w.first().copied() {
                Some("rotor") => assert_eq!(w[1..], ["overhung", "9", "18", "6"], "{}: {line}", v.name),
                Some("h") => h = f64::from_bits(bits(w[1])),
                Some("run") => {
                    let params = Parameters { initial_speed: f64::from_bits(bits(w[2])), ..decoded.parameters };
                    let s = Simulator::with_layout(params, shaft, decoded.layout.clone()).expect("host simulator");
                    sim = Some((w[1].to_string(), s, 0));
                    runs += 1;
                }
                Some("o") => {
                    let (name, s, k) = sim.as_mut().expect("outputs before a run line");
                    let kk: u32 = w[2].parse().unwrap();
                    if kk > 0 {
                        assert_eq!(kk, *k + 1, "{name}: steps out of order");
                        s.step(h, f64::from_bits(bits(w[3]))).expect("host step");
                    }
                    *k = kk;
                    let host = readings_bits(s);
                    assert_eq!(w[4..], host[..], "{}: run {name}, step {kk}", v.name);
                    compared += host.len();
                }
                Some("state") => {
                    let (name, s, _) = sim.as_ref().expect("state before a run line");
                    assert_eq!(w[2], state_hex(s), "{}: run {name}: final state differs", v.name);
                    compared += 1;
                }
                Some("error") | Some("panic") => panic!("{}: firmware reported: {line}", v.name),
                _ => {}
            }
        }
        assert_eq!(runs, 3, "{}: expected 3 runs", v.name);
        eprintln!("{}: overhung rotor, {compared} values bit-identical with the host", v.name);
    }
}
