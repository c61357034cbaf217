//! Rotors that ROSS saved (ross-rotordynamics, `Rotor.save("rotor.toml")`)
//! into rotor files: one table an element (`ShaftElement_<tag>`,
//! `DiskElement_<tag>`, `BearingElement_<tag>`, `SealElement_<tag>`, with
//! `.material` sub-tables), translated field by field into the rotor file
//! of docs/rotor-file.md, which the rotor file's own reader then checks.
//! `rotorbed import-ross` writes that file; `--rotor` reads a ROSS file
//! through it, so what runs is what the import writes.
//!
//! Kept: ROSS's node numbers (`first_node = 0`) and tags (as names, made
//! identifiers: `Disk 0` is `Disk_0`), every element's values, bearing
//! and seal coefficients against speed with ROSS's rule between and beyond
//! the table's speeds, the Rayleigh `alpha`, `beta` of `[parameters]`
//! (ROSS applies them to the assembled shaft and discs, as rotorbed does),
//! and each shaft element's own `alpha`, `beta` (the rotor's `[damping]`
//! where they are one pair, else on each `[[shaft]]`: ElementDamping).
//! A probe is added at every disc and bearing, so that a simulation has
//! outputs.
//!
//! ROSS's pedestal, a `PointMass` beyond the shaft on a bearing to the
//! ground with a bearing linked to it (`n_link`), is a rotorbed
//! `[[pedestal]]` carrying that bearing; a point mass on the shaft, a disc
//! without inertia ([`supports`]).
//!
//! Refused, with the table named and what to do instead: what rotorbed
//! does not model (point masses and links that are no pedestal, bearing
//! mass coefficients, magnetic bearings, couplings and other element
//! types, shaft elements without shear, rotary inertia or gyroscopics,
//! axial load or torque)
//! — never dropped. The axial `kzz`, `czz` of a bearing act on the axial
//! motion alone, which rotorbed, lateral only, does not have: they are
//! left out and the imported file says so.

use std::collections::BTreeMap;
use std::fmt::Write;

use toml_edit::{ImDocument, Item, Table, Value};

use super::error::RotorFileError;
use super::read::Source;

mod supports;

/// Whether `text` is a rotor ROSS saved: a top-level `ross_version` or a
/// `ShaftElement_…` table.
pub fn is_ross(text: &str) -> bool {
    let Ok(doc) = ImDocument::parse(text) else { return false };
    let ross = doc.as_table().iter().any(|(k, _)| k == "ross_version" || k.starts_with("ShaftElement_"));
    ross
}

/// The element kinds ROSS saves, by their table's prefix, that a rotor
/// file has no counterpart for, and what to use instead.
const REFUSED: &[(&str, &str)] = &[
    ("MagneticBearingElement_", "a magnetic bearing: give its linearised stiffness and damping as a BearingElement"),
    ("CouplingElement_", "a coupling: rotorbed has none; model the shaft up to the coupling"),
    ("GearElement_", "a gear: rotorbed has none"),
    ("BallBearingElement_", "a ball bearing: save it as a BearingElement with its coefficients"),
    ("RollerBearingElement_", "a roller bearing: save it as a BearingElement with its coefficients"),
    ("BearingFluidFlow_", "a fluid-flow bearing: save it as a BearingElement with its coefficients"),
    ("ShaftElement6DoF_", "a 6-DoF shaft element: use ShaftElement"),
    ("DiskElement6DoF_", "a 6-DoF disk element: use DiskElement"),
    ("BearingElement6DoF_", "a 6-DoF bearing element: use BearingElement"),
];

/// A ROSS table being read: its name and position, for errors.
struct RossTable<'a> {
    source: Source<'a>,
    name: String,
    table: &'a Table,
}

impl<'a> RossTable<'a> {
    fn error(&self, field: Option<&str>, message: impl Into<String>) -> RotorFileError {
        let span = field.and_then(|f| self.table.key(f)).and_then(|k| k.span()).or_else(|| self.table.span());
        self.source.error(span, Some(&format!("[\"{}\"]", self.name)), field, message)
    }

