//! Project tasks (the xtask pattern; `cargo xtask ...` is an alias in
//! `.cargo/config.toml`):
//!
//! * `cargo xtask fmu [--platform linux|windows]...`: builds the FMUs'
//!   static libraries in release, links each into a stripped shared library
//!   that exports exactly the FMI functions, and writes
//!   `target/fmu/rotorbed.fmu` (FMI 2.0: `binaries/linux64`, `binaries/win64`)
//!   and `target/fmu/rotorbed-fmi3.fmu` (FMI 3.0: `binaries/x86_64-linux`,
//!   `binaries/x86_64-windows`), and `target/fmu/rotorbed_drive.fmu` (the
//!   drive of the drive-train example, FMI 2.0), each with its model
//!   description, its documentation and reference results
//!   (`extra/org.fmi-standard.fmi-ls-ref`).
//!   Both platforms by default; the same sources give the same bytes.
//! * `cargo xtask model-description`: rewrites the committed model
//!   descriptions in `modelDescription/` from the code's tables.
//!
//! Packaging is generic over the shell's `Model`: another model is another
//! entry in [`fmus`].

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{exit, Command};

use rotorbed_fmu::description::{self, escape, real_text, Version};
use rotorbed_fmu::drive::Drive;
use rotorbed_fmu::model::{Kind, Model};
use rotorbed_fmu::rotorbed::Rotorbed;
use rotorbed_fmu::{fmi2, fmi3};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("xtask/ is in the workspace").to_path_buf()
}

fn target_dir() -> PathBuf {
    std::env::var("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|_| root().join("target"))
}

fn fail(msg: &str) -> ! {
    eprintln!("xtask: {msg}");
    exit(1)
}

/// A platform a binary is built for.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Platform {
    Linux,
    Windows,
}

impl Platform {
    fn rust_target(self) -> Option<&'static str> {
        match self {
            Platform::Linux => None,
            Platform::Windows => Some("x86_64-pc-windows-gnu"),
        }
    }

    /// The `binaries/` folder of an FMI version.
    fn folder(self, v: Version) -> &'static str {
        match (self, v) {
            (Platform::Linux, Version::Fmi2) => "linux64",
            (Platform::Windows, Version::Fmi2) => "win64",
            (Platform::Linux, Version::Fmi3) => "x86_64-linux",
            (Platform::Windows, Version::Fmi3) => "x86_64-windows",
        }
    }

    fn extension(self) -> &'static str {
        match self {
            Platform::Linux => "so",
            Platform::Windows => "dll",
        }
    }

    fn linker(self) -> &'static str {
        match self {
            Platform::Linux => "cc",
            Platform::Windows => "x86_64-w64-mingw32-gcc",
        }
    }
}

/// One FMU to package.
struct Fmu {
    /// `target/fmu/<file>`.
    file: &'static str,
    version: Version,
    /// The staticlib crate exporting the functions.
    crate_name: &'static str,
    /// The functions it exports.
    exports: &'static [&'static str],
    /// `modelDescription/<committed>`.
    committed: &'static str,
    identifier: &'static str,
    model_description: fn(Version) -> String,
    documentation: fn(Version) -> String,
    reference: fn() -> Reference,
}

fn fmu<M: Model<Definition = ()>>(
    file: &'static str,
    version: Version,
    crate_name: &'static str,
    exports: &'static [&'static str],
    committed: &'static str,
) -> Fmu {
    Fmu {
        file,
        version,
        crate_name,
        exports,
        committed,
        identifier: M::INFO.identifier,
        model_description: |v| description::xml::<M>(&(), v),
        documentation: |v| description::documentation::<M>(&(), v),
        reference: reference::<M>,
    }
}

/// The FMUs of the project.
fn fmus() -> Vec<Fmu> {
    vec![
        fmu::<Rotorbed>("rotorbed.fmu", Version::Fmi2, "rotorbed-fmi2", &fmi2::EXPORTS, "modelDescription.xml"),
        fmu::<Rotorbed>(
            "rotorbed-fmi3.fmu",
            Version::Fmi3,
            "rotorbed-fmi3",
            &fmi3::EXPORTS,
            "fmi3/modelDescription.xml",
        ),
        fmu::<Drive>(
            "rotorbed_drive.fmu",
            Version::Fmi2,
            "rotorbed-drive-fmi2",
            &fmi2::EXPORTS,
            "drive/modelDescription.xml",
        ),
    ]
}

