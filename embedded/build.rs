//! Puts memory.x where the linker (cortex-m-rt's link.x) finds it, and
//! computes, with the core on the host, the settled states the firmware's
//! measurement runs start from (`settled<rpm>.bin` in OUT_DIR: the default
//! rotor after two seconds at that speed from its static equilibrium, as
//! `State::to_bytes`). Settling on the target itself would take 40 000
//! steps; the bytes are the same on both sides, and the host test starts
//! its replay from the state the firmware prints.
use std::{env, fs, path::PathBuf};

use rotorbed_core::params::RPM;
use rotorbed_core::{Parameters, Simulator};

/// Settling time, s (the oil whirl at 8000 rpm needs two seconds).
const SETTLE: f64 = 2.0;

fn main() {
    let out = PathBuf::from(env::var_os("OUT_DIR").unwrap());
    fs::copy("memory.x", out.join("memory.x")).unwrap();
    println!("cargo:rustc-link-search={}", out.display());
    println!("cargo:rerun-if-changed=memory.x");
    println!("cargo:rerun-if-changed=build.rs");
    for rpm in [3000.0, 8000.0] {
        let params = Parameters { initial_speed: rpm * RPM, ..Parameters::default() };
        let mut sim = Simulator::new(params).expect("default parameters build");
        sim.step(SETTLE, rpm * RPM).expect("settling run");
        fs::write(out.join(format!("settled{rpm}.bin")), sim.state().to_bytes()).unwrap();
    }
}
