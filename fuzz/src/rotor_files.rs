//! Random rotor files (docs/rotor-file.md) through the parser, the linear
//! models and the summary.
//!
//! Each file is a random rotor of the class: 1–40 shaft elements in groups
//! (`count` > 1 sometimes; solid, hollow or tapered; materials by Poisson's
//! ratio or shear modulus), 2–4 bearings (short films, or linear with
//! constant coefficients or speed tables, anisotropic and cross-coupled),
//! some on pedestals (loose or sound), 0–3 rigid discs (by mass and
//! inertias or by dimensions), 0–2 rubs (compliant or rigid casing, centre
//! auto or fixed), 0–4 unbalances, 0–5 probes, an optional `[damping]` and
//! `[reduction]`, nodes numbered from 0 or 1; values log-uniform around
//! plausible magnitudes, written with varied layout (comments, spacing,
//! tables interleaved, the looseness inline or as its own table).
//!
//! 60 % of the files stay valid; the others are broken in one known way:
//! an unknown or a misspelt field, a value out of range, a unit slip, a
//! node that does not exist, fewer than two bearings, a zero length, a rub
//! without clearance, a missing required field or material, a duplicate
//! name, an odd mode count, an inner diameter not less than the outer, a
//! pedestal that carries no bearing or two, invalid TOML, a wrong type.
//!
//! Checked: a broken file is refused, and its error names the file, the
//! field broken (where there is one), the line (where there is one) and the
//! element; a valid file parses (to the nodes and bearings generated). For
//! each valid file: the summary, the full and the reduced [`LinearModel`],
//! its static equilibrium and its linearised modes at a random speed of
//! 0…12000 rpm (an `Err` is counted by its message), the modes of the shaft
//! on isotropic supports; no panic, no NaN or infinity in any number
//! returned, no hang; and at a converged equilibrium the ground's reaction
//! carries the weight of the shaft, discs and pedestals, to 1e-6 of it,
//! with nothing horizontally.
//!
//! Each file is drawn from its own generator (`rng(seed, index)`), so the
//! run can be split over threads and any file replayed alone (`--skip`).

use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use rotorbed::linear_model::{LinearModel, Matrices, Order};
use rotorbed::rotor::{Rotor, RotorFileError};
use rotorbed::study::OSCILLATORY_DAMPING_RATIO;
use rotorbed_core::params::RPM;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Duration;

use crate::cases::{guarded, log_uniform, rng, Findings};
use crate::watchdog::Watchdog;

/// Gravity of the equilibria, m/s².
pub const GRAVITY: f64 = 9.81;
/// Top speed of the models, rpm.
pub const TOP_RPM: f64 = 12000.0;
/// Relative tolerance of the ground reaction's balance with the weight.
pub const BALANCE: f64 = 1e-6;

/// The ways a file is broken (each file one of them, or valid).
pub const BROKEN: [&str; 16] = [
    "unknown_field",
    "misspelt_field",
    "out_of_range",
    "unit_slip",
    "bad_node",
    "few_bearings",
    "zero_length",
    "rub_without_clearance",
    "missing_field",
    "missing_material",
    "duplicate_name",
    "odd_modes",
    "inner_ge_outer",
    "idle_pedestal",
    "invalid_toml",
    "wrong_type",
];

// --- the file as tables of written values ---

/// `key = value`, the value as written.
type Field = (String, String);

/// A sub-table (a pedestal's `looseness`).
#[derive(Clone, Debug)]
struct Sub {
    key: String,
    fields: Vec<Field>,
    /// `looseness = { … }` rather than `[pedestal.looseness]`.
    inline: bool,
}

/// One table of the file.
#[derive(Clone, Debug)]
struct Table {
    kind: &'static str,
    /// `[[kind]]` (else `[kind]`).
    array: bool,
    fields: Vec<Field>,
    sub: Option<Sub>,
}

impl Table {
    fn new(kind: &'static str, array: bool) -> Self {
        Self { kind, array, fields: Vec::new(), sub: None }
    }

    fn get(&self, key: &str) -> Option<&str> {
        self.fields.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str())
    }

    fn has(&self, key: &str) -> bool {
        self.get(key).is_some()
    }

    fn set(&mut self, key: &str, value: String) {
        match self.fields.iter_mut().find(|(k, _)| k == key) {
            Some(f) => f.1 = value,
            None => self.fields.push((key.to_string(), value)),
        }
    }

    fn remove(&mut self, key: &str) -> Option<String> {
        let i = self.fields.iter().position(|(k, _)| k == key)?;
        Some(self.fields.remove(i).1)
    }

    /// The string value of `name`, if it has one.
    fn name(&self) -> Option<String> {
        string_value(self.get("name")?)
    }
}

/// The content of a written string value `"…"`.
fn string_value(v: &str) -> Option<String> {
    (v.len() >= 2 && v.starts_with('"') && v.ends_with('"')).then(|| v[1..v.len() - 1].to_string())
}

/// The numbers of a written value: `0.04`, `4e-2`, `[0.08, 0.07]`.
fn numbers(v: &str) -> Vec<f64> {
    v.trim_matches(|c| c == '[' || c == ']').split(',').filter_map(|s| s.trim().parse().ok()).collect()
}

#[derive(Clone, Debug)]
struct Doc {
    /// Keys before the first table (only a broken file has any).
    top: Vec<Field>,
    tables: Vec<Table>,
    /// Seed of the layout: comments, blank lines, spacing.
    layout: u64,
}

impl Doc {
    fn of(&self, kind: &str) -> Vec<usize> {
        (0..self.tables.len()).filter(|&t| self.tables[t].kind == kind).collect()
    }

    /// The element as the parser names it: `[[bearing]] 2 "journal_right"`, `[rotor]`.
    fn label(&self, t: usize) -> String {
        let table = &self.tables[t];
        if !table.array {
            return format!("[{}]", table.kind);
        }
        let k = self.tables[..t].iter().filter(|x| x.kind == table.kind).count() + 1;
        match table.name() {
            Some(n) => format!("[[{}]] {k} \"{n}\"", table.kind),
            None => format!("[[{}]] {k}", table.kind),
        }
    }

    fn sub_label(&self, t: usize) -> String {
        format!("{}.{}", self.label(t), self.tables[t].sub.as_ref().map_or("", |s| s.key.as_str()))
    }

    /// The name a pedestal is referred to by (its own, or its default).
    fn pedestal_name(&self, t: usize) -> String {
        let k = self.tables[..t].iter().filter(|x| x.kind == "pedestal").count() + 1;
        self.tables[t].name().unwrap_or(format!("pedestal{k}"))
    }
}

/// Lines of the rendered file (1-based).
#[derive(Debug, Default)]
struct Lines {
    header: Vec<usize>,
    fields: Vec<Vec<usize>>,
    /// The line of `[kind.key]` or of `key = { … }`.
    sub_header: Vec<Option<usize>>,
    sub_fields: Vec<Vec<usize>>,
    top: Vec<usize>,
}

struct Writer {
    text: String,
    line: usize,
}

impl Writer {
    /// Writes one line; returns its number.
    fn line(&mut self, s: &str) -> usize {
        self.text.push_str(s);
        self.text.push('\n');
        self.line += 1;
        self.line - 1
    }
}

const COMMENTS: [&str; 6] = ["# chosen", "# m", "# see the drawing", "# (illustrative)", "# N/m", "# kg"];

fn assignment(r: &mut StdRng, key: &str, value: &str) -> String {
    let mut s = match r.random_range(0..10) {
        0 => format!("{key}={value}"),
        1 => format!("{key:<20} = {value}"),
        _ => format!("{key} = {value}"),
    };
    if r.random_bool(0.1) {
        s.push_str(&format!("   {}", COMMENTS[r.random_range(0..COMMENTS.len())]));
    }
    s
}

fn render(doc: &Doc) -> (String, Lines) {
    let mut r = StdRng::seed_from_u64(doc.layout);
    let mut w = Writer { text: String::new(), line: 1 };
    let mut lines = Lines::default();
    if r.random_bool(0.5) {
        w.line("# A random rotor (rotorbed-fuzz rotor-files).");
        w.line("");
    }
    for (k, v) in &doc.top {
        lines.top.push(w.line(&format!("{k} = {v}")));
    }
    for t in &doc.tables {
        if r.random_bool(0.8) {
            w.line("");
        }
        if r.random_bool(0.1) {
            w.line(&format!("# the {}", t.kind));
        }
        let head = if t.array { format!("[[{}]]", t.kind) } else { format!("[{}]", t.kind) };
        let head = if r.random_bool(0.05) { format!("{head}  # next") } else { head };
        lines.header.push(w.line(&head));
        let mut at = Vec::new();
        for (k, v) in &t.fields {
            at.push(w.line(&assignment(&mut r, k, v)));
        }
        lines.fields.push(at);
        let mut sub_at = Vec::new();
        match &t.sub {
            None => lines.sub_header.push(None),
            Some(s) if s.inline => {
                let inner: Vec<String> = s.fields.iter().map(|(k, v)| format!("{k} = {v}")).collect();
                let line = w.line(&format!("{} = {{ {} }}", s.key, inner.join(", ")));
                lines.sub_header.push(Some(line));
                sub_at = vec![line; s.fields.len()];
            }
            Some(s) => {
                if r.random_bool(0.5) {
                    w.line("");
                }
                lines.sub_header.push(Some(w.line(&format!("[{}.{}]", t.kind, s.key))));
                for (k, v) in &s.fields {
                    sub_at.push(w.line(&assignment(&mut r, k, v)));
                }
            }
        }
        lines.sub_fields.push(sub_at);
    }
    (w.text, lines)
}

// --- values ---

fn uniform(r: &mut StdRng, lo: f64, hi: f64) -> f64 {
    r.random_range(lo..=hi)
}

fn pick<T: Copy>(r: &mut StdRng, v: &[T]) -> T {
    v[r.random_range(0..v.len())]
}

/// A number as a file may write it: `0.04`, `4e-2`, or `3000` when whole.
fn num(x: f64, r: &mut StdRng) -> String {
    if x.fract() == 0.0 && x.abs() < 1e15 && r.random_bool(0.3) {
        return format!("{}", x as i64);
    }
    if r.random_bool(0.3) {
        format!("{x:e}")
    } else {
        format!("{x:?}")
    }
}

fn pair(a: f64, b: f64, r: &mut StdRng) -> String {
    format!("[{}, {}]", num(a, r), num(b, r))
}

fn array(v: &[f64], r: &mut StdRng) -> String {
    let items: Vec<String> = v.iter().map(|&x| num(x, r)).collect();
    format!("[{}]", items.join(", "))
}

fn quoted(s: &str) -> String {
    format!("\"{s}\"")
}

// --- the valid rotor ---

