//! Project tasks (the xtask pattern; `cargo xtask ...` is an alias in
//! `.cargo/config.toml`):
//!
//! * `cargo xtask fmu`: builds the FMU's shared library in release and
//!   writes `target/fmu/rotorbed.fmu` (modelDescription.xml,
//!   binaries/linux64/rotorbed.so, documentation/index.html).
//! * `cargo xtask model-description`: rewrites the committed
//!   `modelDescription/modelDescription.xml` from the code's tables.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{exit, Command};

use rotorbed_core::params::{BOOLEAN_PARAMETERS, REAL_PARAMETERS};
use rotorbed_core::Parameters;
use rotorbed_fmu::model_description::{real_text, xml};
use rotorbed_fmu::variables::{LOG_CATEGORIES, REAL_OUTPUTS};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("xtask/ is in the workspace").to_path_buf()
}

fn model_description_path() -> PathBuf {
    root().join("modelDescription").join("modelDescription.xml")
}

fn fail(msg: &str) -> ! {
    eprintln!("xtask: {msg}");
    exit(1)
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("fmu") => fmu(),
        Some("model-description") => {
            fs::write(model_description_path(), xml()).unwrap_or_else(|e| fail(&format!("writing the XML: {e}")));
            println!("wrote {}", model_description_path().display());
        }
        _ => fail("usage: cargo xtask fmu | cargo xtask model-description"),
    }
}