    fn value(&self, field: &str) -> Option<&'a Value> {
        self.table.get(field).and_then(Item::as_value)
    }

    fn f64(&self, field: &str) -> Result<f64, RotorFileError> {
        self.opt_f64(field)?.ok_or_else(|| self.error(None, format!("has no `{field}`")))
    }

    fn opt_f64(&self, field: &str) -> Result<Option<f64>, RotorFileError> {
        match self.value(field) {
            None => Ok(None),
            Some(v) => number(v).map(Some).ok_or_else(|| self.error(Some(field), "must be a number")),
        }
    }

    fn usize(&self, field: &str) -> Result<usize, RotorFileError> {
        match self.value(field).and_then(Value::as_integer) {
            Some(n) if n >= 0 => Ok(n as usize),
            _ => Err(self.error(Some(field), "must be a node number (an integer from 0)")),
        }
    }

    fn str(&self, field: &str) -> Option<&'a str> {
        self.value(field).and_then(Value::as_str)
    }

    fn bool(&self, field: &str) -> Option<bool> {
        self.value(field).and_then(Value::as_bool)
    }

    fn array(&self, field: &str) -> Result<Option<Vec<f64>>, RotorFileError> {
        match self.value(field) {
            None => Ok(None),
            Some(Value::Array(a)) => a
                .iter()
                .map(number)
                .collect::<Option<Vec<f64>>>()
                .map(Some)
                .ok_or_else(|| self.error(Some(field), "must be an array of numbers")),
            Some(v) => number(v).map(|x| Some(vec![x])).ok_or_else(|| self.error(Some(field), "must be numbers")),
        }
    }

    /// Refuses every field but `known`.
    fn known(&self, known: &[&str]) -> Result<(), RotorFileError> {
        for (k, _) in self.table.iter() {
            if !known.contains(&k) {
                return Err(self.error(
                    Some(k),
                    "is a field rotorbed does not know for this element: it would be dropped, so the rotor is refused",
                ));
            }
        }
        Ok(())
    }
}

fn number(v: &Value) -> Option<f64> {
    v.as_float().or_else(|| v.as_integer().map(|i| i as f64))
}

/// ROSS's tag as a rotor file's name: letters, digits and `_`, from a letter.
pub fn identifier(tag: &str, prefix: &str) -> String {
    let mut s: String = tag.chars().map(|c| if c.is_ascii_alphanumeric() { c } else { '_' }).collect();
    if !s.chars().next().is_some_and(|c| c.is_ascii_alphabetic()) {
        s = format!("{prefix}_{s}");
    }
    s
}

/// A number as TOML that reads back to the same double.
pub(super) fn num(x: f64) -> String {
    let s = format!("{x:?}");
    if s.contains(['.', 'e', 'E', 'n', 'i']) {
        s
    } else {
        format!("{s}.0")
    }
}

fn list(v: &[f64]) -> String {
    format!("[{}]", v.iter().map(|&x| num(x)).collect::<Vec<_>>().join(", "))
}

/// A TOML string.
pub(super) fn quote(s: &str) -> String {
    format!("\"{}\"", s.replace('\\', "\\\\").replace('"', "\\\""))
}

struct Shaft {
    n: usize,
    tag: String,
    length: f64,
    inner: [f64; 2],
    outer: [f64; 2],
    material: usize,
    /// The element's own `alpha` (1/s) and `beta` (s).
    damping: [f64; 2],
}

#[derive(Clone, PartialEq)]
struct Material {
    name: String,
    rho: f64,
    e: f64,
    g: f64,
}

struct Disc {
    name: String,
    n: usize,
    m: f64,
    id: f64,
    ip: f64,
}

struct Support {
    name: String,
    table: String,
    n: usize,
    n_link: Option<usize>,
    speeds: Option<Vec<f64>>,
    k: [Vec<f64>; 4],
    c: [Vec<f64>; 4],
    interpolation: &'static str,
    axial: bool,
}