/// A generated rotor: its file's tables and what the breakers need to know.
#[derive(Clone, Debug)]
struct Gen {
    doc: Doc,
    nodes: usize,
    first: i64,
    bearings: usize,
    /// Pairs of fixed-interface modes the reduction can keep.
    pairs: usize,
}

const MATERIALS: [(&str, f64, f64, f64); 5] = [
    ("steel", 7850.0, 2.06e11, 0.3),
    ("aluminium", 2700.0, 7.0e10, 0.33),
    ("titanium", 4430.0, 1.14e11, 0.34),
    ("stainless steel", 8000.0, 1.93e11, 0.29),
    ("Inconel 718", 8190.0, 2.0e11, 0.29),
];

fn material(r: &mut StdRng, i: usize) -> Table {
    let (name, rho, e, nu) = MATERIALS[i];
    // Around the handbook values, or anywhere plausible.
    let (rho, e, nu) = if r.random_bool(0.7) {
        (rho * uniform(r, 0.97, 1.03), e * uniform(r, 0.95, 1.05), nu)
    } else {
        (log_uniform(r, 1000.0, 20000.0), log_uniform(r, 1e10, 4e11), uniform(r, 0.05, 0.45))
    };
    let mut t = Table::new("material", true);
    t.set("name", quoted(name));
    t.set("density", num(rho, r));
    t.set("youngs_modulus", num(e, r));
    if r.random_bool(0.7) {
        t.set("poisson_ratio", num(nu, r));
    } else {
        t.set("shear_modulus", num(e / (2.0 * (1.0 + nu)), r));
    }
    t
}

fn shaft(r: &mut StdRng, materials: &[String], elements: usize) -> (Vec<Table>, Vec<f64>) {
    let mut tables = Vec::new();
    let mut d = log_uniform(r, 0.01, 0.2);
    let mut node_d = vec![0.0f64; elements + 1];
    let mut done = 0;
    while done < elements {
        let count = r.random_range(1..=(elements - done).min(12));
        let mut t = Table::new("shaft", true);
        if count > 1 || r.random_bool(0.1) {
            t.set("count", count.to_string());
        }
        let length = log_uniform(r, 0.005, 0.3);
        t.set("length", num(length, r));
        let (outer, inner) = match r.random_range(0..100) {
            0..60 => ([d, d], None),
            60..85 => {
                let bore = d * uniform(r, 0.1, 0.8);
                ([d, d], Some([bore, bore]))
            }
            _ => {
                let right = (d * uniform(r, 0.6, 1.5)).clamp(0.005, 1.0);
                let inner = r.random_bool(0.4).then(|| [d * uniform(r, 0.0, 0.8), right * uniform(r, 0.0, 0.8)]);
                ([d, right], inner)
            }
        };
        if outer[0] == outer[1] && r.random_bool(0.9) {
            t.set("outer_diameter", num(outer[0], r));
        } else {
            t.set("outer_diameter", pair(outer[0], outer[1], r));
        }
        if let Some(i) = inner {
            if i[0] == i[1] && r.random_bool(0.8) {
                t.set("inner_diameter", num(i[0], r));
            } else {
                t.set("inner_diameter", pair(i[0], i[1], r));
            }
        } else if r.random_bool(0.05) {
            t.set("inner_diameter", "0".into());
        }
        t.set("material", quoted(&materials[r.random_range(0..materials.len())]));
        if r.random_bool(0.2) {
            t.set("tag", quoted(pick(r, &["disc1", "seal", "taper", "coupling"])));
        }
        for k in done..done + count {
            node_d[k] = node_d[k].max(outer[0]);
            node_d[k + 1] = node_d[k + 1].max(outer[1]);
        }
        tables.push(t);
        done += count;
        d = (outer[1] * uniform(r, 0.6, 1.6)).clamp(0.005, 1.0);
    }
    (tables, node_d)
}

/// `n` distinct nodes of `0..nodes`, sometimes the two ends among them.
fn distinct_nodes(nodes: usize, n: usize, ends: bool, r: &mut StdRng) -> Vec<usize> {
    let mut out: Vec<usize> = Vec::new();
    if ends && n >= 2 {
        out.extend([0, nodes - 1]);
    }
    while out.len() < n.min(nodes) {
        let k = r.random_range(0..nodes);
        if !out.contains(&k) {
            out.push(k);
        }
    }
    out
}

fn film(r: &mut StdRng, t: &mut Table, d: f64) {
    let diameter = d * uniform(r, 0.9, 1.3);
    t.set("length", num(diameter * uniform(r, 0.2, 1.0), r));
    t.set("diameter", num(diameter, r));
    t.set("clearance", num(diameter / 2.0 * log_uniform(r, 5e-4, 5e-3), r));
    let viscosity = if r.random_bool(0.03) { 0.0 } else { log_uniform(r, 0.003, 0.2) };
    t.set("viscosity", num(viscosity, r));
    if r.random_bool(0.3) {
        t.set("wall_stiffness", num(log_uniform(r, 1e7, 1e11), r));
    }
}

fn linear(r: &mut StdRng, t: &mut Table) {
    let kxx = log_uniform(r, 1e5, 1e10);
    let mut k = [kxx, 0.0, 0.0, kxx * uniform(r, 0.3, 3.0)];
    if r.random_bool(0.5) {
        k[1] = kxx * uniform(r, -0.8, 0.8);
        k[2] = if r.random_bool(0.7) { -k[1] } else { kxx * uniform(r, -0.8, 0.8) };
    }
    let cxx = log_uniform(r, 10.0, 1e5);
    let mut c = [cxx, 0.0, 0.0, cxx * uniform(r, 0.3, 3.0)];
    if r.random_bool(0.3) {
        c[1] = cxx * uniform(r, -0.5, 0.5);
        c[2] = cxx * uniform(r, -0.5, 0.5);
    }
    // Sometimes a degenerate support: damping only, or stiff in one direction.
    match r.random_range(0..40) {
        0 => k = [0.0; 4],
        1 => k[3] = 0.0,
        2 => c = [0.0; 4],
        _ => {}
    }
    let names = [["kxx", "kxy", "kyx", "kyy"], ["cxx", "cxy", "cyx", "cyy"]];
    if r.random_bool(0.65) {
        for (values, names) in [(k, names[0]), (c, names[1])] {
            for (v, name) in values.iter().zip(names) {
                if *v != 0.0 || r.random_bool(0.1) {
                    let text = if r.random_bool(0.05) { format!("[{}]", num(*v, r)) } else { num(*v, r) };
                    t.set(name, text);
                }
            }
        }
    } else {
        let n = r.random_range(2..=5);
        let mut rpm = vec![if r.random_bool(0.5) { 0.0 } else { uniform(r, 0.0, 3000.0) }];
        for _ in 1..n {
            let last = rpm[rpm.len() - 1];
            rpm.push(last + uniform(r, 500.0, 5000.0));
        }
        if r.random_bool(0.5) {
            t.set("speed_rpm", array(&rpm, r));
        } else {
            let rad: Vec<f64> = rpm.iter().map(|x| x * RPM).collect();
            t.set("speed", array(&rad, r));
        }
        for (values, names) in [(k, names[0]), (c, names[1])] {
            for (v, name) in values.iter().zip(names) {
                if *v != 0.0 {
                    let row: Vec<f64> = (0..n).map(|_| v * uniform(r, 0.8, 1.5)).collect();
                    t.set(name, array(&row, r));
                }
            }
        }
    }
}

fn pedestal(r: &mut StdRng, name: Option<&str>) -> Table {
    let mut t = Table::new("pedestal", true);
    if let Some(n) = name {
        t.set("name", quoted(n));
    }
    t.set("mass", num(log_uniform(r, 0.5, 500.0), r));
    let k = log_uniform(r, 1e6, 1e10);
    let stiffness = if r.random_bool(0.5) { num(k, r) } else { pair(k, k * uniform(r, 0.5, 2.0), r) };
    t.set("stiffness", stiffness);
    match r.random_range(0..3) {
        0 => {}
        1 => t.set("damping", num(log_uniform(r, 10.0, 1e5), r)),
        _ => t.set("damping", pair(log_uniform(r, 10.0, 1e5), log_uniform(r, 10.0, 1e5), r)),
    }
    if r.random_bool(0.4) {
        let mut fields = Vec::new();
        if r.random_bool(0.3) {
            fields.push(("enabled".to_string(), pick(r, &["true", "false"]).to_string()));
        }
        let bolts = if r.random_bool(0.1) { 0.0 } else { log_uniform(r, 1e4, 1e8) };
        fields.push(("bolt_stiffness".into(), num(bolts, r)));
        let gap = if r.random_bool(0.1) { 0.0 } else { uniform(r, 0.0, 5e-5) };
        fields.push(("gap".into(), num(gap, r)));
        t.sub = Some(Sub { key: "looseness".into(), fields, inline: r.random_bool(0.3) });
    }
    t
}