fn committed_path(f: &Fmu) -> PathBuf {
    root().join("modelDescription").join(f.committed)
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("fmu") => {
            let mut platforms = Vec::new();
            let mut it = args[1..].iter();
            while let Some(a) = it.next() {
                match (a.as_str(), it.next().map(String::as_str)) {
                    ("--platform", Some("linux")) => platforms.push(Platform::Linux),
                    ("--platform", Some("windows")) => platforms.push(Platform::Windows),
                    _ => fail("usage: cargo xtask fmu [--platform linux|windows]..."),
                }
            }
            if platforms.is_empty() {
                platforms = vec![Platform::Linux, Platform::Windows];
            }
            package_all(&platforms);
        }
        Some("model-description") => {
            for f in fmus() {
                let path = committed_path(&f);
                fs::create_dir_all(path.parent().expect("a folder")).unwrap_or_else(|e| fail(&e.to_string()));
                fs::write(&path, (f.model_description)(f.version))
                    .unwrap_or_else(|e| fail(&format!("writing the XML: {e}")));
                println!("wrote {}", path.display());
            }
        }
        _ => fail("usage: cargo xtask fmu [--platform linux|windows]... | cargo xtask model-description"),
    }
}

fn package_all(platforms: &[Platform]) {
    let fmus = fmus();
    for f in &fmus {
        if fs::read_to_string(committed_path(f)).unwrap_or_default() != (f.model_description)(f.version) {
            fail(&format!(
                "modelDescription/{} differs from the code: run `cargo xtask model-description` and commit it",
                f.committed
            ));
        }
    }
    let out_dir = target_dir().join("fmu");
    fs::create_dir_all(&out_dir).unwrap_or_else(|e| fail(&e.to_string()));
    for f in &fmus {
        let mut entries: Vec<(String, Vec<u8>)> = vec![
            ("modelDescription.xml".into(), (f.model_description)(f.version).into_bytes()),
            ("documentation/index.html".into(), (f.documentation)(f.version).into_bytes()),
        ];
        for &p in platforms {
            let binary = link(f, p, &build(f.crate_name, p));
            entries.push((format!("binaries/{}/{}.{}", p.folder(f.version), f.identifier, p.extension()), binary));
        }
        let r = (f.reference)();
        let ls = "extra/org.fmi-standard.fmi-ls-ref";
        entries.push(("documentation/fmi-ls-ref.html".into(), r.documentation.into_bytes()));
        entries.push((format!("{ls}/fmi-ls-manifest.xml"), r.manifest.into_bytes()));
        entries.push((format!("{ls}/{}_in.csv", f.identifier), r.input.into_bytes()));
        entries.push((format!("{ls}/{}_ref.csv", f.identifier), r.output.into_bytes()));
        let path = out_dir.join(f.file);
        write_zip(&path, &entries);
        println!("wrote {}", path.display());
    }
}

/// Builds the staticlib of `crate_name` in release; returns its path and the
/// native libraries to link it with (as rustc prints them).
fn build(crate_name: &str, p: Platform) -> (PathBuf, Vec<String>) {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut cmd = Command::new(cargo);
    cmd.current_dir(root()).args(["rustc", "--release", "-p", crate_name]);
    if let Some(t) = p.rust_target() {
        cmd.args(["--target", t]);
        // bindgen (in fmi-sys) parses the FMI headers for the target: it
        // needs mingw's C headers.
        let gcc_include = output(Command::new(p.linker()).arg("-print-file-name=include"));
        let var = format!("BINDGEN_EXTRA_CLANG_ARGS_{}", t.replace('-', "_"));
        if std::env::var_os(&var).is_none() {
            cmd.env(var, format!("-I{} -I/usr/x86_64-w64-mingw32/include", gcc_include.trim()));
        }
    }
    cmd.args(["--", "--print", "native-static-libs"]);
    let out = cmd.output().unwrap_or_else(|e| fail(&format!("running cargo: {e}")));
    let stderr = String::from_utf8_lossy(&out.stderr);
    if !out.status.success() {
        fail(&format!("cargo build of {crate_name} failed:\n{stderr}"));
    }
    let libs = stderr
        .lines()
        .find_map(|l| l.split_once("native-static-libs: ").map(|(_, libs)| libs.to_string()))
        .unwrap_or_else(|| fail(&format!("rustc printed no native-static-libs for {crate_name}:\n{stderr}")));
    let mut dir = target_dir();
    if let Some(t) = p.rust_target() {
        dir = dir.join(t);
    }
    let lib = dir.join("release").join(format!("lib{}.a", crate_name.replace('-', "_")));
    (lib, libs.split_whitespace().map(String::from).collect())
}