const SHAFT_FIELDS: &[&str] = &[
    "L",
    "idl",
    "odl",
    "idr",
    "odr",
    "n",
    "axial_force",
    "torque",
    "shear_effects",
    "rotary_inertia",
    "gyroscopic",
    "shear_method_calc",
    "tag",
    "alpha",
    "beta",
    "material",
    "color",
    "scale_factor",
];
const MATERIAL_FIELDS: &[&str] = &["name", "rho", "E", "G_s", "Poisson", "color"];
const DISK_FIELDS: &[&str] = &["n", "m", "Id", "Ip", "tag", "color", "scale_factor"];
const POINT_MASS_FIELDS: &[&str] = &["n", "m", "mx", "my", "mz", "tag", "color", "scale_factor"];
const COEFFICIENTS: [&str; 8] = ["kxx", "kxy", "kyx", "kyy", "cxx", "cxy", "cyx", "cyy"];
/// A bearing's or seal's fields beside its [`COEFFICIENTS`].
const SUPPORT_FIELDS: &[&str] = &[
    "kzz",
    "czz",
    "mxx",
    "mxy",
    "myx",
    "myy",
    "mzz",
    "n",
    "n_link",
    "tag",
    "frequency",
    "speed",
    "interpolation",
    "color",
    "scale_factor",
    "seal_leakage",
];