fn generate(r: &mut StdRng) -> Gen {
    let layout = r.random();
    let n_mat = r.random_range(1..=3);
    let mut order: Vec<usize> = (0..MATERIALS.len()).collect();
    for i in 0..order.len() {
        let j = r.random_range(i..order.len());
        order.swap(i, j);
    }
    let materials: Vec<Table> = order[..n_mat].iter().map(|&i| material(r, i)).collect();
    let names: Vec<String> = materials.iter().map(|m| m.name().expect("named")).collect();
    // Small rotors often, up to 40 elements.
    let elements = 1 + (39.0 * r.random_range(0.0..1.0f64).powi(2)).round() as usize;
    let (shafts, diameter) = shaft(r, &names, elements);
    let nodes = elements + 1;
    let first: i64 = if r.random_bool(0.5) { 1 } else { 0 };

    let mut head = Table::new("rotor", false);
    head.set("name", quoted(&format!("fuzz{}", r.random_range(0..1000))));
    if r.random_bool(0.5) {
        head.set("description", quoted("A random rotor"));
    }
    if r.random_bool(0.3) {
        head.set("source", quoted("rotorbed-fuzz"));
    }
    if first == 0 || r.random_bool(0.5) {
        head.set("first_node", first.to_string());
    }

    let n_bearings = r.random_range(2..=4).min(nodes);
    let at = distinct_nodes(nodes, n_bearings, r.random_bool(0.7), r);
    let mut bearings = Vec::new();
    let mut pedestals = Vec::new();
    for (i, &node) in at.iter().enumerate() {
        let mut t = Table::new("bearing", true);
        if r.random_bool(0.85) {
            t.set("name", quoted(&format!("journal_{}", i + 1)));
        }
        t.set("node", (node as i64 + first).to_string());
        if r.random_bool(0.55) {
            t.set("type", quoted("film"));
            film(r, &mut t, diameter[node]);
        } else {
            t.set("type", quoted("linear"));
            linear(r, &mut t);
        }
        if r.random_bool(0.3) {
            let named = r.random_bool(0.8);
            let ped = pedestal(r, named.then(|| format!("housing_{}", i + 1)).as_deref());
            pedestals.push(ped);
            let k = pedestals.len();
            let name = if named { format!("housing_{}", i + 1) } else { format!("pedestal{k}") };
            t.set("pedestal", quoted(&name));
        }
        bearings.push(t);
    }
    let pedestal_names: Vec<String> =
        (0..pedestals.len()).map(|k| pedestals[k].name().unwrap_or(format!("pedestal{}", k + 1))).collect();

    // A lower bound of the rotor's mass: each element at its thinner end.
    let mut mass = 0.0;
    for s in &shafts {
        let count = s.get("count").map_or(1.0, |c| c.parse().unwrap_or(1.0));
        let length = numbers(s.get("length").unwrap_or("0"))[0];
        let outer = numbers(s.get("outer_diameter").unwrap_or("0"));
        let inner = s.get("inner_diameter").map_or(vec![0.0], numbers);
        let rho = materials
            .iter()
            .find(|m| m.name() == s.get("material").and_then(string_value))
            .map_or(0.0, |m| numbers(m.get("density").unwrap_or("0"))[0]);
        let area = |e: usize| {
            let (o, i) = (outer[e.min(outer.len() - 1)], inner[e.min(inner.len() - 1)]);
            std::f64::consts::PI / 4.0 * (o * o - i * i)
        };
        mass += count * length * rho * area(0).min(area(1));
    }

    let mut discs = Vec::new();
    for i in 0..r.random_range(0..=3) {
        let node = r.random_range(0..nodes);
        let mut t = Table::new("disc", true);
        if r.random_bool(0.8) {
            t.set("name", quoted(&format!("wheel_{}", i + 1)));
        }
        t.set("node", (node as i64 + first).to_string());
        if r.random_bool(0.5) {
            let m = log_uniform(r, 0.05, 200.0);
            let radius = log_uniform(r, 0.02, 0.4);
            let (ip, id) = if r.random_bool(0.05) {
                (0.0, 0.0)
            } else {
                let ip = m * radius * radius / 2.0;
                (ip, ip * uniform(r, 0.55, 1.5))
            };
            t.set("mass", num(m, r));
            t.set("polar_inertia", num(ip, r));
            t.set("diametral_inertia", num(id, r));
            mass += m;
        } else {
            let outer = (diameter[node] * uniform(r, 1.5, 10.0)).min(4.0);
            let inner = if r.random_bool(0.5) { diameter[node] } else { 0.0 };
            let width = log_uniform(r, 0.005, 0.1);
            t.set("outer_diameter", num(outer, r));
            if inner > 0.0 || r.random_bool(0.2) {
                t.set("inner_diameter", num(inner, r));
            }
            t.set("width", num(width, r));
            let m = &materials[r.random_range(0..materials.len())];
            t.set("material", m.get("name").expect("named").to_string());
            let rho = numbers(m.get("density").expect("density"))[0];
            mass += rho * std::f64::consts::PI * (outer * outer - inner * inner) * width / 4.0;
        }
        discs.push(t);
    }

    let mut rubs = Vec::new();
    let rub_nodes = distinct_nodes(nodes, r.random_range(0..=2), false, r);
    for (i, &node) in rub_nodes.iter().enumerate() {
        let mut t = Table::new("rub", true);
        if r.random_bool(0.8) {
            t.set("name", quoted(&format!("seal_{}", i + 1)));
        }
        t.set("node", (node as i64 + first).to_string());
        if r.random_bool(0.1) {
            t.set("enabled", pick(r, &["true", "false"]).into());
        }
        let clearance = log_uniform(r, 2e-5, 2e-3);
        t.set("clearance", num(clearance, r));
        t.set("stiffness", num(log_uniform(r, 1e5, 1e9), r));
        t.set("friction", num(uniform(r, 0.0, 0.6), r));
        let radius = (diameter[node] / 2.0 * uniform(r, 1.0, 3.0)).max(6.0 * clearance);
        t.set("radius", num(radius, r));
        match r.random_range(0..3) {
            0 => {}
            1 => t.set("casing", quoted("compliant")),
            _ => {
                t.set("casing", quoted("rigid"));
                if r.random_bool(0.5) {
                    t.set("tolerance", num(log_uniform(r, 1e-8, 1e-4), r));
                }
            }
        }
        match r.random_range(0..3) {
            0 => {
                if r.random_bool(0.5) {
                    t.set("reference_speed_rpm", num(uniform(r, 0.0, 6000.0), r));
                }
            }
            1 => {
                t.set("centre", quoted("auto"));
                if r.random_bool(0.5) {
                    t.set("reference_speed_rpm", num(uniform(r, 0.0, 6000.0), r));
                }
            }
            _ => t.set("centre", pair(uniform(r, -5e-4, 5e-4), uniform(r, -5e-4, 5e-4), r)),
        }
        rubs.push(t);
    }

    let mut unbalances = Vec::new();
    for _ in 0..r.random_range(0..=4) {
        let mut t = Table::new("unbalance", true);
        t.set("node", (r.random_range(0..nodes) as i64 + first).to_string());
        let magnitude = log_uniform(r, 1e-6, 1e-3).min(0.005 * mass);
        t.set("magnitude", num(magnitude, r));
        match r.random_range(0..10) {
            0..4 => {}
            4..9 => t.set("phase", num(uniform(r, -3.2, 3.2), r)),
            _ => t.set("phase", num(uniform(r, -100.0, 100.0), r)),
        }
        unbalances.push(t);
    }

    let mut probes = Vec::new();
    for i in 0..r.random_range(0..=5) {
        let mut t = Table::new("probe", true);
        t.set("name", quoted(&format!("probe_{}", i + 1)));
        match r.random_range(0..10) {
            0..6 => t.set("node", (r.random_range(0..nodes) as i64 + first).to_string()),
            6..8 => {
                let a = r.random_range(0..nodes) as i64 + first;
                let b = r.random_range(0..nodes) as i64 + first;
                t.set("nodes", if r.random_bool(0.5) { format!("[{a}, {b}]") } else { format!("[{a}]") });
            }
            _ if !pedestal_names.is_empty() => {
                t.set("pedestal", quoted(&pedestal_names[r.random_range(0..pedestal_names.len())]))
            }
            _ => t.set("node", (r.random_range(0..nodes) as i64 + first).to_string()),
        }
        if r.random_bool(0.3) {
            t.set("directions", pick(r, &["[\"x\"]", "[\"y\"]", "[\"x\", \"y\"]", "[\"y\", \"x\"]"]).into());
        }
        probes.push(t);
    }

    let damping = r.random_bool(0.7).then(|| {
        let mut t = Table::new("damping", false);
        if r.random_bool(0.7) {
            t.set("xi1", num(uniform(r, 0.0, 0.1), r));
            t.set("xi2", num(uniform(r, 0.0, 0.1), r));
            if r.random_bool(0.5) {
                t.set("support_stiffness", num(log_uniform(r, 1e6, 1e11), r));
            }
        } else {
            let (alpha, beta) = (r.random_bool(0.7), r.random_bool(0.7));
            if alpha || !beta {
                t.set("alpha", num(uniform(r, 0.0, 20.0), r));
            }
            if beta {
                t.set("beta", num(uniform(r, 0.0, 1e-4), r));
            }
        }
        t
    });
    // The reduction keeps at most the interior's modes: a rotation of every
    // node and a translation of every node off the boundary, in each plane.
    let mut boundary: Vec<String> = Vec::new();
    for t in bearings.iter().chain(&rubs).chain(&discs).chain(&unbalances).chain(&probes) {
        let listed = t.get("node").map(|n| vec![n.to_string()]).or_else(|| {
            t.get("nodes")
                .map(|n| n.trim_matches(|c| c == '[' || c == ']').split(',').map(|x| x.trim().to_string()).collect())
        });
        for n in listed.unwrap_or_default() {
            if !boundary.contains(&n) {
                boundary.push(n);
            }
        }
    }
    let pairs = 2 * nodes - boundary.len();
    let reduction = (r.random_bool(0.7) || pairs < 6).then(|| {
        let mut t = Table::new("reduction", false);
        if r.random_bool(0.6) {
            t.set("modes", (2 * r.random_range(0..=10.min(pairs))).to_string());
        } else {
            t.set("max_frequency", num(log_uniform(r, 50.0, 2e4), r));
        }
        t
    });

    // The kinds in their usual order, or interleaved (each kind's own
    // order kept: the shaft's elements stay in order).
    let mut groups: Vec<Vec<Table>> =
        vec![vec![head], materials, shafts, discs, pedestals, bearings, rubs, unbalances, probes];
    groups.extend(damping.map(|t| vec![t]));
    groups.extend(reduction.map(|t| vec![t]));
    let mut tables = Vec::new();
    if r.random_bool(0.8) {
        tables = groups.into_iter().flatten().collect();
    } else {
        let mut queues: Vec<std::collections::VecDeque<Table>> = groups.into_iter().map(Into::into).collect();
        while queues.iter().any(|q| !q.is_empty()) {
            let open: Vec<usize> = (0..queues.len()).filter(|&q| !queues[q].is_empty()).collect();
            let q = open[r.random_range(0..open.len())];
            tables.extend(queues[q].pop_front());
        }
    }
    Gen { doc: Doc { top: Vec::new(), tables, layout }, nodes, first, bearings: n_bearings, pairs }
}

// --- the ways to break a file ---

/// Where an error must point.
#[derive(Clone, Debug)]
enum Loc {
    Field(usize, String),
    SubField(usize, String),
    Header(usize),
    SubHeader(usize),
    Top(usize),
    Line(usize),
}

/// What the error of a broken file must say.
#[derive(Clone, Debug, Default)]
struct Expect {
    /// The error's `field` must be one of these (none: no field to name) …
    fields: Vec<String>,
    /// … or, for a field that is missing, the message names it (`` `f` ``)
    /// with no other field named.
    missing: Option<String>,
    /// The line must be one of these (none: no line to check).
    at: Vec<Loc>,
    /// The element, exactly.
    element: Option<String>,
    /// Words the message must contain.
    says: Option<&'static str>,
    /// What was done, for the report.
    what: String,
}

impl Expect {
    fn field(doc: &Doc, t: usize, field: &str, what: String) -> Self {
        Self {
            fields: vec![field.into()],
            at: vec![Loc::Field(t, field.into())],
            element: Some(doc.label(t)),
            what,
            ..Self::default()
        }
    }

    fn sub_field(doc: &Doc, t: usize, field: &str, what: String) -> Self {
        Self {
            fields: vec![field.into()],
            at: vec![Loc::SubField(t, field.into())],
            element: Some(doc.sub_label(t)),
            what,
            ..Self::default()
        }
    }
}