fn output(cmd: &mut Command) -> String {
    let out = cmd.output().unwrap_or_else(|e| fail(&format!("running {cmd:?}: {e}")));
    if !out.status.success() {
        fail(&format!("{cmd:?} failed: {}", String::from_utf8_lossy(&out.stderr)));
    }
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Links the static library into a stripped shared library exporting
/// exactly `f.exports` (nothing else, e.g. no symbol of a dependency), with
/// no DLL beyond the system's (libgcc and winpthread linked statically) and
/// no time stamp: the bytes depend on the sources alone.
fn link(f: &Fmu, p: Platform, (lib, native): &(PathBuf, Vec<String>)) -> Vec<u8> {
    let dir = target_dir().join("fmu").join("link").join(p.folder(f.version));
    fs::create_dir_all(&dir).unwrap_or_else(|e| fail(&e.to_string()));
    let out = dir.join(format!("{}.{}", f.identifier, p.extension()));
    let mut cmd = Command::new(p.linker());
    cmd.arg("-shared").arg("-o").arg(&out);
    match p {
        Platform::Linux => {
            let map = dir.join("exports.map");
            let globals: String = f.exports.iter().map(|e| format!("{e}; ")).collect();
            fs::write(&map, format!("{{ global: {globals}local: *; }};\n")).unwrap_or_else(|e| fail(&e.to_string()));
            cmd.arg(format!("-Wl,--version-script={}", map.display()))
                .arg(format!("-Wl,-soname,{}.so", f.identifier))
                .arg("-Wl,--no-undefined");
        }
        Platform::Windows => {
            let def = dir.join("exports.def");
            let names: String = f.exports.iter().map(|e| format!("    {e}\n")).collect();
            fs::write(&def, format!("EXPORTS\n{names}")).unwrap_or_else(|e| fail(&e.to_string()));
            cmd.arg(&def).args(["-static", "-static-libgcc", "-Wl,--no-insert-timestamp"]);
        }
    }
    cmd.args(["-s", "-Wl,--gc-sections"]);
    for e in f.exports {
        cmd.arg(format!("-Wl,-u,{e}"));
    }
    cmd.arg(lib).args(native);
    output(&mut cmd);
    fs::read(&out).unwrap_or_else(|e| fail(&format!("reading {}: {e}", out.display())))
}

fn write_zip(path: &Path, entries: &[(String, Vec<u8>)]) {
    let file = fs::File::create(path).unwrap_or_else(|e| fail(&format!("creating {}: {e}", path.display())));
    let mut zip = zip::ZipWriter::new(file);
    // A fixed time stamp and mode: the archive's bytes are its contents'.
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default())
        .unix_permissions(0o644);
    for (name, data) in entries {
        zip.start_file(name.as_str(), options).unwrap_or_else(|e| fail(&format!("zip: {e}")));
        zip.write_all(data).unwrap_or_else(|e| fail(&format!("zip: {e}")));
    }
    zip.finish().unwrap_or_else(|e| fail(&format!("zip: {e}")));
}

/// Reference results of the FMI layered standard fmi-ls-ref.
struct Reference {
    manifest: String,
    input: String,
    output: String,
    documentation: String,
}