/// The rotor file of the rotor ROSS saved as `text` (named `file`; `name`
/// is the rotor's name in it).
pub fn rotor_file(text: &str, file: &str, name: &str) -> Result<String, RotorFileError> {
    let source = Source { name: file, text };
    let doc = ImDocument::parse(text).map_err(|e| {
        let message = e.message().trim().replace('\n', "; ");
        source.error(e.span(), None, None, format!("is not valid TOML: {message}"))
    })?;
    let mut version = String::from("unknown");
    let mut alpha_beta = [0.0; 2];
    let mut materials: Vec<Material> = Vec::new();
    let mut shafts: Vec<Shaft> = Vec::new();
    let mut discs: Vec<Disc> = Vec::new();
    let mut supports: Vec<(RossTable, Support)> = Vec::new();
    let mut point_masses: Vec<(RossTable, PointMass)> = Vec::new();
    for (key, item) in doc.as_table().iter() {
        if key == "ross_version" {
            version = item.as_str().unwrap_or("unknown").to_string();
            continue;
        }
        let Some(table) = item.as_table() else {
            return Err(source.error(
                doc.as_table().key(key).and_then(|k| k.span()),
                None,
                Some(key),
                "is a top-level value ROSS does not save: refused rather than dropped",
            ));
        };
        let t = RossTable { source, name: key.to_string(), table };
        if key == "parameters" {
            t.known(&["default_damping_ratio", "alpha", "beta", "min_w", "max_w", "rated_w", "modal_damping_ratio"])?;
            for field in ["default_damping_ratio", "modal_damping_ratio"] {
                if t.opt_f64(field)?.is_some_and(|x| x != 0.0) {
                    return Err(t.error(
                        Some(field),
                        "is not 0: rotorbed's shaft damping is Rayleigh's (alpha, beta); give those instead",
                    ));
                }
            }
            alpha_beta = [t.opt_f64("alpha")?.unwrap_or(0.0), t.opt_f64("beta")?.unwrap_or(0.0)];
        } else if key.starts_with("ShaftElement_") {
            shafts.push(shaft(&t, &mut materials)?);
        } else if let Some(tail) = key.strip_prefix("DiskElement_") {
            t.known(DISK_FIELDS)?;
            let tag = t.str("tag").unwrap_or(tail);
            discs.push(Disc {
                name: identifier(tag, "disk"),
                n: t.usize("n")?,
                m: t.f64("m")?,
                id: t.f64("Id")?,
                ip: t.f64("Ip")?,
            });
        } else if key.starts_with("BearingElement_") || key.starts_with("SealElement_") {
            let b = support(&t)?;
            supports.push((t, b));
        } else if key.starts_with("PointMass_") {
            let pm = point_mass(&t)?;
            point_masses.push((t, pm));
        } else if let Some((_, instead)) = REFUSED.iter().find(|(prefix, _)| key.starts_with(prefix)) {
            return Err(t.error(None, format!("is {instead}")));
        } else {
            return Err(t.error(
                None,
                "is an element rotorbed does not model (it reads ShaftElement, DiskElement, BearingElement and \
                 SealElement tables): refused rather than dropped",
            ));
        }
    }
    if shafts.is_empty() {
        return Err(source.error(None, None, None, "has no ShaftElement table: it is not a rotor ROSS saved"));
    }
    // (stable: a section's layers in the file's order, the first its element)
    shafts.sort_by_key(|s| s.n);
    // Several elements at one n are ROSS's layers of one section: their
    // matrices add, as a rotor file's element's `layers` do.
    let mut sections: Vec<(Shaft, Vec<Shaft>)> = Vec::new();
    for s in shafts {
        let table = format!("[\"ShaftElement_{}\"]", s.tag);
        let next = sections.len();
        match sections.last_mut() {
            Some((first, layers)) if first.n == s.n => {
                if s.length != first.length {
                    let why = format!(
                        "is {:e} m where element \"{}\" at the same n = {} has {:e} m: layers of one section (ROSS's \
                         elements at one n) share its length",
                        s.length, first.tag, s.n, first.length
                    );
                    return Err(source.error(None, Some(&table), Some("L"), why));
                }
                layers.push(s);
            }
            _ if s.n != next => {
                let why = format!("no element has n = {next}: the shaft elements must follow each other from n = 0");
                return Err(source.error(None, Some(&table), Some("n"), why));
            }
            _ => sections.push((s, Vec::new())),
        }
    }

    let supports::Supports { bearings: supports, pedestals, masses } =
        supports::resolve(sections.len() + 1, supports, point_masses)?;
    discs.extend(masses);
    let elements: Vec<&Shaft> = sections.iter().flat_map(|(s, layers)| std::iter::once(s).chain(layers)).collect();
    let own = element_damping(&elements, alpha_beta, discs.len());
    let ignored = own == ElementDamping::None && elements.iter().any(|s| s.damping != [0.0; 2]);
    if let ElementDamping::Common(pair) = own {
        alpha_beta = pair;
    }
    // Each element's own pair, written on its [[shaft]] (and layer).
    let pair = |s: &Shaft, sep: &str| {
        if own == ElementDamping::Each && s.damping != [0.0; 2] {
            format!("{sep}alpha = {}{sep}beta = {}", num(s.damping[0]), num(s.damping[1]))
        } else {
            String::new()
        }
    };

    let mut out = String::new();
    let w = &mut out;
    let _ = writeln!(w, "# Imported by rotorbed from the rotor ROSS saved as {file} (ross_version {version}).");
    let _ = writeln!(w, "# Node numbers and tags are ROSS's; a probe stands at every disc and bearing.");
    let _ = writeln!(w, "\n[rotor]\nname = {}", quote(name));
    let _ = writeln!(w, "description = {}", quote(&format!("Imported from ROSS ({file})")));
    let _ = writeln!(w, "source = {}", quote(&format!("ROSS Rotor.save, ross_version {version}: {file}")));
    let _ = writeln!(w, "first_node = 0");
    for m in &materials {
        let _ = writeln!(w, "\n[[material]]\nname = {}", quote(&m.name));
        let _ = writeln!(w, "density = {}\nyoungs_modulus = {}\nshear_modulus = {}", num(m.rho), num(m.e), num(m.g));
    }
    for (s, layers) in &sections {
        let _ = writeln!(w, "\n[[shaft]]\ntag = {}\nlength = {}", quote(&s.tag), num(s.length));
        let _ = writeln!(w, "outer_diameter = {}", list(&s.outer));
        if s.inner != [0.0; 2] {
            let _ = writeln!(w, "inner_diameter = {}", list(&s.inner));
        }
        let _ = writeln!(w, "material = {}{}", quote(&materials[s.material].name), pair(s, "\n"));
        if !layers.is_empty() {
            let tags: Vec<&str> = layers.iter().map(|l| l.tag.as_str()).collect();
            let _ = writeln!(w, "# ROSS's elements {} at n = {}: further layers of the section", tags.join(", "), s.n);
            let layer = |l: &Shaft| {
                format!(
                    "{{ outer_diameter = {}, inner_diameter = {}, material = {}{} }}",
                    list(&l.outer),
                    list(&l.inner),
                    quote(&materials[l.material].name),
                    pair(l, ", ")
                )
            };
            let _ = writeln!(w, "layers = [{}]", layers.iter().map(layer).collect::<Vec<_>>().join(", "));
        }
    }
    for d in &discs {
        let _ = writeln!(w, "\n[[disc]]\nname = {}\nnode = {}", quote(&d.name), d.n);
        let _ = writeln!(w, "mass = {}\npolar_inertia = {}\ndiametral_inertia = {}", num(d.m), num(d.ip), num(d.id));
    }
    for p in &pedestals {
        let _ = writeln!(w, "\n# ROSS's {} on {} to the ground", p.table, p.ground);
        if p.axial {
            let _ =
                writeln!(w, "# (its axial mz, kzz, czz act on the axial motion only, which rotorbed does not model)");
        }
        let _ = writeln!(w, "[[pedestal]]\nname = {}\nmass = {}", quote(&p.name), num(p.mass));
        let _ = writeln!(w, "stiffness = {}\ndamping = {}", list(&p.stiffness), list(&p.damping));
    }
    for b in &supports {
        let _ = writeln!(w, "\n# ROSS's {}", b.table);
        if b.axial {
            let _ = writeln!(w, "# (its axial kzz, czz act on the axial motion only, which rotorbed does not model)");
        }
        let _ = writeln!(w, "[[bearing]]\nname = {}\nnode = {}\ntype = \"linear\"", quote(&b.name), b.n);
        if let Some(p) = b.n_link {
            let _ = writeln!(w, "pedestal = {}", quote(&pedestals[p].name));
        }
        if let Some(speeds) = &b.speeds {
            let _ = writeln!(w, "speed = {}\ninterpolation = {}", list(speeds), quote(b.interpolation));
        }
        for (field, values) in COEFFICIENTS.iter().zip(b.k.iter().chain(&b.c)) {
            if values.iter().any(|&x| x != 0.0) {
                let _ = writeln!(w, "{field} = {}", if b.speeds.is_some() { list(values) } else { num(values[0]) });
            }
        }
    }
    let mut probes = BTreeMap::new();
    for d in &discs {
        probes.entry(d.n).or_insert(d.name.clone());
    }
    for b in &supports {
        probes.entry(b.n).or_insert(b.name.clone());
    }
    for (n, name) in &probes {
        let _ = writeln!(w, "\n[[probe]]\nname = {}\nnode = {n}", quote(name));
    }
    for p in &pedestals {
        let _ = writeln!(w, "\n[[probe]]\nname = {}\npedestal = {}", quote(&p.name), quote(&p.name));
    }
    let _ = writeln!(w, "\n[damping]");
    if matches!(own, ElementDamping::Common(_)) {
        let _ = writeln!(w, "# every shaft element's own alpha and beta (ROSS's elemental damping)");
    } else if own == ElementDamping::Each {
        let _ = writeln!(w, "# none beyond the shaft elements' own alpha and beta (ROSS's elemental damping)");
    } else if ignored {
        let _ = writeln!(w, "# [parameters]' pair; the elements' own alpha and beta are ignored, as ROSS ignores them");
    }
    let _ = writeln!(w, "alpha = {}\nbeta = {}", num(alpha_beta[0]), num(alpha_beta[1]));
    // Fixed-interface modes: twelve, or as many as the interior has (two a
    // node and two more a node off the boundary).
    let boundary: std::collections::BTreeSet<usize> = probes.keys().copied().collect();
    let nodes = sections.len() + 1;
    let modes = 12.min(2 * (nodes + nodes - boundary.len()));
    let _ = writeln!(w, "\n[reduction]\nmodes = {modes}");
    Ok(out)
}