/// The fields each table may have.
fn known(kind: &str) -> &'static [&'static str] {
    match kind {
        "rotor" => &["name", "description", "source", "first_node"],
        "material" => &["name", "density", "youngs_modulus", "poisson_ratio", "shear_modulus"],
        "shaft" => &["length", "outer_diameter", "inner_diameter", "material", "count", "tag"],
        "disc" => &[
            "name",
            "node",
            "mass",
            "polar_inertia",
            "diametral_inertia",
            "outer_diameter",
            "inner_diameter",
            "width",
            "material",
        ],
        "pedestal" => &["name", "mass", "stiffness", "damping", "looseness"],
        "looseness" => &["enabled", "bolt_stiffness", "gap"],
        "bearing" => &[
            "name",
            "node",
            "type",
            "pedestal",
            "length",
            "diameter",
            "clearance",
            "viscosity",
            "wall_stiffness",
            "speed",
            "speed_rpm",
            "kxx",
            "kxy",
            "kyx",
            "kyy",
            "cxx",
            "cxy",
            "cyx",
            "cyy",
        ],
        "rub" => &[
            "name",
            "node",
            "enabled",
            "clearance",
            "stiffness",
            "friction",
            "radius",
            "casing",
            "tolerance",
            "centre",
            "reference_speed_rpm",
        ],
        "unbalance" => &["node", "magnitude", "phase"],
        "probe" => &["name", "node", "nodes", "pedestal", "directions"],
        "damping" => &["xi1", "xi2", "support_stiffness", "alpha", "beta"],
        "reduction" => &["modes", "max_frequency"],
        _ => &[
            "rotor",
            "material",
            "shaft",
            "disc",
            "pedestal",
            "bearing",
            "rub",
            "unbalance",
            "probe",
            "damping",
            "reduction",
        ],
    }
}

/// A table (or a pedestal's looseness, `sub`) with fields.
fn some_table(r: &mut StdRng, doc: &Doc) -> (usize, bool) {
    let t = r.random_range(0..doc.tables.len());
    let sub = doc.tables[t].sub.is_some() && r.random_bool(0.3);
    (t, sub)
}

fn fields_of(doc: &Doc, t: usize, sub: bool) -> &Vec<Field> {
    if sub {
        &doc.tables[t].sub.as_ref().expect("a sub-table").fields
    } else {
        &doc.tables[t].fields
    }
}

fn fields_of_mut(doc: &mut Doc, t: usize, sub: bool) -> &mut Vec<Field> {
    if sub {
        &mut doc.tables[t].sub.as_mut().expect("a sub-table").fields
    } else {
        &mut doc.tables[t].fields
    }
}

fn kind_of(doc: &Doc, t: usize, sub: bool) -> &'static str {
    if sub {
        "looseness"
    } else {
        doc.tables[t].kind
    }
}

fn set_field(doc: &mut Doc, t: usize, sub: bool, key: &str, value: String) {
    let fields = fields_of_mut(doc, t, sub);
    match fields.iter_mut().find(|(k, _)| k == key) {
        Some(f) => f.1 = value,
        None => fields.push((key.into(), value)),
    }
}

fn expect_at(doc: &Doc, t: usize, sub: bool, field: &str, what: String) -> Expect {
    if sub {
        Expect::sub_field(doc, t, field, what)
    } else {
        Expect::field(doc, t, field, what)
    }
}

fn unknown_field(r: &mut StdRng, g: &mut Gen) -> Option<Expect> {
    let name = pick(r, &["colour", "temperature", "notes", "serial", "vendor", "angle_deg", "priority"]);
    let value = pick(r, &["1", "\"x\"", "true", "2.5e3", "[1, 2]"]).to_string();
    match r.random_range(0..10) {
        0 => {
            g.doc.top.push((name.into(), value));
            Some(Expect {
                fields: vec![name.into()],
                at: vec![Loc::Top(g.doc.top.len() - 1)],
                element: Some("the file".into()),
                says: Some("not a field"),
                what: format!("`{name}` at the top of the file"),
                ..Expect::default()
            })
        }
        1 => {
            let kind = pick(r, &["casing", "seal", "motor"]);
            let mut t = Table::new(kind, r.random_bool(0.5));
            t.set("x", "1".into());
            let at = r.random_range(0..=g.doc.tables.len());
            g.doc.tables.insert(at, t);
            Some(Expect {
                fields: vec![kind.into()],
                at: vec![Loc::Header(at)],
                element: Some("the file".into()),
                says: Some("not a field"),
                what: format!("a table [{kind}]"),
                ..Expect::default()
            })
        }
        _ => {
            let (t, sub) = some_table(r, &g.doc);
            let fields = fields_of_mut(&mut g.doc, t, sub);
            let at = r.random_range(0..=fields.len());
            fields.insert(at, (name.into(), value));
            let mut e = expect_at(&g.doc, t, sub, name, format!("`{name}` in table {t}"));
            e.says = Some("not a field");
            Some(e)
        }
    }
}

/// A one-letter slip of `key` that no table knows.
fn typo(r: &mut StdRng, key: &str, kind: &str) -> Option<String> {
    let c: Vec<char> = key.chars().collect();
    for _ in 0..20 {
        let mut t = c.clone();
        let i = r.random_range(0..c.len());
        match r.random_range(0..4) {
            0 if i + 1 < t.len() => t.swap(i, i + 1),
            1 if t.len() > 2 => {
                t.remove(i);
            }
            2 => t.insert(i, c[i]),
            _ => t[i] = pick(r, &['a', 'e', 'i', 'o', 'u', 'r']),
        }
        let s: String = t.into_iter().collect();
        let valid_key = s.chars().all(|ch| ch.is_ascii_alphanumeric() || ch == '_') && !s.is_empty();
        if valid_key && s != key && !known(kind).contains(&s.as_str()) {
            return Some(s);
        }
    }
    None
}

fn misspelt_field(r: &mut StdRng, g: &mut Gen) -> Option<Expect> {
    let (t, sub) = some_table(r, &g.doc);
    let kind = kind_of(&g.doc, t, sub);
    // The looseness key itself, sometimes.
    if !sub && g.doc.tables[t].sub.is_some() && r.random_bool(0.2) {
        let bad = typo(r, "looseness", "pedestal")?;
        let label = g.doc.label(t);
        g.doc.tables[t].sub.as_mut().expect("sub").key = bad.clone();
        return Some(Expect {
            fields: vec![bad.clone()],
            at: vec![Loc::SubHeader(t)],
            element: Some(label),
            what: format!("`looseness` written `{bad}`"),
            ..Expect::default()
        });
    }
    let fields = fields_of(&g.doc, t, sub);
    if fields.is_empty() {
        return None;
    }
    let i = r.random_range(0..fields.len());
    let original = fields[i].0.clone();
    let bad = typo(r, &original, kind)?;
    if fields.iter().any(|(k, _)| *k == bad) {
        return None;
    }
    let header = if sub { Loc::SubHeader(t) } else { Loc::Header(t) };
    fields_of_mut(&mut g.doc, t, sub)[i].0 = bad.clone();
    let element = if sub { g.doc.sub_label(t) } else { g.doc.label(t) };
    let field_loc = if sub { Loc::SubField(t, bad.clone()) } else { Loc::Field(t, bad.clone()) };
    Some(Expect {
        fields: vec![bad.clone(), original.clone()],
        missing: Some(original.clone()),
        at: vec![field_loc, header],
        element: Some(element),
        what: format!("`{original}` written `{bad}` in {kind}"),
        ..Expect::default()
    })
}

/// Values out of the range of each field (docs/rotor-file.md).
fn bad_values(kind: &str, field: &str, table: &Table) -> Vec<String> {
    let v: &[&str] = match (kind, field) {
        ("rotor", "first_node") => &["2", "3", "-1", "100"],
        ("material", "density") => &["50", "1e5", "-7850", "0", "nan"],
        ("material", "youngs_modulus") => &["1e5", "1e14", "-2e11", "0", "inf"],
        ("material", "poisson_ratio") => &["-0.1", "0.6", "1.3"],
        ("material", "shear_modulus") => &["1e4", "2e13", "-8e10", "1e10"],
        ("shaft", "length") => &["-0.1", "25", "inf", "nan"],
        ("shaft", "outer_diameter") => &["-0.02", "6", "0", "[0.02, -1]", "[7, 0.02]"],
        ("shaft", "inner_diameter") => &["-0.01", "[0, -0.001]"],
        ("shaft", "count") => &["0", "-3"],
        ("disc", "mass") => &["0", "-1", "2e6"],
        ("disc", "polar_inertia") => &["-1", "2e6"],
        ("disc", "diametral_inertia") => &["-1", "2e6"],
        ("disc", "outer_diameter") => &["0", "7", "-0.1"],
        ("disc", "width") => &["0", "-0.01", "6"],
        ("disc", "inner_diameter") => &["-0.01"],
        ("pedestal", "mass") => &["0", "-1", "5e6"],
        ("pedestal", "stiffness") => &["0", "-1e8", "1e14", "[1e8, 0]"],
        ("pedestal", "damping") => &["-10", "1e11", "[0, -1]"],
        ("looseness", "bolt_stiffness") => &["-1", "1e14"],
        ("looseness", "gap") => &["-1e-6", "0.02"],
        ("bearing", "length") | ("bearing", "diameter") => &["0", "6", "-0.05"],
        ("bearing", "clearance") => &["0", "-1e-5", "0.06"],
        ("bearing", "viscosity") => &["-0.01", "11"],
        ("bearing", "wall_stiffness") => &["0", "1e14"],
        ("bearing", "speed_rpm") => &["[0, 2e6]", "[3000, 1000]"],
        ("bearing", "speed") => &["[0, 2e5]", "[300, 100]"],
        ("rub", "clearance") => &["0", "-1e-4", "0.06"],
        ("rub", "stiffness") => &["0", "1e14"],
        ("rub", "friction") => &["-0.1", "2.5"],
        ("rub", "radius") => &["0", "6"],
        ("rub", "tolerance") => &["0", "0.02"],
        ("rub", "centre") if table.get("centre").is_some_and(|c| c.starts_with('[')) => &["[0.2, 0]", "[0, -0.5]"],
        ("rub", "reference_speed_rpm") => &["2e6", "-2e6"],
        ("unbalance", "magnitude") => &["-1e-4", "2"],
        ("unbalance", "phase") => &["150", "-101"],
        ("probe", "directions") => &["[\"z\"]", "[]"],
        ("damping", "xi1") => &["1.0", "-0.1"],
        ("damping", "xi2") => &["1.5"],
        ("damping", "support_stiffness") => &["0", "1e14"],
        ("damping", "alpha") => &["-1", "2e6"],
        ("damping", "beta") => &["-1e-5", "2"],
        ("reduction", "modes") => &["-2"],
        ("reduction", "max_frequency") => &["0", "-10", "2e6"],
        _ => &[],
    };
    let mut out: Vec<String> = v.iter().map(|s| s.to_string()).collect();
    // Linear coefficients: a direct one negative, any one beyond its range;
    // one entry of a table.
    if kind == "bearing" && field.len() == 3 && (field.starts_with('k') || field.starts_with('c')) {
        let direct = field == "kxx" || field == "kyy" || field == "cxx" || field == "cyy";
        let big = if field.starts_with('k') { "2e13" } else { "2e10" };
        let mut bad = vec![format!("-{big}"), big.to_string()];
        if direct {
            bad.push("-1".into());
        }
        let current = table.get(field).unwrap_or("0");
        out = bad
            .into_iter()
            .map(|b| {
                if current.starts_with('[') {
                    let mut items: Vec<String> = current
                        .trim_matches(|c| c == '[' || c == ']')
                        .split(',')
                        .map(|s| s.trim().to_string())
                        .collect();
                    let n = items.len();
                    items[n / 2] = b;
                    format!("[{}]", items.join(", "))
                } else {
                    b
                }
            })
            .collect();
    }
    out
}

