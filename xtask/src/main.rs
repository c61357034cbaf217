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
//!   (`extra/org.fmi-standard.fmi-ls-ref`); and the binaries of the FMU of
//!   any rotor file, `target/fmu/binaries/<platform>/rotorbed_rotor.so|dll`,
//!   which `rotorbed fmu --rotor FILE` packages with that rotor.
//!   Both platforms by default; the same sources give the same bytes.
//! * `cargo xtask model-description`: rewrites the committed model
//!   descriptions in `modelDescription/` from the code's tables.
//!
//! Packaging is generic over the shell's `Model`: another model is another
//! entry in [`fmus`].

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{exit, Command};

use rotorbed_fmu::description::{self, Version};
use rotorbed_fmu::drive::Drive;
use rotorbed_fmu::model::Model;
use rotorbed_fmu::package::{self, Reference};
use rotorbed_fmu::rotor_file::RotorFile;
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

/// One shared library: its model's identifier, FMI version, staticlib
/// crate and exported functions.
struct Binary {
    identifier: &'static str,
    version: Version,
    crate_name: &'static str,
    exports: &'static [&'static str],
}

/// The binaries of the FMU of any rotor file (`rotorbed fmu --rotor`
/// packages them with the rotor's image): `target/fmu/binaries/<platform
/// folder>/rotorbed_rotor.<so|dll>`.
fn rotor_binaries() -> [Binary; 2] {
    let identifier = RotorFile::INFO.identifier;
    [
        Binary { identifier, version: Version::Fmi2, crate_name: "rotorbed-rotor-fmi2", exports: &fmi2::EXPORTS },
        Binary { identifier, version: Version::Fmi3, crate_name: "rotorbed-rotor-fmi3", exports: &fmi3::EXPORTS },
    ]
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
    reference: fn() -> Result<Reference, String>,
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
        reference: || package::reference::<M>(&()),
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

impl Fmu {
    fn binary(&self) -> Binary {
        Binary {
            identifier: self.identifier,
            version: self.version,
            crate_name: self.crate_name,
            exports: self.exports,
        }
    }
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
            let binary = link(&f.binary(), p, &build(f.crate_name, p));
            entries.push((format!("binaries/{}/{}.{}", p.folder(f.version), f.identifier, p.extension()), binary));
        }
        entries.extend((f.reference)().unwrap_or_else(|e| fail(&e)).entries(f.identifier));
        let path = out_dir.join(f.file);
        let bytes = package::zip(&entries).unwrap_or_else(|e| fail(&e));
        fs::write(&path, bytes).unwrap_or_else(|e| fail(&format!("writing {}: {e}", path.display())));
        println!("wrote {}", path.display());
    }
    for b in rotor_binaries() {
        for &p in platforms {
            let binary = link(&b, p, &build(b.crate_name, p));
            let dir = out_dir.join("binaries").join(p.folder(b.version));
            fs::create_dir_all(&dir).unwrap_or_else(|e| fail(&e.to_string()));
            let path = dir.join(format!("{}.{}", b.identifier, p.extension()));
            fs::write(&path, binary).unwrap_or_else(|e| fail(&format!("writing {}: {e}", path.display())));
            println!("wrote {}", path.display());
        }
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
fn link(f: &Binary, p: Platform, (lib, native): &(PathBuf, Vec<String>)) -> Vec<u8> {
    let dir = target_dir().join("fmu").join("link").join(p.folder(f.version));
    fs::create_dir_all(&dir).unwrap_or_else(|e| fail(&e.to_string()));
    let out = dir.join(format!("{}.{}", f.identifier, p.extension()));
    let mut cmd = Command::new(p.linker());
    cmd.arg("-shared").arg("-o").arg(&out);
    match p {
        Platform::Linux => {
            let map = dir.join(format!("{}.map", f.identifier));
            let globals: String = f.exports.iter().map(|e| format!("{e}; ")).collect();
            fs::write(&map, format!("{{ global: {globals}local: *; }};\n")).unwrap_or_else(|e| fail(&e.to_string()));
            cmd.arg(format!("-Wl,--version-script={}", map.display()))
                .arg(format!("-Wl,-soname,{}.so", f.identifier))
                .arg("-Wl,--no-undefined");
        }
        Platform::Windows => {
            let def = dir.join(format!("{}.def", f.identifier));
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