fn shaft(t: &RossTable, materials: &mut Vec<Material>) -> Result<Shaft, RotorFileError> {
    t.known(SHAFT_FIELDS)?;
    for (field, what) in
        [("shear_effects", "shear"), ("rotary_inertia", "rotary inertia"), ("gyroscopic", "gyroscopic coupling")]
    {
        if t.bool(field) == Some(false) {
            return Err(t.error(
                Some(field),
                format!("is false: rotorbed's Timoshenko elements always have {what}; save the rotor with it on"),
            ));
        }
    }
    for field in ["axial_force", "torque"] {
        if t.opt_f64(field)?.is_some_and(|x| x != 0.0) {
            return Err(t.error(Some(field), "is not 0: rotorbed's elements carry no axial load or torque"));
        }
    }
    if let Some(method) = t.str("shear_method_calc") {
        if method != "cowper" {
            return Err(t.error(
                Some("shear_method_calc"),
                format!("is \"{method}\": rotorbed's shear coefficient is Cowper's (\"cowper\")"),
            ));
        }
    }
    let m = t
        .table
        .get("material")
        .and_then(Item::as_table)
        .ok_or_else(|| t.error(Some("material"), "is missing: a ShaftElement's .material table"))?;
    let mt = RossTable { source: t.source, name: format!("{}.material", t.name), table: m };
    mt.known(MATERIAL_FIELDS)?;
    let material = Material {
        name: identifier(mt.str("name").unwrap_or("material"), "material"),
        rho: mt.f64("rho")?,
        e: mt.f64("E")?,
        g: mt.f64("G_s")?,
    };
    let index = match materials.iter().position(|x| *x == material) {
        Some(i) => i,
        None => {
            let mut named = material.clone();
            // Two materials of one name and different values keep both.
            let mut k = 2;
            while materials.iter().any(|x| x.name == named.name) {
                named.name = format!("{}_{k}", material.name);
                k += 1;
            }
            materials.push(named);
            materials.len() - 1
        }
    };
    let tag = t.str("tag").unwrap_or(&t.name["ShaftElement_".len()..]).to_string();
    Ok(Shaft {
        n: t.usize("n")?,
        tag,
        length: t.f64("L")?,
        inner: [t.f64("idl")?, t.f64("idr")?],
        outer: [t.f64("odl")?, t.f64("odr")?],
        material: index,
        damping: [t.opt_f64("alpha")?.unwrap_or(0.0), t.opt_f64("beta")?.unwrap_or(0.0)],
    })
}