fn out_of_range(r: &mut StdRng, g: &mut Gen) -> Option<Expect> {
    // Too short a shaft for the default reduction's 12 modes.
    if g.pairs < 6 && r.random_bool(0.3) {
        g.doc.tables.retain(|t| t.kind != "reduction");
        let what = format!("no [reduction] on a shaft of {} mode pairs", g.pairs);
        return Some(Expect { says: Some("no [reduction] table"), what, ..Expect::default() });
    }
    let mut options = Vec::new();
    for t in 0..g.doc.tables.len() {
        for sub in [false, true] {
            if sub && g.doc.tables[t].sub.is_none() {
                continue;
            }
            let kind = kind_of(&g.doc, t, sub);
            for (k, _) in fields_of(&g.doc, t, sub) {
                for v in bad_values(kind, k, &g.doc.tables[t]) {
                    options.push((t, sub, k.clone(), v));
                }
            }
        }
        // A polar inertia above twice the diametral one; a rub clearance
        // above a fifth of its radius.
        let table = &g.doc.tables[t];
        if let (Some(id), true) = (table.get("diametral_inertia").map(numbers), table.has("polar_inertia")) {
            if id[0] > 0.0 {
                options.push((t, false, "polar_inertia".into(), format!("{:e}", 3.0 * id[0])));
            }
        }
        if table.kind == "rub" {
            if let Some(c) = table.get("clearance").map(numbers) {
                options.push((t, false, "radius".into(), format!("{:e}", 2.0 * c[0])));
            }
        }
        if table.kind == "reduction" && table.has("modes") {
            let beyond = 2 * (g.pairs + 1 + r.random_range(0..5));
            options.push((t, false, "modes".into(), beyond.to_string()));
        }
    }
    if options.is_empty() {
        return None;
    }
    let (t, sub, field, value) = options.swap_remove(r.random_range(0..options.len()));
    let what = format!("{field} = {value} in {}", kind_of(&g.doc, t, sub));
    set_field(&mut g.doc, t, sub, &field, value);
    if field == "radius" {
        // The clearance is what the check names (a fifth of the radius).
        let mut e = Expect::field(&g.doc, t, "clearance", what);
        e.fields.push("radius".into());
        e.at.push(Loc::Field(t, "radius".into()));
        return Some(e);
    }
    Some(expect_at(&g.doc, t, sub, &field, what))
}

fn unit_slip(r: &mut StdRng, g: &mut Gen, rotor_mass: f64) -> Option<Expect> {
    let mut options: Vec<(usize, bool, &'static str, String, &'static str)> = Vec::new();
    let scaled = |v: &str, k: f64| {
        let x = numbers(v);
        if v.starts_with('[') {
            format!("[{}]", x.iter().map(|a| format!("{:?}", a * k)).collect::<Vec<_>>().join(", "))
        } else {
            format!("{:?}", x[0] * k)
        }
    };
    for (t, table) in g.doc.tables.iter().enumerate() {
        let get = |f: &str| table.get(f).map(numbers).and_then(|v| v.first().copied());
        // Each kind's slips, skipped where a value is not there.
        let mut slips = || -> Option<()> {
            match table.kind {
                "bearing" if table.get("type") == Some("\"film\"") => {
                    let (c, d) = (get("clearance")?, get("diameter")?);
                    if c * 1e3 > 0.05 || c * 1e3 > 0.05 * d / 2.0 {
                        options.push((
                            t,
                            false,
                            "clearance",
                            scaled(table.get("clearance")?, 1e3),
                            "a clearance in mm",
                        ));
                    }
                    options.push((t, false, "diameter", scaled(table.get("diameter")?, 1e3), "a diameter in mm"));
                    if get("length")? * 1e3 > 5.0 {
                        options.push((t, false, "length", scaled(table.get("length")?, 1e3), "a length in mm"));
                    }
                }
                "rub" => {
                    let (c, radius) = (get("clearance")?, get("radius")?);
                    if c * 1e3 > 0.05 || c * 1e3 > 0.2 * radius {
                        options.push((
                            t,
                            false,
                            "clearance",
                            scaled(table.get("clearance")?, 1e3),
                            "a clearance in mm",
                        ));
                    }
                    if radius * 1e3 > 5.0 {
                        options.push((t, false, "radius", scaled(table.get("radius")?, 1e3), "a radius in mm"));
                    }
                }
                "shaft" => {
                    if get("length")? * 1e3 > 20.0 {
                        options.push((t, false, "length", scaled(table.get("length")?, 1e3), "a length in mm"));
                    }
                    let d = table.get("outer_diameter")?;
                    if numbers(d).iter().all(|x| x * 1e3 > 5.0) {
                        options.push((t, false, "outer_diameter", scaled(d, 1e3), "a diameter in mm"));
                    }
                }
                "disc" if table.has("outer_diameter") => {
                    if get("outer_diameter")? * 1e3 > 5.0 {
                        let v = scaled(table.get("outer_diameter")?, 1e3);
                        options.push((t, false, "outer_diameter", v, "a diameter in mm"));
                    }
                    if get("width")? * 1e3 > 5.0 {
                        options.push((t, false, "width", scaled(table.get("width")?, 1e3), "a width in mm"));
                    }
                }
                "material" => {
                    let e = table.get("youngs_modulus")?;
                    options.push((t, false, "youngs_modulus", scaled(e, 1e-9), "E in GPa"));
                    options.push((t, false, "youngs_modulus", scaled(e, 1e-6), "E in MPa"));
                    if let Some(gm) = table.get("shear_modulus") {
                        options.push((t, false, "shear_modulus", scaled(gm, 1e-9), "G in GPa"));
                    }
                    options.push((t, false, "density", scaled(table.get("density")?, 1e-3), "ρ in g/cm³"));
                }
                "unbalance" => {
                    let m = get("magnitude")?;
                    if m * 1e6 > 1.0 || m * 1e6 > 0.01 * rotor_mass * 1.001 {
                        options.push((t, false, "magnitude", scaled(table.get("magnitude")?, 1e6), "g·mm for kg·m"));
                    }
                }
                _ => {}
            }
            Some(())
        };
        slips();
        if let Some(sub) = &table.sub {
            if let Some(gap) = sub.fields.iter().find(|(k, _)| k == "gap") {
                if numbers(&gap.1)[0] * 1e3 > 0.01 {
                    options.push((t, true, "gap", scaled(&gap.1, 1e3), "a gap in mm"));
                }
            }
        }
    }
    if options.is_empty() {
        return None;
    }
    let (t, sub, field, value, what) = options.swap_remove(r.random_range(0..options.len()));
    set_field(&mut g.doc, t, sub, field, value.clone());
    Some(expect_at(&g.doc, t, sub, field, format!("{what}: {field} = {value}")))
}

fn bad_node(r: &mut StdRng, g: &mut Gen) -> Option<Expect> {
    let mut options = Vec::new();
    for (t, table) in g.doc.tables.iter().enumerate() {
        for f in ["node", "nodes"] {
            if table.has(f) {
                options.push((t, f));
            }
        }
    }
    if options.is_empty() {
        return None;
    }
    let (t, field) = options[r.random_range(0..options.len())];
    let last = g.first + g.nodes as i64 - 1;
    let n = if r.random_bool(0.6) { last + 1 + r.random_range(0..5) } else { g.first - 1 - r.random_range(0..3) };
    let value = if field == "node" {
        n.to_string()
    } else {
        let mut v = numbers(g.doc.tables[t].get("nodes")?);
        let k = r.random_range(0..v.len());
        v[k] = n as f64;
        format!("[{}]", v.iter().map(|x| (*x as i64).to_string()).collect::<Vec<_>>().join(", "))
    };
    g.doc.tables[t].set(field, value);
    let mut e = Expect::field(&g.doc, t, field, format!("{field} {n} (nodes {} to {last})", g.first));
    e.says = Some("does not exist");
    Some(e)
}

fn few_bearings(r: &mut StdRng, g: &mut Gen) -> Option<Expect> {
    let keep = r.random_range(0..=1usize);
    let bearings = g.doc.of("bearing");
    let kept = (keep == 1).then(|| bearings[r.random_range(0..bearings.len())]);
    let mut removed_pedestals = Vec::new();
    for &b in &bearings {
        if Some(b) != kept {
            if let Some(p) = g.doc.tables[b].get("pedestal").and_then(string_value) {
                removed_pedestals.push(p);
            }
        }
    }
    let peds: Vec<(usize, String)> = g.doc.of("pedestal").into_iter().map(|p| (p, g.doc.pedestal_name(p))).collect();
    let drop: Vec<usize> = (0..g.doc.tables.len())
        .filter(|&t| {
            let table = &g.doc.tables[t];
            (table.kind == "bearing" && Some(t) != kept)
                || peds.iter().any(|(p, name)| *p == t && removed_pedestals.contains(name))
                || (table.kind == "probe"
                    && table.get("pedestal").and_then(string_value).is_some_and(|p| removed_pedestals.contains(&p)))
        })
        .collect();
    // Pedestals named by default change their numbers when one before them goes: name them.
    for (p, name) in &peds {
        if !g.doc.tables[*p].has("name") {
            g.doc.tables[*p].set("name", quoted(name));
        }
    }
    for t in drop.into_iter().rev() {
        g.doc.tables.remove(t);
    }
    Some(Expect { says: Some("[[bearing]]"), what: format!("{keep} bearing(s)"), ..Expect::default() })
}

fn zero_length(r: &mut StdRng, g: &mut Gen) -> Option<Expect> {
    let shafts = g.doc.of("shaft");
    let t = shafts[r.random_range(0..shafts.len())];
    let zero = pick(r, &["0", "0.0", "-0.0", "0e0", "0.0e-3"]);
    g.doc.tables[t].set("length", zero.into());
    Some(Expect::field(&g.doc, t, "length", format!("length = {zero}")))
}

