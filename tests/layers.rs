//! The harness's modules depend on each other one way only (the table in
//! `src/lib.rs`): a module may use those of lower layers, never one of its
//! own layer's others or a higher one. Read from the sources' `crate::`
//! paths, so that a new import against the order fails here.

use std::path::Path;

/// Layer of each module: a module may use modules of strictly lower layers.
const LAYERS: [(&str, u32); 12] = [
    ("linear", 0),
    ("signal", 0),
    ("plot", 0),
    ("bands", 1),
    ("rotor", 1),
    ("full", 2),
    ("reduction", 3),
    ("codegen", 4),
    ("study", 4),
    ("linear_model", 4),
    ("core_model", 4),
    ("cli", 5),
];

fn layer(module: &str) -> u32 {
    LAYERS.iter().find(|(m, _)| *m == module).unwrap_or_else(|| panic!("module `{module}` is not in LAYERS")).1
}

/// The crate modules named by `crate::` paths in `text`, and by `super::` in
/// a submodule of `cli` (which stays within `cli`).
fn used_modules(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    for (i, _) in text.match_indices("crate::") {
        let rest = &text[i + "crate::".len()..];
        let name: String = rest.chars().take_while(|c| c.is_ascii_alphanumeric() || *c == '_').collect();
        // `use crate::{a, b}` lists several.
        if name.is_empty() && rest.starts_with('{') {
            let group = &rest[1..rest.find('}').expect("closed use group")];
            for part in group.split(',') {
                let m: String = part.trim().chars().take_while(|c| c.is_ascii_alphanumeric() || *c == '_').collect();
                if !m.is_empty() {
                    out.push(m);
                }
            }
        } else if !name.is_empty() {
            out.push(name);
        }
    }
    out
}

fn check_file(path: &Path, module: &str, bad: &mut Vec<String>) {
    let text = std::fs::read_to_string(path).unwrap();
    for used in used_modules(&text) {
        if used == module {
            continue;
        }
        if layer(&used) >= layer(module) {
            bad.push(format!(
                "{} (`{module}`, layer {}) uses `{used}` (layer {})",
                path.display(),
                layer(module),
                layer(&used)
            ));
        }
    }
}

#[test]
fn modules_depend_one_way() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut bad = Vec::new();
    let mut seen = 0;
    for (module, _) in LAYERS {
        let file = src.join(format!("{module}.rs"));
        if file.exists() {
            check_file(&file, module, &mut bad);
            seen += 1;
        }
        // Every file under the module's folder, at any depth.
        let mut dirs = vec![src.join(module)];
        while let Some(dir) = dirs.pop() {
            if !dir.is_dir() {
                continue;
            }
            for entry in std::fs::read_dir(&dir).unwrap() {
                let path = entry.unwrap().path();
                if path.is_dir() {
                    dirs.push(path);
                } else {
                    check_file(&path, module, &mut bad);
                    seen += 1;
                }
            }
        }
    }
    // Every module file of src/ is covered.
    let files = std::fs::read_dir(&src)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.path().extension().is_some_and(|x| x == "rs") && e.file_name() != "lib.rs")
        .count();
    assert!(seen >= files, "{seen} files checked, {files} modules in src/");
    assert!(bad.is_empty(), "imports against the layer order:\n{}", bad.join("\n"));
}

#[test]
fn the_checker_sees_a_violation() {
    assert_eq!(
        used_modules("use crate::study::LinearRotor;\nuse crate::{full, linear::Mode};"),
        ["study", "full", "linear"]
    );
    let mut bad = Vec::new();
    let dir = std::env::temp_dir().join(format!("rotorbed-layers-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("full.rs");
    std::fs::write(&file, "use crate::study::rayleigh;\n").unwrap();
    check_file(&file, "full", &mut bad);
    assert_eq!(bad.len(), 1, "{bad:?}");
    let _ = std::fs::remove_dir_all(&dir);
}