/// What the rotor file makes of ROSS's elemental damping.
#[derive(Clone, Copy, Debug, PartialEq)]
enum ElementDamping {
    /// The elements add nothing: no element has a pair, or the global one
    /// is given (ROSS then ignores the elements', with a warning).
    None,
    /// One pair common to every element, written as the rotor's
    /// `[damping]`: exact, as `Σ β K_e = β K`, and `Σ α M_e = α M` on a
    /// rotor without discs or point masses (rotorbed's `α` damps the
    /// discs' mass too, ROSS's element `α` the shaft's alone).
    Common([f64; 2]),
    /// Each element's own pair on its `[[shaft]]` (and layer): pairs that
    /// differ, or an `α` on a rotor with discs.
    Each,
}

/// How ROSS's elemental damping maps (ROSS sums `α_e M_e + β_e K_e` over
/// the shaft elements, its discs and point masses undamped, when the global
/// pair `global` is zero; [`ElementDamping`]).
fn element_damping(shafts: &[&Shaft], global: [f64; 2], discs: usize) -> ElementDamping {
    let Some(first) = shafts.first() else { return ElementDamping::None };
    if global != [0.0; 2] || shafts.iter().all(|s| s.damping == [0.0; 2]) {
        ElementDamping::None
    } else if shafts.iter().all(|s| s.damping == first.damping) && (first.damping[0] == 0.0 || discs == 0) {
        ElementDamping::Common(first.damping)
    } else {
        ElementDamping::Each
    }
}