fn rub_without_clearance(r: &mut StdRng, g: &mut Gen) -> Option<Expect> {
    let mut rubs = g.doc.of("rub");
    if rubs.is_empty() {
        let mut t = Table::new("rub", true);
        t.set("node", (g.first + r.random_range(0..g.nodes as i64)).to_string());
        t.set("stiffness", "1e7".into());
        t.set("friction", "0.2".into());
        t.set("radius", "0.05".into());
        g.doc.tables.push(t);
        rubs.push(g.doc.tables.len() - 1);
    }
    let t = rubs[r.random_range(0..rubs.len())];
    g.doc.tables[t].remove("clearance");
    Some(Expect {
        fields: vec!["clearance".into()],
        missing: Some("clearance".into()),
        at: vec![Loc::Header(t)],
        element: Some(g.doc.label(t)),
        what: "a rub without `clearance`".into(),
        ..Expect::default()
    })
}

/// Required fields whose absence the parser must name.
fn required(table: &Table) -> Vec<&'static str> {
    let mut v: Vec<&'static str> = match table.kind {
        "rotor" => vec!["name"],
        "material" => vec!["name", "density", "youngs_modulus", "poisson_ratio", "shear_modulus"],
        "shaft" => vec!["length", "outer_diameter", "material"],
        "disc" => vec!["node", "polar_inertia", "diametral_inertia", "outer_diameter", "width", "material"],
        "pedestal" => vec!["mass", "stiffness"],
        "bearing" => vec!["node", "type", "length", "diameter", "clearance", "viscosity"],
        "rub" => vec!["node", "clearance", "stiffness", "friction", "radius"],
        "unbalance" => vec!["node", "magnitude"],
        "probe" => vec!["name", "node", "nodes", "pedestal"],
        "damping" => vec!["xi1", "xi2"],
        _ => vec![],
    };
    v.retain(|f| table.has(f));
    v
}

