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
use rotorbed_core::layout::MAX_PROBES;
use rotorbed_core::monitor::{AlarmSettings, Indicators, Monitor};
use rotorbed_core::params::RPM;
use rotorbed_core::{Outputs, Parameters, RotorModel, Simulator, State};

/// The firmware's monitor: window and ring of 8 revolutions
/// (embedded/src/main.rs; the host's probe capacity, which reads the same).
const WINDOW: usize = 8;
type Mon = Monitor<MAX_PROBES, 8>;

/// A monitored run of the firmware (`mrun` line) replayed on the host: the
/// simulator, its monitor (started at the first step, after the `start`
/// state), the steps done, and the `mp` lines the host expects next.
struct Monitored<const N: usize, const H: usize, const NL: usize> {
    name: String,
    rpm: [f64; 2],
    steps: u32,
    sim: Simulator<N, H, NL>,
    monitor: Option<Mon>,
    k: u32,
    expected: std::collections::VecDeque<String>,
}

impl<const N: usize, const H: usize, const NL: usize> Monitored<N, H, NL> {
    /// From an `mrun` line's words and the simulator built at its initial speed.
    fn new(w: &[&str], sim: impl FnOnce(f64) -> Simulator<N, H, NL>) -> Self {
        let rpm = [f64::from_bits(bits(w[2])), f64::from_bits(bits(w[3]))];
        let steps = w[4].parse().unwrap();
        Self {
            name: w[1].to_string(),
            rpm,
            steps,
            sim: sim(rpm[0] * RPM),
            monitor: None,
            k: 0,
            expected: Default::default(),
        }
    }

    /// Steps to step `k` (the firmware's speeds), checking that a
    /// revolution completed at `k` only when `revolution` says so.
    fn step_to(&mut self, k: u32, h: f64, revolution_at_k: bool) {
        let monitor = self.monitor.get_or_insert_with(|| {
            self.sim.monitor(WINDOW, AlarmSettings::iso(&self.sim.channels())).expect("host monitor")
        });
        while self.k < k {
            self.k += 1;
            let rpm = self.rpm[0] + (self.rpm[1] - self.rpm[0]) * (self.k as f64 / self.steps as f64);
            let before = monitor.revolutions();
            self.sim.step_monitored(h, rpm * RPM, monitor).expect("host step");
            let completed = monitor.revolutions() != before;
            assert_eq!(
                completed,
                revolution_at_k && self.k == k,
                "{}: step {}: a revolution completed on one side only",
                self.name,
                self.k
            );
        }
    }

    /// The `m` line the host computes after step `k` (and its `mp` lines,
    /// kept to compare next), as the firmware formats them.
    fn indicator_line(&mut self, k: u32) -> String {
        let monitor = self.monitor.as_ref().expect("monitor started");
        let ind: Indicators<MAX_PROBES> = monitor.indicators();
        let b = |v: f64| format!(" {:016x}", v.to_bits());
        let (um, deg) = (1e6, 180.0 / std::f64::consts::PI);
        let rev = monitor.revolutions();
        let mut m = format!("m {} {k} {rev} {}{}", self.name, ind.revolutions, b(ind.speed / RPM));
        for j in &ind.journals {
            m += &(b(j.eccentricity) + &b(j.attitude * deg));
        }
        for &c in &ind.contact {
            m += &b(c);
        }
        for &n in &ind.impacts {
            m += &format!(" {n}");
        }
        for &l in &ind.lift {
            m += &b(l);
        }
        for (i, (p, a)) in ind.probes.iter().zip(&monitor.alarms().probes).enumerate() {
            let mut line = format!("mp {} {rev} {i} {} {}", self.name, a.alert() as u8, a.danger() as u8);
            for axis in &p.axes {
                let (once, half) = (axis.orders[1], axis.orders[0]);
                line += &(b(once.amplitude * um) + &b(once.phase * deg) + &b(half.amplitude * um));
                line += &(b(axis.direct * um) + &b(axis.gap * um));
            }
            line += &b(p.smax * um);
            self.expected.push_back(line);
        }
        m
    }