fn support(t: &RossTable) -> Result<Support, RotorFileError> {
    t.known(&[&COEFFICIENTS[..], SUPPORT_FIELDS].concat())?;
    let n_link = if t.value("n_link").is_some() { Some(t.usize("n_link")?) } else { None };
    for field in ["mxx", "mxy", "myx", "myy", "mzz"] {
        if t.array(field)?.is_some_and(|v| v.iter().any(|&x| x != 0.0)) {
            return Err(t.error(
                Some(field),
                "holds a mass coefficient: rotorbed's linear bearings have stiffness and damping only",
            ));
        }
    }
    let speeds = match (t.array("frequency")?, t.array("speed")?) {
        (Some(f), _) => Some(f),
        (None, s) => s,
    };
    let read = |field: &str| -> Result<Vec<f64>, RotorFileError> {
        let v = t.array(field)?.unwrap_or_else(|| vec![0.0; speeds.as_ref().map_or(1, Vec::len)]);
        let n = speeds.as_ref().map_or(1, Vec::len);
        if v.len() != n {
            return Err(t.error(Some(field), format!("has {} values for {n} speeds", v.len())));
        }
        Ok(v)
    };
    let [kxx, kxy, kyx, kyy, cxx, cxy, cyx, cyy] = COEFFICIENTS.map(read);
    let (k, c) = ([kxx?, kxy?, kyx?, kyy?], [cxx?, cxy?, cyx?, cyy?]);
    let axial = ["kzz", "czz"].iter().any(|f| t.array(f).ok().flatten().is_some_and(|v| v.iter().any(|&x| x != 0.0)));
    let interpolation = match t.str("interpolation").unwrap_or("pchip") {
        "linear" => "ross_linear",
        "pchip" => "ross_pchip",
        other => {
            return Err(t.error(Some("interpolation"), format!("is \"{other}\": ROSS's are \"pchip\" and \"linear\"")))
        }
    };
    // One speed: constant coefficients.
    let speeds = speeds.filter(|s| s.len() > 1);
    let (k, c) = if speeds.is_none() { (k.map(|v| vec![v[0]]), c.map(|v| vec![v[0]])) } else { (k, c) };
    let prefix = if t.name.starts_with("Seal") { "seal" } else { "bearing" };
    let tag = t.str("tag").unwrap_or(&t.name[t.name.find('_').map_or(0, |i| i + 1)..]);
    Ok(Support {
        name: identifier(tag, prefix),
        table: t.name.clone(),
        n: t.usize("n")?,
        n_link,
        speeds,
        k,
        c,
        interpolation,
        axial,
    })
}

/// A ROSS `PointMass`: its node and its mass (ROSS's `mx` = `my`; its
/// axial `mz` acts on the axial motion alone).
struct PointMass {
    name: String,
    n: usize,
    m: f64,
    axial: bool,
}

fn point_mass(t: &RossTable) -> Result<PointMass, RotorFileError> {
    t.known(POINT_MASS_FIELDS)?;
    let m = t.opt_f64("m")?;
    let mx = t.opt_f64("mx")?.or(m).ok_or_else(|| t.error(None, "has no `mx` (nor `m`)"))?;
    let my = t.opt_f64("my")?.or(m).ok_or_else(|| t.error(None, "has no `my` (nor `m`)"))?;
    if my != mx {
        return Err(t.error(
            Some("my"),
            format!("is {my:e} kg where `mx` is {mx:e} kg: a rotorbed pedestal or disc has one mass in x and y"),
        ));
    }
    let tag = t.str("tag").unwrap_or(&t.name["PointMass_".len()..]);
    let axial = t.opt_f64("mz")?.is_some_and(|z| z != 0.0);
    Ok(PointMass { name: identifier(tag, "point_mass"), n: t.usize("n")?, m: mx, axial })
}
