//! Puts memory.x where the linker (cortex-m-rt's link.x) finds it, and
//! computes, with the core on the host, the settled states the firmware's
//! measurement runs start from (`settled<rpm>.bin` in OUT_DIR: the default
//! rotor's settled motion at that speed, `rotorbed_core::cases`, as
//! `State::to_bytes`). Settling on the target itself would take 40 000
//! steps; the bytes are the same on both sides, and the host test starts
//! its replay from the state the firmware prints.
use std::{env, fs, path::PathBuf};

use rotorbed_core::{cases, Simulator};

/// A measurement case of `rotorbed_core::cases`: the default rotor settled.
type Case = fn() -> Option<Simulator>;

fn main() {
    let out = PathBuf::from(env::var_os("OUT_DIR").unwrap());
    fs::copy("memory.x", out.join("memory.x")).unwrap();
    println!("cargo:rustc-link-search={}", out.display());
    println!("cargo:rerun-if-changed=memory.x");
    println!("cargo:rerun-if-changed=build.rs");
    let settled: [(u32, Case); 2] = [(3000, cases::rubbing_3000), (8000, cases::steady_8000)];
    for (rpm, case) in settled {
        let sim = case().expect("the default rotor's settled motion");
        fs::write(out.join(format!("settled{rpm}.bin")), sim.state().to_bytes()).unwrap();
    }
}