/// The model run on its reference experiment (`ModelInfo::reference`):
/// built at its start values, the inputs held, stepped from communication
/// point to communication point of the grid `k·step`; the outputs at every
/// point, written so that they read back to the same bits.
fn reference<M: Model<Definition = ()>>() -> Reference {
    let r = &M::INFO.reference;
    let vars = M::variables(&());
    let mut inputs = M::default_inputs();
    let mut rates = inputs;
    for v in vars {
        if let Kind::RealInput { set, .. } = &v.kind {
            set(&mut rates, 0.0);
        }
    }
    for (name, value) in r.inputs {
        let v = vars.iter().find(|v| v.name == *name).unwrap_or_else(|| fail(&format!("no input `{name}`")));
        let Kind::RealInput { set, .. } = &v.kind else { fail(&format!("`{name}` is not a Real input")) };
        set(&mut inputs, *value);
    }
    let mut model = M::new(&(), &M::default_parameters(&())).unwrap_or_else(|e| fail(&e));
    let outputs: Vec<_> =
        vars.iter().filter(|v| matches!(v.kind, Kind::RealOutput { .. } | Kind::BooleanOutput { .. })).collect();
    let header: Vec<&str> = std::iter::once("time").chain(outputs.iter().map(|v| v.name)).collect();
    let mut out = header.join(",") + "\n";
    // Communication points on the grid t_k = k·step, each step from one to
    // the next (as an importer on that grid steps).
    let n = (r.stop / r.step).round() as usize;
    let grid = |k: usize| k as f64 * r.step;
    for k in 0..=n {
        if k > 0 {
            let h = grid(k) - grid(k - 1);
            model.step(h, &inputs, &rates).unwrap_or_else(|e| fail(&format!("reference run: {e:?}")));
        }
        let mut row = vec![real_text(grid(k))];
        for v in &outputs {
            row.push(match &v.kind {
                Kind::RealOutput { get, .. } => real_text(get(&model)),
                Kind::BooleanOutput { get } => (get(&model) as u8).to_string(),
                _ => unreachable!(),
            });
        }
        out += &(row.join(",") + "\n");
    }
    let names: Vec<&str> = std::iter::once("time").chain(r.inputs.iter().map(|(n, _)| *n)).collect();
    let mut input = names.join(",") + "\n";
    for t in [0.0, r.stop] {
        let row: Vec<String> =
            std::iter::once(real_text(t)).chain(r.inputs.iter().map(|(_, v)| real_text(*v))).collect();
        input += &(row.join(",") + "\n");
    }
    let id = M::INFO.identifier;
    let manifest = format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiReferences
    xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
    xmlns:fmi-ls="http://fmi-standard.org/fmi-ls-manifest"
    fmi-ls:fmi-ls-name="org.fmi-standard.fmi-ls-ref"
    fmi-ls:fmi-ls-version="1.0.0-rc.1"
    fmi-ls:fmi-ls-description="Layered Standard providing reference stimuli and results for an FMU.">
    <Experiment name="reference" description="{}" startTime="0.0" stopTime="{}" stepSize="{}">
        <Stimuli source="{id}_in.csv"/>
        <References source="{id}_ref.csv"/>
    </Experiment>
</fmiReferences>
"#,
        escape(r.description),
        real_text(r.stop),
        real_text(r.step)
    );
    let documentation = format!(
        r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{id}: reference results</title></head><body>
<h1>Reference results (fmi-ls-ref)</h1>
<p>{}</p>
<p><code>extra/org.fmi-standard.fmi-ls-ref/{id}_in.csv</code> holds the inputs (constant: any importer, holding or
interpolating, sets the same values), <code>{id}_ref.csv</code> the outputs at every communication point of
{} s from 0 to {} s with all parameters at their start values, computed by the model itself when the FMU was built.
Numbers are written so that they read back to the same doubles: an importer that sets the inputs at each
communication point t<sub>k</sub> = k&#183;{} s and steps from t<sub>k</sub> to t<sub>k+1</sub> (step size
t<sub>k+1</sub> &#8722; t<sub>k</sub>, as fmpy does) reproduces them bit for bit; one that adds a constant step
size to its time differs in the last digits.</p>
</body></html>
"#,
        escape(r.description),
        real_text(r.step),
        real_text(r.stop),
        real_text(r.step)
    );
    Reference { manifest, input, output: out, documentation }
}