    /// Compares one of the run's lines (`m`, `mp`, `state`: `state_hex`
    /// the host's final state as printed); the values compared.
    fn compare(&mut self, v: &str, line: &str, h: f64, state_hex: impl Fn(&Simulator<N, H, NL>) -> String) -> usize {
        let w: Vec<&str> = line.split_whitespace().collect();
        assert_eq!(w[1], self.name, "{v}: a line of another run: {line}");
        match w[0] {
            "m" => {
                assert!(self.expected.is_empty(), "{v}: {}: mp lines missing", self.name);
                let k = w[2].parse().unwrap();
                self.step_to(k, h, true);
                let want = self.indicator_line(k);
                assert_eq!(line, want, "{v}: run {}: the indicators after step {k}", self.name);
                w.len() - 5
            }
            "mp" => {
                let want = self.expected.pop_front().expect("an mp line the host expects");
                assert_eq!(line, want, "{v}: run {}: a probe's indicators", self.name);
                w.len() - 4
            }
            "state" => {
                assert!(self.expected.is_empty(), "{v}: {}: mp lines missing", self.name);
                self.step_to(self.steps, h, false);
                assert_eq!(w[2], state_hex(&self.sim), "{v}: run {}: final state differs", self.name);
                1
            }
            _ => 0,
        }
    }
}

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

/// Builds the firmware of `v` (its profile; `opt_level` instead of the
/// profile's, if given) for the model image `image` (`None`: the paper
/// rotor); its ELF.
/// Held by a test while it builds the firmware and runs it: both tests
/// build into each variant's one target folder (with or without an image),
/// so a build of one between the other's build and its run would hand the
/// other the wrong firmware.
static FIRMWARE: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn build(v: &Variant, image: Option<&Path>, opt_level: Option<&str>) -> PathBuf {
    let dir = embedded_dir();
    let mut cmd = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()));
    match image {
        Some(path) => cmd.env("ROTORBED_IMAGE", path),
        None => cmd.env_remove("ROTORBED_IMAGE"),
    };
    // From embedded/ so that its .cargo/config.toml (target, link script) applies.
    cmd.current_dir(&dir).args(["build", "--profile", v.profile, "--target-dir", v.target_dir]);
    if let Some(level) = opt_level {
        cmd.args(["--config", &format!("profile.{}.opt-level={level}", v.profile)]);
    }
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
    let mut monitored: Option<Monitored<26, 12, 8>> = None;
    let (mut compared, mut indicators) = (0, 0);
    let mut runs = 0;
    for line in text.lines() {
        let w: Vec<&str> = line.split_whitespace().collect();
        if let Some(m) = monitored.as_mut() {
            match w[0] {
                "start" => {
                    let bytes: Vec<u8> = (0..w[2].len() / 2).map(|i| bits(&w[2][2 * i..2 * i + 2]) as u8).collect();
                    m.sim.set_state(State::from_bytes(&bytes).expect("a state"));
                    continue;
                }
                "m" | "mp" | "state" => {
                    let hex = |s: &Simulator| s.state().to_bytes().iter().map(|b| format!("{b:02x}")).collect();
                    let n = m.compare(v.name, line, h.expect("h line"), hex);
                    if w[0] == "state" {
                        compared += n;
                    } else {
                        indicators += n;
                    }
                    continue;
                }
                _ => {}
            }
        }
        match w.first().copied() {
            Some("mrun") => {
                let params = |speed| Parameters { initial_speed: speed, ..Parameters::default() };
                monitored = Some(Monitored::new(&w, |speed| Simulator::new(params(speed)).expect("host simulator")));
                runs += 1;
            }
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
    assert_eq!(runs, 10, "{}: expected 7 runs and 3 monitored runs", v.name);
    assert!(indicators > 0, "{}: no indicator lines", v.name);
    eprintln!("{}: {indicators} indicator values bit-identical with the host", v.name);
    compared + indicators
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
        let firmware = FIRMWARE.lock().unwrap_or_else(|e| e.into_inner());
        let elf = build(v, None, None);
        let text = run_qemu(v, &elf);
        drop(firmware);
        let n = compare(v, &text);
        for line in
            text.lines().filter(|l| l.starts_with("ticks") || l.starts_with("stack") || l.starts_with("calibrate"))
        {
            eprintln!("{}: {line}", v.name);
        }
        eprintln!("{}: {n} values bit-identical with the host", v.name);
        let free = stack_free(&text);
        assert!(free >= HEADROOM, "{}: {free} B of the stack left unused, less than {HEADROOM} B", v.name);
    }
}