fn fmu() {
    let committed = fs::read_to_string(model_description_path()).unwrap_or_default();
    let generated = xml();
    if committed != generated {
        fail("modelDescription/modelDescription.xml differs from the code: run `cargo xtask model-description` and commit it");
    }
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let status = Command::new(cargo)
        .current_dir(root())
        .args(["build", "--release", "-p", "rotorbed-fmu"])
        .status()
        .unwrap_or_else(|e| fail(&format!("running cargo: {e}")));
    if !status.success() {
        fail("cargo build of rotorbed-fmu failed");
    }
    let target = std::env::var("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|_| root().join("target"));
    let so = fs::read(target.join("release").join("librotorbed_fmu.so"))
        .unwrap_or_else(|e| fail(&format!("reading librotorbed_fmu.so: {e}")));
    let out_dir = target.join("fmu");
    fs::create_dir_all(&out_dir).unwrap_or_else(|e| fail(&format!("{e}")));
    let path = out_dir.join("rotorbed.fmu");
    let file = fs::File::create(&path).unwrap_or_else(|e| fail(&format!("creating {}: {e}", path.display())));
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    let doc = documentation();
    let entries: [(&str, &[u8]); 3] = [
        ("modelDescription.xml", generated.as_bytes()),
        ("binaries/linux64/rotorbed.so", &so),
        ("documentation/index.html", doc.as_bytes()),
    ];
    for (name, data) in entries {
        zip.start_file(name, options).unwrap_or_else(|e| fail(&format!("zip: {e}")));
        zip.write_all(data).unwrap_or_else(|e| fail(&format!("zip: {e}")));
    }
    zip.finish().unwrap_or_else(|e| fail(&format!("zip: {e}")));
    println!("wrote {}", path.display());
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

/// `documentation/index.html`: the model, its variables, its assumptions.
fn documentation() -> String {
    let d = Parameters::default();
    let mut rows = String::new();
    rows.push_str("<tr><td><code>speed</code></td><td>input</td><td>Real</td><td>rad/s (display rpm)</td><td>0</td><td>Shaft speed reached at the end of the next communication step; the speed ramps linearly from its value at the last communication point</td></tr>\n");
    for o in REAL_OUTPUTS.iter() {
        rows.push_str(&format!(
            "<tr><td><code>{}</code></td><td>output</td><td>Real</td><td>{}</td><td></td><td>{}</td></tr>\n",
            o.name,
            o.unit,
            escape(o.description)
        ));
    }
    rows.push_str("<tr><td><code>rub.contact</code></td><td>output</td><td>Boolean</td><td></td><td></td><td>Disc 2 touches the casing</td></tr>\n");
    for p in REAL_PARAMETERS.iter() {
        rows.push_str(&format!(
            "<tr><td><code>{}</code></td><td>parameter</td><td>Real</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            p.name,
            p.unit,
            real_text((p.get)(&d)),
            escape(p.description)
        ));
    }
    for p in BOOLEAN_PARAMETERS.iter() {
        rows.push_str(&format!(
            "<tr><td><code>{}</code></td><td>parameter</td><td>Boolean</td><td></td><td>{}</td><td>{}</td></tr>\n",
            p.name,
            (p.get)(&d),
            escape(p.description)
        ));
    }
    let cats: String =
        LOG_CATEGORIES.iter().map(|(n, d)| format!("<li><code>{n}</code>: {}</li>\n", escape(d))).collect();
    format!(
        r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>rotorbed FMU</title>
<style>body{{font-family:sans-serif;max-width:60em;margin:2em auto}} td,th{{border:1px solid #ccc;padding:2px 6px}} table{{border-collapse:collapse}}</style>
</head><body>
<h1>rotorbed: a faulted rotor test bed (FMI 2.0 Co-Simulation)</h1>
<p>A dual-disc flexible rotor on two short journal bearings, with looseness of the right
bearing's pedestal and rub of disc 2 on a casing, after <em>Response Characteristics of
Looseness-Rubbing Coupling Fault in Rotor-Sliding Bearing System</em>. The master drives the
shaft speed; the FMU returns the displacements of the discs, journals and pedestal, the rub
force and contact, and the rotor angle.</p>
<h2>Model</h2>
<ul>
<li>Shaft: 24 Timoshenko beam elements (4 DOF a node), reduced by Craig-Bampton to 26
coordinates; discs are the thick elements 7 and 18; gyroscopic effects and the angular
acceleration term included; Rayleigh damping of the shaft (ratios <code>rayleigh.xi1</code>,
<code>rayleigh.xi2</code> at its first two bending modes).</li>
<li>Bearings: short-bearing (Ocvirk) oil film with the half-Sommerfeld cut-off; beyond
eccentricity 1 a stiff bearing wall (<code>bearing.wall_stiffness</code>).</li>
<li>Looseness: the right pedestal (mass <code>pedestal.mass</code>, damper
<code>pedestal.damping</code>) stands on the foundation stiffness k_f3 below its seat, on the
bolt stiffness k_f2 across the gap δ, and on k_f3 again above it (a continuous piecewise-linear
law). Horizontally k_f3.</li>
<li>Rub: disc 2 (node 19) meets a casing of radial clearance c_r; normal force by augmented
Lagrange (penalty stiffness k_r, penetration tolerance ζ), Coulomb friction f against the slip
of the disc surface, smoothed over 1 mm/s. By default the casing is centred on node 19's
faults-off static equilibrium at 3000 rpm.</li>
<li>Loads: unbalance of each disc (in phase, along +x at angle 0) and gravity in −y.</li>
<li>Time stepping: Newmark average acceleration with Newton-Raphson; each communication step is
split into equal internal steps no longer than <code>solver.time_step</code> (62.5 µs by default).</li>
</ul>
<h2>Co-simulation semantics and assumptions</h2>
<ul>
<li>Units SI; x horizontal, y up, z along the shaft; spin about +z.</li>
<li>At <code>fmi2ExitInitializationMode</code> the rotor is at rest in its static equilibrium at
<code>initial_speed</code>. Every parameter is fixed: set it before then. A value that makes the
model meaningless (NaN, a non-positive clearance, a negative mass, …) is refused with
<code>fmi2Error</code> and a message that names the parameter.</li>
<li>The input <code>speed</code> set before <code>fmi2DoStep</code> is the speed at the end of that
step: the speed ramps linearly over the step from its value at the last communication point,
so the angular acceleration is constant in a step and the rotor angle is exact.</li>
<li>Outputs have no direct feedthrough from the input.</li>
<li>Variable communication step sizes, get/set and serialization of the FMU state (a restored
state continues bit for bit, also in another process), several instances per process and
instances on different threads are supported. Interpolation of inputs, output derivatives and
directional derivatives are not (those functions return <code>fmi2Error</code> and log why).</li>
<li>A step the solver cannot complete returns <code>fmi2Discard</code> and keeps the state, so a
master may retry it with a smaller step; bad arguments and values return <code>fmi2Error</code>.</li>
<li>Discards and errors are always passed to the logger; other messages when their category is on
(<code>loggingOn</code> at instantiation, <code>fmi2SetDebugLogging</code>).</li>
</ul>
<h2>Log categories</h2>
<ul>
{cats}</ul>
<h2>Variables</h2>
<table><tr><th>name</th><th>causality</th><th>type</th><th>unit</th><th>default</th><th>description</th></tr>
{rows}</table>
</body></html>
"#
    )
}