fn missing_field(r: &mut StdRng, g: &mut Gen) -> Option<Expect> {
    let mut options: Vec<(usize, bool, &'static str)> = Vec::new();
    for (t, table) in g.doc.tables.iter().enumerate() {
        options.extend(required(table).into_iter().map(|f| (t, false, f)));
        if table.sub.is_some() {
            options.extend([(t, true, "bolt_stiffness"), (t, true, "gap")]);
        }
    }
    let (t, sub, field) = options[r.random_range(0..options.len())];
    fields_of_mut(&mut g.doc, t, sub).retain(|(k, _)| k != field);
    Some(Expect {
        fields: vec![field.into()],
        missing: Some(field.into()),
        at: vec![if sub { Loc::SubHeader(t) } else { Loc::Header(t) }],
        element: Some(if sub { g.doc.sub_label(t) } else { g.doc.label(t) }),
        what: format!("no `{field}` in {}", kind_of(&g.doc, t, sub)),
        ..Expect::default()
    })
}

fn missing_material(r: &mut StdRng, g: &mut Gen) -> Option<Expect> {
    let users: Vec<usize> = (0..g.doc.tables.len())
        .filter(|&t| g.doc.tables[t].has("material") && g.doc.tables[t].kind != "material")
        .collect();
    let t = users[r.random_range(0..users.len())];
    match r.random_range(0..3) {
        0 => {
            g.doc.tables[t].set("material", quoted("unobtainium"));
            Some(Expect::field(&g.doc, t, "material", "material = \"unobtainium\"".into()))
        }
        1 => {
            g.doc.tables[t].remove("material");
            Some(Expect {
                fields: vec!["material".into()],
                missing: Some("material".into()),
                at: vec![Loc::Header(t)],
                element: Some(g.doc.label(t)),
                what: "no `material`".into(),
                ..Expect::default()
            })
        }
        _ => {
            g.doc.tables.retain(|x| x.kind != "material");
            let first = g.doc.of("shaft")[0];
            Some(Expect::field(&g.doc, first, "material", "no [[material]] at all".into()))
        }
    }
}

fn duplicate_name(r: &mut StdRng, g: &mut Gen) -> Option<Expect> {
    let kinds = ["material", "disc", "pedestal", "bearing", "rub", "probe"];
    let kind = pick(r, &kinds);
    let tables = g.doc.of(kind);
    let (i, j) = match tables.len() {
        0 => return None,
        1 if kind == "material" => {
            let copy = g.doc.tables[tables[0]].clone();
            g.doc.tables.insert(tables[0] + 1, copy);
            (tables[0], tables[0] + 1)
        }
        1 => return None,
        n => {
            let a = r.random_range(0..n - 1);
            (tables[a], tables[r.random_range(a + 1..n)])
        }
    };
    let name = match g.doc.tables[i].name() {
        Some(n) => n,
        None => {
            g.doc.tables[i].set("name", quoted("twin"));
            "twin".into()
        }
    };
    g.doc.tables[j].set("name", quoted(&name));
    Some(Expect::field(&g.doc, j, "name", format!("two [[{kind}]] named \"{name}\"")))
}

fn odd_modes(r: &mut StdRng, g: &mut Gen) -> Option<Expect> {
    let t = match g.doc.of("reduction").first() {
        Some(&t) => t,
        None => {
            g.doc.tables.push(Table::new("reduction", false));
            g.doc.tables.len() - 1
        }
    };
    let m = 2 * r.random_range(0..12) + 1;
    g.doc.tables[t].remove("max_frequency");
    g.doc.tables[t].set("modes", m.to_string());
    Some(Expect::field(&g.doc, t, "modes", format!("modes = {m}")))
}

fn inner_ge_outer(r: &mut StdRng, g: &mut Gen) -> Option<Expect> {
    let options: Vec<usize> = (0..g.doc.tables.len())
        .filter(|&t| matches!(g.doc.tables[t].kind, "shaft" | "disc") && g.doc.tables[t].has("outer_diameter"))
        .collect();
    if options.is_empty() {
        return None;
    }
    let t = options[r.random_range(0..options.len())];
    let outer = numbers(g.doc.tables[t].get("outer_diameter")?);
    let factor = if r.random_bool(0.3) { 1.0 } else { uniform(r, 1.0, 1.5) };
    let value = if outer.len() == 2 && outer[0] != outer[1] {
        // One end too wide, the other sound.
        let end = r.random_range(0..2);
        let mut inner = [outer[0] * 0.5, outer[1] * 0.5];
        inner[end] = outer[end] * factor;
        format!("[{:?}, {:?}]", inner[0], inner[1])
    } else {
        format!("{:?}", outer[0] * factor)
    };
    g.doc.tables[t].set("inner_diameter", value.clone());
    Some(Expect::field(&g.doc, t, "inner_diameter", format!("inner_diameter = {value} (outer {outer:?})")))
}

fn idle_pedestal(r: &mut StdRng, g: &mut Gen) -> Option<Expect> {
    let bearings = g.doc.of("bearing");
    let on_pedestal: Vec<usize> = bearings.iter().copied().filter(|&b| g.doc.tables[b].has("pedestal")).collect();
    match r.random_range(0..3) {
        0 => {
            // Pedestals named by default would change their numbers: name them.
            for p in g.doc.of("pedestal") {
                if !g.doc.tables[p].has("name") {
                    let name = quoted(&g.doc.pedestal_name(p));
                    g.doc.tables[p].set("name", name);
                }
            }
            let spare = pedestal(r, Some("spare"));
            let at = r.random_range(0..=g.doc.tables.len());
            g.doc.tables.insert(at, spare);
        }
        1 if !on_pedestal.is_empty() => {
            let b = on_pedestal[r.random_range(0..on_pedestal.len())];
            g.doc.tables[b].remove("pedestal");
        }
        _ if !on_pedestal.is_empty() => {
            let b = on_pedestal[r.random_range(0..on_pedestal.len())];
            let others: Vec<usize> = bearings.iter().copied().filter(|&o| o != b).collect();
            let o = others[r.random_range(0..others.len())];
            let p = g.doc.tables[b].get("pedestal").map(str::to_string);
            g.doc.tables[o].set("pedestal", p?);
        }
        _ => return None,
    }
    // The first pedestal (in order) that carries other than one bearing.
    let idle = g.doc.of("pedestal").into_iter().find(|&p| {
        let name = quoted(&g.doc.pedestal_name(p));
        g.doc.of("bearing").iter().filter(|&&b| g.doc.tables[b].get("pedestal") == Some(name.as_str())).count() != 1
    })?;
    Some(Expect {
        at: vec![Loc::Header(idle)],
        element: Some(g.doc.label(idle)),
        says: Some("carries"),
        what: format!("pedestal \"{}\" carries no bearing or two", g.doc.pedestal_name(idle)),
        ..Expect::default()
    })
}

fn wrong_type(r: &mut StdRng, g: &mut Gen) -> Option<Expect> {
    let (t, sub) = some_table(r, &g.doc);
    let fields = fields_of(&g.doc, t, sub);
    if fields.is_empty() {
        return None;
    }
    let (field, value) = fields[r.random_range(0..fields.len())].clone();
    let bad = match field.as_str() {
        "name" | "material" | "type" | "casing" | "pedestal" | "tag" | "description" | "source" => {
            pick(r, &["7", "true", "[\"a\"]", "{ a = 1 }"]).to_string()
        }
        "enabled" => pick(r, &["\"yes\"", "1"]).to_string(),
        "count" | "node" | "first_node" | "modes" => pick(r, &["2.5", "\"3\"", "true", "2.0"]).to_string(),
        "centre" => pick(r, &["\"middle\"", "5", "[\"a\", \"b\"]"]).to_string(),
        "directions" => pick(r, &["\"x\"", "[1]", "true"]).to_string(),
        "nodes" => pick(r, &["3", "\"1, 2\"", "[1.5]"]).to_string(),
        _ if value.starts_with('"') => return None,
        _ => {
            if r.random_bool(0.5) {
                quoted(&value)
            } else {
                pick(r, &["true", "{ value = 1 }", "\"x\""]).to_string()
            }
        }
    };
    set_field(&mut g.doc, t, sub, &field, bad.clone());
    Some(expect_at(&g.doc, t, sub, &field, format!("{field} = {bad}")))
}

/// Breaks the rendered text on one line: the line and what was done.
fn invalid_toml(r: &mut StdRng, text: &str, lines: &Lines) -> Option<(String, usize, String)> {
    let mut all: Vec<usize> = lines.header.clone();
    all.extend(lines.fields.iter().flatten());
    let line = all[r.random_range(0..all.len())];
    let mut rows: Vec<String> = text.lines().map(str::to_string).collect();
    let row = rows[line - 1].clone();
    let (new, at, what) = if row.starts_with('[') {
        let new = if row.starts_with("[[") { row.replacen("]]", "]", 1) } else { row.replacen(']', "", 1) };
        (vec![new], line, "a header's bracket dropped")
    } else {
        let (key, rest) = row.split_once('=')?;
        let value = rest.split('#').next().unwrap_or("").trim();
        match r.random_range(0..5) {
            0 => (vec![format!("{} {}", key.trim(), rest.trim())], line, "no `=`"),
            1 => (vec![format!("{key}=")], line, "no value"),
            2 if value.starts_with('"') => {
                (vec![format!("{key}= {}", value.trim_end_matches('"'))], line, "an unterminated string")
            }
            3 if value.starts_with('"') && !value.contains(' ') => {
                (vec![format!("{key}= {}", value.trim_matches('"'))], line, "a string without quotes")
            }
            4 => (vec![row.clone(), format!("{key}= 1")], line + 1, "a key given twice"),
            _ => (vec![format!("{key}= 0.0.4")], line, "a number with two points"),
        }
    };
    rows.splice(line - 1..line, new);
    Some((rows.join("\n") + "\n", at, what.into()))
}

// --- the checks ---

/// The outcome of a run.
#[derive(Debug, Default)]
pub struct Report {
    /// Files by mode (`valid` or how it was broken).
    pub files: BTreeMap<&'static str, u64>,
    /// Valid files parsed.
    pub parsed: u64,
    /// Broken files refused with an error naming what was broken, by mode.
    pub refused: BTreeMap<&'static str, u64>,
    /// The refusals' messages, numbers and names elided, by kind.
    pub refusal_kinds: BTreeMap<String, u64>,
    /// Linear models built, by order.
    pub models: BTreeMap<&'static str, u64>,
    /// Models checked at rest (0 rpm).
    pub at_rest: u64,
    /// Static equilibria converged.
    pub converged: u64,
    /// Equilibria refused, by message (numbers elided).
    pub equilibrium_errors: BTreeMap<String, u64>,
    /// Models linearised, and the modes they have below their limit.
    pub linearised: u64,
    /// Modes found (linearised models and shafts on supports).
    pub modes: u64,
    /// Largest relative imbalance of the ground's reaction and the weight,
    /// and where.
    pub worst_balance: f64,
    /// The file and model of [`Self::worst_balance`].
    pub worst_balance_at: String,
    /// Summaries made.
    pub summaries: u64,
    /// Panics anywhere.
    pub panics: Findings,
    /// A valid file refused, or parsed to another rotor than generated.
    pub valid_refused: Findings,
    /// A broken file accepted.
    pub broken_accepted: Findings,
    /// A broken file refused with an error that does not name what was broken.
    pub not_named: Findings,
    /// A NaN or infinity in a number returned.
    pub not_finite: Findings,
    /// The ground's reaction does not carry the weight.
    pub balance: Findings,
    /// Examples of equilibria refused (not failures: counted above).
    pub equilibrium_examples: Findings,
}

fn merge_findings(a: &mut Findings, b: Findings) {
    a.count += b.count;
    a.first.extend(b.first);
    a.first.sort_by_key(|f| f.case);
    a.first.truncate(5);
}

fn merge_counts<K: Ord>(a: &mut BTreeMap<K, u64>, b: BTreeMap<K, u64>) {
    for (k, v) in b {
        *a.entry(k).or_default() += v;
    }
}

impl Report {
    /// Whether nothing went wrong.
    pub fn clean(&self) -> bool {
        self.findings() == 0
    }

    /// Number of findings.
    pub fn findings(&self) -> u64 {
        [&self.panics, &self.valid_refused, &self.broken_accepted, &self.not_named, &self.not_finite, &self.balance]
            .iter()
            .map(|f| f.count)
            .sum()
    }

    fn merge(&mut self, o: Report) {
        merge_counts(&mut self.files, o.files);
        self.parsed += o.parsed;
        merge_counts(&mut self.refused, o.refused);
        merge_counts(&mut self.refusal_kinds, o.refusal_kinds);
        merge_counts(&mut self.models, o.models);
        self.at_rest += o.at_rest;
        self.converged += o.converged;
        merge_counts(&mut self.equilibrium_errors, o.equilibrium_errors);
        self.linearised += o.linearised;
        self.modes += o.modes;
        if o.worst_balance > self.worst_balance {
            (self.worst_balance, self.worst_balance_at) = (o.worst_balance, o.worst_balance_at);
        }
        self.summaries += o.summaries;
        merge_findings(&mut self.panics, o.panics);
        merge_findings(&mut self.valid_refused, o.valid_refused);
        merge_findings(&mut self.broken_accepted, o.broken_accepted);
        merge_findings(&mut self.not_named, o.not_named);
        merge_findings(&mut self.not_finite, o.not_finite);
        merge_findings(&mut self.balance, o.balance);
        merge_findings(&mut self.equilibrium_examples, o.equilibrium_examples);
    }

    /// Prints the report.
    pub fn print(&self) {
        let total: u64 = self.files.values().sum();
        let valid = self.files.get("valid").copied().unwrap_or(0);
        println!("rotor files: {total} files, {valid} valid, {} broken", total - valid);
        println!("  files by mode: {:?}", self.files);
        println!("  valid files parsed: {} of {valid}; summaries {}", self.parsed, self.summaries);
        let refused: u64 = self.refused.values().sum();
        println!("  broken files refused naming what was broken: {refused} of {} {:?}", total - valid, self.refused);
        let mut kinds: Vec<(&String, &u64)> = self.refusal_kinds.iter().collect();
        kinds.sort_by(|a, b| b.1.cmp(a.1).then(a.0.cmp(b.0)));
        println!("  refusals by kind ({} kinds; the 15 most frequent):", kinds.len());
        for (k, n) in kinds.iter().take(15) {
            println!("    {n:>6}  {k}");
        }
        println!("  linear models built: {:?}, {} of them checked at rest", self.models, self.at_rest);
        let refused_eq: u64 = self.equilibrium_errors.values().sum();
        println!("  static equilibria: {} converged, {refused_eq} refused", self.converged);
        for (k, n) in &self.equilibrium_errors {
            println!("    {n:>6}  {k}");
        }
        println!("  linearised models: {}; modes found: {}", self.linearised, self.modes);
        println!(
            "  worst ground-reaction imbalance: {:e} of the weight (limit {BALANCE:e}), {}",
            self.worst_balance, self.worst_balance_at
        );
        self.panics.print("panics");
        self.valid_refused.print("valid files refused or misread");
        self.broken_accepted.print("broken files accepted");
        self.not_named.print("broken files refused without naming what was broken");
        self.not_finite.print("NaN or infinite numbers returned");
        self.balance.print("ground reaction not carrying the weight");
        self.equilibrium_examples.print("examples of equilibria refused (not findings)");
    }
}

/// A message with its numbers and quoted names elided (`#`, `"…"`).
pub fn kind(message: &str) -> String {
    let mut out = String::new();
    let mut chars = message.chars().peekable();
    let mut prev = ' ';
    while let Some(c) = chars.next() {
        if c == '"' {
            for d in chars.by_ref() {
                if d == '"' {
                    break;
                }
            }
            out.push_str("\"…\"");
        } else if c.is_ascii_digit() && !(prev.is_alphanumeric() || prev == '_') {
            while let Some(&d) = chars.peek() {
                let exponent_sign = (d == '-' || d == '+') && matches!(out.chars().last(), Some('e'));
                if d.is_ascii_digit() || d == '.' || d == 'e' || exponent_sign {
                    chars.next();
                } else {
                    break;
                }
            }
            out.push('#');
        } else {
            out.push(c);
        }
        prev = c;
    }
    out
}

/// Keeps a finding; the first few with their file written to a temporary path.
fn add(findings: &mut Findings, seed: u64, case: u64, text: &str, what: String) {
    let mut what = format!("seed {seed}: {what}");
    if findings.first.len() < 5 {
        let dir = std::env::temp_dir().join("rotorbed-fuzz-rotor-files");
        let path: PathBuf = dir.join(format!("seed-{seed}-file-{case}.toml"));
        match std::fs::create_dir_all(&dir).and_then(|_| std::fs::write(&path, text)) {
            Ok(()) => what.push_str(&format!(" [file: {}]", path.display())),
            Err(e) => what.push_str(&format!(" [file not written: {e}]")),
        }
    }
    findings.add(case, what);
}

fn finite_matrices(m: &Matrices) -> bool {
    [&m.m, &m.c, &m.g, &m.k].iter().all(|a| a.iter().all(|v| v.is_finite()))
}

/// The name the parser is given for file `case`.
fn file_name(case: u64) -> String {
    format!("fuzz/rotor-{case}.toml")
}

fn resolve(loc: &Loc, doc: &Doc, lines: &Lines) -> Option<usize> {
    let field_line =
        |fields: &Vec<Field>, at: &Vec<usize>, f: &str| fields.iter().position(|(k, _)| k == f).map(|i| at[i]);
    match loc {
        Loc::Field(t, f) => field_line(&doc.tables[*t].fields, &lines.fields[*t], f),
        Loc::SubField(t, f) => field_line(&doc.tables[*t].sub.as_ref()?.fields, &lines.sub_fields[*t], f),
        Loc::Header(t) => Some(lines.header[*t]),
        Loc::SubHeader(t) => lines.sub_header[*t],
        Loc::Top(i) => Some(lines.top[*i]),
        Loc::Line(l) => Some(*l),
    }
}

/// Whether the error names what was broken; what is wrong with it if not.
fn names(e: &RotorFileError, file: &str, expect: &Expect, lines: &[usize]) -> Result<(), String> {
    let mut wrong = Vec::new();
    if e.file != file || !e.to_string().starts_with(file) {
        wrong.push(format!("the file is `{}`, not `{file}`", e.file));
    }
    if !expect.fields.is_empty() {
        let named = expect.fields.iter().any(|f| e.field.as_deref() == Some(f.as_str()));
        let missing =
            expect.missing.as_ref().is_some_and(|f| e.field.is_none() && e.message.contains(&format!("`{f}`")));
        if !(named || missing) {
            wrong.push(format!("it names the field {:?}, not one of {:?}", e.field, expect.fields));
        }
    }
    if !lines.is_empty() && !e.line.is_some_and(|l| lines.contains(&l)) {
        wrong.push(format!("it names the line {:?}, not one of {lines:?}", e.line));
    }
    if let Some(element) = &expect.element {
        if e.element.as_deref() != Some(element.as_str()) {
            wrong.push(format!("it names the element {:?}, not {element:?}", e.element));
        }
    }
    if let Some(words) = expect.says {
        if !e.message.contains(words) {
            wrong.push(format!("its message does not say {words:?}"));
        }
    }
    if wrong.is_empty() {
        Ok(())
    } else {
        Err(wrong.join("; "))
    }
}

/// One file: generated, maybe broken, parsed, and a valid one's models checked.
fn one(report: &mut Report, seed: u64, case: u64, show: bool) {
    let mut r = rng(seed, case);
    let g = generate(&mut r);
    let file = file_name(case);
    let mode: &'static str = if r.random_bool(0.6) { "valid" } else { BROKEN[r.random_range(0..BROKEN.len())] };
    if mode == "valid" {
        let (text, _) = render(&g.doc);
        if show {
            println!("--- file {case} (valid) ---\n{text}");
        }
        *report.files.entry("valid").or_default() += 1;
        valid(report, &mut r, seed, case, &g, &text, show);
        return;
    }
    // The valid file first: the unit slips of an unbalance need its mass.
    let (base_text, _) = render(&g.doc);
    let rotor_mass = match guarded(|| Rotor::from_toml(&base_text, &file)) {
        Ok(Ok(rotor)) => rotor.rotor_mass(),
        _ => f64::INFINITY,
    };
    // Break it (another way when this one does not apply to the rotor).
    let mut chosen = mode;
    let mut broken = None;
    for attempt in 0..30 {
        if attempt > 0 {
            chosen = BROKEN[r.random_range(0..BROKEN.len())];
        }
        let mut trial = g.clone();
        if chosen == "invalid_toml" {
            let (text, lines) = render(&trial.doc);
            if let Some((text, line, what)) = invalid_toml(&mut r, &text, &lines) {
                let e = Expect { at: vec![Loc::Line(line)], says: Some("not valid TOML"), what, ..Expect::default() };
                broken = Some((text, e, Lines::default(), trial));
                break;
            }
            continue;
        }
        let e = match chosen {
            "unknown_field" => unknown_field(&mut r, &mut trial),
            "misspelt_field" => misspelt_field(&mut r, &mut trial),
            "out_of_range" => out_of_range(&mut r, &mut trial),
            "unit_slip" => unit_slip(&mut r, &mut trial, rotor_mass),
            "bad_node" => bad_node(&mut r, &mut trial),
            "few_bearings" => few_bearings(&mut r, &mut trial),
            "zero_length" => zero_length(&mut r, &mut trial),
            "rub_without_clearance" => rub_without_clearance(&mut r, &mut trial),
            "missing_field" => missing_field(&mut r, &mut trial),
            "missing_material" => missing_material(&mut r, &mut trial),
            "duplicate_name" => duplicate_name(&mut r, &mut trial),
            "odd_modes" => odd_modes(&mut r, &mut trial),
            "inner_ge_outer" => inner_ge_outer(&mut r, &mut trial),
            "idle_pedestal" => idle_pedestal(&mut r, &mut trial),
            _ => wrong_type(&mut r, &mut trial),
        };
        if let Some(e) = e {
            let (text, lines) = render(&trial.doc);
            broken = Some((text, e, lines, trial));
            break;
        }
    }
    let Some((text, expect, lines, trial)) = broken else {
        *report.files.entry("unbreakable").or_default() += 1;
        return;
    };
    *report.files.entry(chosen).or_default() += 1;
    if show {
        println!("--- file {case} ({chosen}: {}) ---\n{text}", expect.what);
    }
    let at: Vec<usize> = expect.at.iter().filter_map(|l| resolve(l, &trial.doc, &lines)).collect();
    match guarded(|| Rotor::from_toml(&text, &file)) {
        Err(panic) => {
            add(&mut report.panics, seed, case, &text, format!("{chosen} ({}): parsing panicked: {panic}", expect.what))
        }
        Ok(Ok(_)) => {
            add(&mut report.broken_accepted, seed, case, &text, format!("{chosen} ({}): accepted", expect.what))
        }
        Ok(Err(e)) => {
            *report.refusal_kinds.entry(kind(&e.message)).or_default() += 1;
            match names(&e, &file, &expect, &at) {
                Ok(()) => *report.refused.entry(chosen).or_default() += 1,
                Err(wrong) => {
                    add(&mut report.not_named, seed, case, &text, format!("{chosen} ({}): {wrong}: «{e}»", expect.what))
                }
            }
        }
    }
}

fn valid(report: &mut Report, r: &mut StdRng, seed: u64, case: u64, g: &Gen, text: &str, show: bool) {
    let file = file_name(case);
    let rotor = match guarded(|| Rotor::from_toml(text, &file)) {
        Err(panic) => return add(&mut report.panics, seed, case, text, format!("parsing panicked: {panic}")),
        Ok(Err(e)) => return add(&mut report.valid_refused, seed, case, text, format!("refused: {e}")),
        Ok(Ok(rotor)) => rotor,
    };
    if rotor.n_nodes() != g.nodes || rotor.bearings.len() != g.bearings || rotor.first_node as i64 != g.first {
        let what = format!(
            "read as {} nodes from {}, {} bearings; written {} from {}, {}",
            rotor.n_nodes(),
            rotor.first_node,
            rotor.bearings.len(),
            g.nodes,
            g.first,
            g.bearings
        );
        return add(&mut report.valid_refused, seed, case, text, what);
    }
    report.parsed += 1;
    match guarded(|| rotorbed::cli::rotor::summary(&rotor)) {
        Err(panic) => add(&mut report.panics, seed, case, text, format!("summary panicked: {panic}")),
        Ok(s) => {
            report.summaries += 1;
            let numbers = [s.length, s.mass].into_iter().chain(s.bending_hz.iter().copied()).chain(s.resolves_hz);
            if !numbers.clone().all(f64::is_finite) {
                add(&mut report.not_finite, seed, case, text, format!("summary: {s:?}"));
            }
        }
    }
    let speed = if r.random_bool(0.1) { 0.0 } else { r.random_range(0.0..=TOP_RPM) * RPM };
    let max_hz = log_uniform(r, 100.0, 3000.0);
    let support = log_uniform(r, 1e6, 1e10);
    if show {
        println!("--- file {case}: models at {speed} rad/s, modes below {max_hz} Hz, supports of {support:e} N/m");
    }
    let weight = GRAVITY * (rotor.rotor_mass() + rotor.pedestals.iter().map(|p| p.mass).sum::<f64>());
    for (order, name) in [(Order::Full, "full"), (Order::Reduced, "reduced")] {
        let at = format!("{name} model at {:.1} rpm", speed / RPM);
        let model = match guarded(|| LinearModel::new(&rotor, order)) {
            Err(panic) => {
                add(&mut report.panics, seed, case, text, format!("LinearModel::new ({name}): {panic}"));
                continue;
            }
            Ok(m) => m,
        };
        *report.models.entry(name).or_default() += 1;
        report.at_rest += u64::from(speed == 0.0);
        match guarded(|| model.base(speed)) {
            Err(panic) => add(&mut report.panics, seed, case, text, format!("{at}: base: {panic}")),
            Ok(m) if !finite_matrices(&m) => {
                add(&mut report.not_finite, seed, case, text, format!("{at}: base matrices"))
            }
            Ok(_) => {}
        }
        match guarded(|| model.equilibrium(speed, GRAVITY)) {
            Err(panic) => add(&mut report.panics, seed, case, text, format!("{at}: equilibrium: {panic}")),
            Ok(Err(e)) => {
                let at_rest = if speed == 0.0 { "at rest: " } else { "" };
                *report.equilibrium_errors.entry(format!("{at_rest}{}", kind(&e))).or_default() += 1;
                add(&mut report.equilibrium_examples, seed, case, text, format!("{at}: {e}"));
            }
            Ok(Ok(u)) => {
                report.converged += 1;
                if !u.iter().all(|v| v.is_finite()) {
                    add(&mut report.not_finite, seed, case, text, format!("{at}: equilibrium {u:?}"));
                } else {
                    match guarded(|| model.ground_reaction(&u, speed)) {
                        Err(panic) => {
                            add(&mut report.panics, seed, case, text, format!("{at}: ground_reaction: {panic}"))
                        }
                        Ok([rx, ry]) => {
                            let off = (ry - weight).abs().max(rx.abs()) / weight;
                            if off > report.worst_balance {
                                report.worst_balance = off;
                                report.worst_balance_at = format!("file {case}, {at}");
                            }
                            if off.is_nan() || off > BALANCE {
                                let what = format!(
                                    "{at}: the ground holds [{rx:e}, {ry:e}] N of a weight {weight:e} N ({off:e})"
                                );
                                add(&mut report.balance, seed, case, text, what);
                            }
                        }
                    }
                }
            }
        }
        match guarded(|| model.linearized(speed, GRAVITY)) {
            Err(panic) => add(&mut report.panics, seed, case, text, format!("{at}: linearized: {panic}")),
            Ok(Err(_)) => {} // the equilibrium's error, counted above
            Ok(Ok(m)) => {
                report.linearised += 1;
                if !finite_matrices(&m) {
                    add(&mut report.not_finite, seed, case, text, format!("{at}: linearised matrices"));
                }
                modes(report, seed, case, text, &model, &m, speed, max_hz, &format!("{at}: linearised modes"));
            }
        }
        let on_supports = model.on_supports(support);
        let what = format!("{at}: modes on supports of {support:e} N/m");
        modes(report, seed, case, text, &model, &on_supports, speed, max_hz, &what);
    }
}

#[allow(clippy::too_many_arguments)]
fn modes(
    report: &mut Report,
    seed: u64,
    case: u64,
    text: &str,
    model: &LinearModel,
    m: &Matrices,
    speed: f64,
    max_hz: f64,
    what: &str,
) {
    match guarded(|| model.modes(m, speed, max_hz, OSCILLATORY_DAMPING_RATIO)) {
        Err(panic) => add(&mut report.panics, seed, case, text, format!("{what}: {panic}")),
        Ok(found) => {
            report.modes += found.len() as u64;
            if !found.iter().all(|m| m.frequency_hz.is_finite() && m.damping_ratio.is_finite()) {
                add(&mut report.not_finite, seed, case, text, format!("{what}: {found:?}"));
            }
        }
    }
}

/// Runs files `skip .. skip + files` of the run seeded with `seed` on
/// `threads` threads; `show`: print each file.
pub fn run(seed: u64, files: u64, skip: u64, threads: usize, show: bool) -> Report {
    let next = AtomicU64::new(skip);
    let end = skip.saturating_add(files);
    let reports: Vec<Report> = std::thread::scope(|s| {
        let workers: Vec<_> = (0..threads.max(1))
            .map(|_| {
                s.spawn(|| {
                    let dog = Watchdog::start("rotor files", seed, Duration::from_secs(120));
                    let mut report = Report::default();
                    loop {
                        let case = next.fetch_add(1, Ordering::Relaxed);
                        if case >= end {
                            break;
                        }
                        dog.case(case);
                        if let Err(panic) = guarded(|| one(&mut report, seed, case, show)) {
                            report.panics.add(case, format!("seed {seed}: the fuzzer itself panicked: {panic}"));
                        }
                    }
                    report
                })
            })
            .collect();
        workers.into_iter().map(|w| w.join().expect("a worker's panics are caught")).collect()
    });
    let mut report = Report::default();
    for r in reports {
        report.merge(r);
    }
    report
}