/// Bytes of its 32 KiB that the paper rotor's firmware must leave unused
/// at its peak: the stack painting fails only at 0, and a simulator no
/// longer built in place (8 KB through the stack on its first build) once
/// left 108 B.
const HEADROOM: usize = 2048;

/// The stack the firmware never reached: `stack <peak> <available>`.
fn stack_free(text: &str) -> usize {
    let line = text.lines().find(|l| l.starts_with("stack ")).expect("a stack line");
    let w: Vec<usize> = line.split_whitespace().skip(1).map(|x| x.parse().expect("bytes")).collect();
    w[1] - w[0]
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
/// sizes, `ROTORBED_IMAGE`, with a damping pair of its own on each shaft
/// element: the image's `C_e` and the step's term of it) gives the host's
/// numbers bit for bit: every reading after every step of its three runs
/// and the final states, on both cores.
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
    let mut rotor = Rotor::from_file(&root.join("rotors/overhung.toml")).expect("the overhung rotor");
    for (i, e) in rotor.elements.iter_mut().enumerate() {
        e.damping = [2.0 * (i % 3) as f64, 1e-4 * (1 + i % 2) as f64];
    }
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
    assert!(shaft.element_damping.amax() > 0.0, "the image has the elements' own damping");
    let shaft: &'static RotorModel<{ OVERHUNG.1 }> = Box::leak(shaft);
    for v in &VARIANTS {
        // (The M7's at opt-level "s", as measure.py's --m7-opt-level s: with
        // the monitor, its opt-level 2 outgrows the 128 KiB of flash.)
        let opt_level = (v.profile == "m7").then_some("\"s\"");
        let text = {
            let _firmware = FIRMWARE.lock().unwrap_or_else(|e| e.into_inner());
            run_qemu(v, &build(v, Some(&path), opt_level))
        };
        let (mut sim, mut runs, mut compared, mut h) = (None::<(String, OverhungSimulator, u32)>, 0, 0, 0.0);
        let mut monitored: Option<Monitored<{ OVERHUNG.0 }, { OVERHUNG.1 }, { OVERHUNG.2 }>> = None;
        let mut indicators = 0;
        for line in text.lines() {
            let w: Vec<&str> = line.split_whitespace().collect();
            if let Some(m) = monitored.as_mut() {
                if matches!(w[0], "m" | "mp" | "state") {
                    let n = m.compare(v.name, line, h, state_hex);
                    if w[0] == "state" {
                        compared += n;
                    } else {
                        indicators += n;
                    }
                    continue;
                }
            }
            match w.first().copied() {
                Some("mrun") => {
                    let build = |speed| {
                        let params = Parameters { initial_speed: speed, ..decoded.parameters };
                        Simulator::with_layout(params, shaft, decoded.layout.clone()).expect("host simulator")
                    };
                    monitored = Some(Monitored::new(&w, build));
                    runs += 1;
                }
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
        assert_eq!(runs, 6, "{}: expected 3 runs and 3 monitored runs", v.name);
        assert!(indicators > 0, "{}: no indicator lines", v.name);
        eprintln!(
            "{}: overhung rotor, {compared} values and {indicators} indicators bit-identical with the host",
            v.name
        );
    }
}
