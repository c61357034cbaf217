//! The rotor file's tables into a [`Rotor`]: every field read by name with
//! its unit's plausible range (a value outside it can only be a unit slip
//! or a typing error), every reference (node, material, pedestal) resolved,
//! every unknown field refused. docs/rotor-file.md lists the fields.

use rotorbed_core::elements::{DiscElement, Material};
use rotorbed_core::params::{BearingParameters, RPM};
use toml_edit::{ImDocument, Item, TableLike, Value};

use super::error::RotorFileError;
use super::read::{Range64, Section, Source, FILE};
use super::{
    Bearing, BearingLaw, CasingCentre, Coefficients, Damping, Disc, Element, Interpolation, Layer, Looseness,
    NamedMaterial, Pedestal, Probe, ProbeAt, ReductionChoice, Rotor, Rub, Unbalance,
};

/// Metres of a shaft, disc or bearing dimension.
const DIMENSION: Range64 = Range64::open(0.0, 5.0, "m");
/// Metres of an inner diameter (0: solid).
const INNER: Range64 = Range64::closed(0.0, 5.0, "m");
/// Metres of a radial clearance (bearing or casing).
const CLEARANCE: Range64 = Range64::open(0.0, 0.05, "m");
/// A stiffness, N/m.
const STIFFNESS: Range64 = Range64::open(0.0, 1e13, "N/m");
/// A stiffness that may be zero, N/m.
const STIFFNESS0: Range64 = Range64::closed(0.0, 1e13, "N/m");
/// A damping coefficient that may be zero, N·s/m.
const DAMPING0: Range64 = Range64::closed(0.0, 1e10, "N·s/m");
/// A mass, kg.
const MASS: Range64 = Range64::open(0.0, 1e6, "kg");
/// A moment of inertia, kg·m².
const INERTIA: Range64 = Range64::closed(0.0, 1e6, "kg·m²");
/// A speed, rad/s (about 10⁶ rpm).
const SPEED: Range64 = Range64::closed(-1e5, 1e5, "rad/s");
/// A speed, rpm.
const SPEED_RPM: Range64 = Range64::closed(-1e6, 1e6, "rpm");
/// A position of a casing centre, m.
const POSITION: Range64 = Range64::closed(-0.1, 0.1, "m");

const TOP: &[&str] =
    &["rotor", "material", "shaft", "disc", "pedestal", "bearing", "rub", "unbalance", "probe", "damping", "reduction"];

/// Reads a whole rotor file.
pub(super) fn rotor(source: Source) -> Result<Rotor, RotorFileError> {
    let doc = ImDocument::parse(source.text).map_err(|e| {
        let message = e.message().trim().replace('\n', "; ");
        source.error(e.span(), None, None, format!("is not valid TOML: {message}"))
    })?;
    let top = Section::new(source, doc.as_table(), FILE.into(), None);
    let head = top.opt_table("rotor")?.ok_or_else(|| top.error(None, "has no [rotor] table (name, first_node, …)"))?;
    let name = head.str("name")?.to_string();
    let description = head.opt_str("description")?.unwrap_or_default().to_string();
    let source_text = head.opt_str("source")?.unwrap_or_default().to_string();
    let first_node = head.opt_usize("first_node", 0)?.unwrap_or(1);
    if first_node > 1 {
        return Err(head.error(
            Some("first_node"),
            format!("is {first_node}: the leftmost node is numbered 1 (the default, as the paper numbers) or 0"),
        ));
    }
    head.finish(&["name", "description", "source", "first_node"])?;

    let material_tables = tables(&top, "material")?;
    let materials = material_tables.iter().map(material).collect::<Result<Vec<_>, _>>()?;
    unique(&material_tables, "material", materials.iter().map(|m| m.name.as_str()))?;

    let mut elements = Vec::new();
    for s in tables(&top, "shaft")? {
        shaft(&s, &materials, &mut elements)?;
    }
    if elements.is_empty() {
        return Err(top.error(None, "has no [[shaft]] element: a rotor needs at least one"));
    }
    let nodes = Nodes { first: first_node, count: elements.len() + 1 };

    let pedestal_tables = tables(&top, "pedestal")?;
    let pedestals = pedestal_tables.iter().enumerate().map(|(i, s)| pedestal(s, i)).collect::<Result<Vec<_>, _>>()?;
    unique(&pedestal_tables, "pedestal", pedestals.iter().map(|p| p.name.as_str()))?;
    let bearing_tables = tables(&top, "bearing")?;
    let bearings = bearing_tables
        .iter()
        .enumerate()
        .map(|(i, s)| bearing(s, i, &nodes, &pedestals))
        .collect::<Result<Vec<_>, _>>()?;
    unique(&bearing_tables, "bearing", bearings.iter().map(|b| b.name.as_str()))?;
    if bearings.len() < 2 {
        return Err(
            top.error(None, format!("has {} [[bearing]]: a rotor stands on at least two supports", bearings.len()))
        );
    }
    for (i, b) in bearings.iter().enumerate() {
        if let Some(other) = bearings[..i].iter().find(|o| o.node == b.node) {
            return Err(bearing_tables[i].error(
                Some("node"),
                format!(
                    "is node {}, where bearing \"{}\" already is: one bearing a node",
                    nodes.number(b.node),
                    other.name
                ),
            ));
        }
    }
    for (p, ped) in pedestals.iter().enumerate() {
        let carried: Vec<&Bearing> = bearings.iter().filter(|b| b.pedestal == Some(p)).collect();
        if carried.len() != 1 {
            return Err(pedestal_tables[p].error(
                None,
                format!(
                    "pedestal \"{}\" carries {} bearings: each pedestal carries exactly one (name it in that bearing's `pedestal`)",
                    ped.name,
                    carried.len()
                ),
            ));
        }
    }

    let disc_tables = tables(&top, "disc")?;
    let discs =
        disc_tables.iter().enumerate().map(|(i, s)| disc(s, i, &nodes, &materials)).collect::<Result<Vec<_>, _>>()?;
    unique(&disc_tables, "disc", discs.iter().map(|d| d.name.as_str()))?;
    let rub_tables = tables(&top, "rub")?;
    let rubs = rub_tables.iter().enumerate().map(|(i, s)| rub(s, i, &nodes)).collect::<Result<Vec<_>, _>>()?;
    unique(&rub_tables, "rub", rubs.iter().map(|r| r.name.as_str()))?;
    for (i, r) in rubs.iter().enumerate() {
        if rubs[..i].iter().any(|o| o.node == r.node) {
            return Err(
                rub_tables[i].error(Some("node"), format!("is node {}, which has a rub already", nodes.number(r.node)))
            );
        }
    }
    let unbalance_tables = tables(&top, "unbalance")?;
    let unbalances = unbalance_tables.iter().map(|s| unbalance(s, &nodes)).collect::<Result<Vec<_>, _>>()?;
    let probe_tables = tables(&top, "probe")?;
    let probes = probe_tables.iter().map(|s| probe(s, &nodes, &pedestals)).collect::<Result<Vec<_>, _>>()?;
    unique(&probe_tables, "probe", probes.iter().map(|p| p.name.as_str()))?;
    let damping = match top.opt_table("damping")? {
        Some(s) => damping(&s)?,
        None => Damping::Rayleigh { xi: [0.02, 0.02], support_stiffness: 1e9 },
    };
    let reduction_table = top.opt_table("reduction")?;
    let reduction = match &reduction_table {
        Some(s) => reduction(s)?,
        None => ReductionChoice::Modes(12),
    };
    top.finish(TOP)?;

    let rotor = Rotor {
        name,
        description,
        source: source_text,
        first_node,
        materials,
        elements,
        discs,
        pedestals,
        bearings,
        rubs,
        unbalances,
        probes,
        damping,
        reduction,
    };
    // An unbalance is an eccentricity of the whole rotor's mass at most a
    // centimetre: beyond, it is a unit slip (g·mm for kg·m).
    let limit = 0.01 * rotor.rotor_mass();
    for (u, s) in rotor.unbalances.iter().zip(&unbalance_tables) {
        if u.magnitude > limit {
            return Err(s.error(
                Some("magnitude"),
                format!(
                    "is {:e} kg·m, the whole rotor's {:.3} kg displaced by {:.1} mm: it must be at most {limit:e} kg·m \
                     (kg·m, not g·mm?)",
                    u.magnitude,
                    rotor.rotor_mass(),
                    1e3 * u.magnitude / rotor.rotor_mass()
                ),
            ));
        }
    }
    // The fixed-interface modes are those of the interior: no more than it has.
    if let ReductionChoice::Modes(m) = rotor.reduction {
        let pairs = rotor.interior_mode_pairs();
        if m / 2 > pairs {
            let why = format!(
                "the shaft's interior has {pairs} pairs of fixed-interface modes ({} nodes, {} on the boundary): \
                 at most {} modes",
                rotor.n_nodes(),
                rotor.boundary_nodes().len(),
                2 * pairs
            );
            return Err(match &reduction_table {
                Some(s) => s.error(Some("modes"), format!("is {m}, but {why}")),
                None => top.error(
                    None,
                    format!(
                        "has no [reduction] table, so the reduction keeps {m} modes, but {why}: \
                         give [reduction] `modes` or `max_frequency`"
                    ),
                ),
            });
        }
    }
    Ok(rotor)
}

/// The file's node numbering.
struct Nodes {
    first: usize,
    count: usize,
}

impl Nodes {
    fn number(&self, i: usize) -> usize {
        i + self.first
    }

    /// The 0-based index of the node the field names.
    fn read(&self, s: &Section, field: &str) -> Result<usize, RotorFileError> {
        let n = s
            .opt_i64(field)?
            .ok_or_else(|| s.error(None, format!("the field `{field}` is missing: it must be a node number")))?;
        self.index(s, field, n)
    }

    fn index(&self, s: &Section, field: &str, n: i64) -> Result<usize, RotorFileError> {
        let last = self.first + self.count - 1;
        if n < self.first as i64 || n > last as i64 {
            return Err(s.error(
                Some(field),
                format!("is node {n}, which does not exist: the shaft's nodes are {} to {last}", self.first),
            ));
        }
        Ok(n as usize - self.first)
    }
}

/// The sections of an array of tables `[[name]]` (none when absent).
fn tables<'a>(top: &Section<'a>, name: &str) -> Result<Vec<Section<'a>>, RotorFileError> {
    let Some(item) = top.take_item(name) else { return Ok(Vec::new()) };
    let list: Vec<(&dyn TableLike, Option<std::ops::Range<usize>>)> = match item {
        Item::ArrayOfTables(a) => a.iter().map(|t| (t as &dyn TableLike, t.span())).collect(),
        Item::Value(Value::Array(a)) => a
            .iter()
            .map(|v| v.as_inline_table().map(|t| (t as &dyn TableLike, t.span())))
            .collect::<Option<_>>()
            .ok_or_else(|| top.error(Some(name), format!("must be tables: [[{name}]]")))?,
        _ => return Err(top.error(Some(name), format!("must be an array of tables: write [[{name}]]"))),
    };
    Ok(list
        .into_iter()
        .enumerate()
        .map(|(i, (t, span))| Section::new(top.source, t, format!("[[{name}]] {}", i + 1), span).named())
        .collect())
}

/// Refuses a name that one of the tables `sections` of `[[what]]` shares
/// with an earlier one, at the later one's `name`.
fn unique<'s>(sections: &[Section], what: &str, names: impl Iterator<Item = &'s str>) -> Result<(), RotorFileError> {
    let mut seen: Vec<&str> = Vec::new();
    for (i, n) in names.enumerate() {
        if let Some(first) = seen.iter().position(|&m| m == n) {
            return Err(sections[i].error(
                Some("name"),
                format!("is \"{n}\", the name of [[{what}]] {} too: names must be unique", first + 1),
            ));
        }
        seen.push(n);
    }
    Ok(())
}

/// A name for outputs and parameters: letters, digits and `_`, starting
/// with a letter.
fn identifier(s: &Section, field: &str, default: String) -> Result<String, RotorFileError> {
    let name = s.opt_str(field)?.map(str::to_string).unwrap_or(default);
    let ok = name.chars().next().is_some_and(|c| c.is_ascii_alphabetic())
        && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
    if !ok {
        return Err(s.error(
            Some(field),
            format!("is \"{name}\": a name is letters, digits and `_`, starting with a letter (it names outputs)"),
        ));
    }
    Ok(name)
}

/// The fields of a `[[material]]` (with Poisson's ratio or the shear modulus).
const MATERIAL_FIELDS: &[&str] = &["name", "density", "youngs_modulus", "poisson_ratio", "shear_modulus"];

fn material(s: &Section) -> Result<NamedMaterial, RotorFileError> {
    s.known(MATERIAL_FIELDS)?;
    let name = s.str("name")?.to_string();
    let density = s.f64("density", Range64::closed(100.0, 5e4, "kg/m³"))?;
    let youngs_modulus = s.f64("youngs_modulus", Range64::closed(1e6, 1e13, "Pa"))?;
    let nu = s.opt_f64("poisson_ratio", Range64::closed(0.0, 0.5, ""))?;
    let g = s.opt_f64("shear_modulus", Range64::closed(1e5, 1e13, "Pa"))?;
    let poisson_ratio = match (nu, g) {
        (Some(nu), None) => nu,
        (None, Some(g)) => {
            let nu = youngs_modulus / (2.0 * g) - 1.0;
            if !(0.0..=0.5).contains(&nu) {
                return Err(s.error(
                    Some("shear_modulus"),
                    format!("is {g:e} Pa, which makes Poisson's ratio E/(2G) − 1 = {nu:.3}: it must be in [0, 0.5]"),
                ));
            }
            nu
        }
        (Some(_), Some(_)) => {
            return Err(s.error(Some("shear_modulus"), "is given with `poisson_ratio`: give one of them"))
        }
        (None, None) => return Err(s.error(None, "needs `poisson_ratio` or `shear_modulus`")),
    };
    s.finish(MATERIAL_FIELDS)?;
    Ok(NamedMaterial { name, material: Material { density, youngs_modulus, poisson_ratio } })
}

fn material_index(s: &Section, materials: &[NamedMaterial]) -> Result<usize, RotorFileError> {
    let name = s.str("material")?;
    materials.iter().position(|m| m.name == name).ok_or_else(|| {
        let known: Vec<String> = materials.iter().map(|m| format!("\"{}\"", m.name)).collect();
        let known = if known.is_empty() { "the file has none".into() } else { format!("known: {}", known.join(", ")) };
        s.error(Some("material"), format!("is \"{name}\", which no [[material]] names ({known})"))
    })
}

/// A section's `outer_diameter` and `inner_diameter` (default 0), the
/// inner less than the outer at both ends.
fn diameters(s: &Section) -> Result<([f64; 2], [f64; 2]), RotorFileError> {
    let outer = s.opt_one_or_pair("outer_diameter", DIMENSION)?.ok_or_else(|| {
        s.error(None, "the field `outer_diameter` is missing: it must be a diameter in m, or [left, right]")
    })?;
    let inner = s.opt_one_or_pair("inner_diameter", INNER)?.unwrap_or([0.0; 2]);
    for end in 0..2 {
        if inner[end] >= outer[end] {
            return Err(s.error(
                Some("inner_diameter"),
                format!(
                    "is {:e} m at the {} end, not less than the outer diameter {:e} m",
                    inner[end],
                    ["left", "right"][end],
                    outer[end]
                ),
            ));
        }
    }
    Ok((outer, inner))
}

/// A `[[shaft]]`'s further layers: `layers = [{ outer_diameter, inner_diameter,
/// material }, …]` or `[[shaft.layers]]` tables.
fn layers(s: &Section, materials: &[NamedMaterial]) -> Result<Vec<Layer>, RotorFileError> {
    type Spanned<'a> = (&'a dyn TableLike, Option<std::ops::Range<usize>>);
    let tables: Vec<Spanned> = match s.take_item("layers") {
        None => return Ok(Vec::new()),
        Some(Item::ArrayOfTables(a)) => a.iter().map(|t| (t as &dyn TableLike, t.span())).collect(),
        Some(Item::Value(Value::Array(a))) => a
            .iter()
            .map(|v| v.as_inline_table().map(|t| (t as &dyn TableLike, t.span())))
            .collect::<Option<_>>()
            .ok_or_else(|| s.error(Some("layers"), "must be an array of tables ({ outer_diameter = …, … })"))?,
        Some(_) => return Err(s.error(Some("layers"), "must be an array of tables ({ outer_diameter = …, … })")),
    };
    let mut out = Vec::new();
    for (k, (table, span)) in tables.into_iter().enumerate() {
        let l = Section::new(s.source, table, format!("{}.layers {}", s.label, k + 1), span);
        let (outer, inner) = diameters(&l)?;
        let material = material_index(&l, materials)?;
        let damping = element_damping(&l)?;
        l.finish(&["outer_diameter", "inner_diameter", "material", "alpha", "beta"])?;
        out.push(Layer { outer, inner, material, damping });
    }
    Ok(out)
}

fn shaft(s: &Section, materials: &[NamedMaterial], out: &mut Vec<Element>) -> Result<(), RotorFileError> {
    let count = s.opt_usize("count", 1)?.unwrap_or(1);
    let length = s.f64("length", Range64::open(0.0, 20.0, "m"))?;
    let (outer, inner) = diameters(s)?;
    let material = material_index(s, materials)?;
    let tag = s.opt_str("tag")?.map(str::to_string);
    let damping = element_damping(s)?;
    let layers = layers(s, materials)?;
    s.finish(&["length", "outer_diameter", "inner_diameter", "material", "count", "tag", "alpha", "beta", "layers"])?;
    for _ in 0..count {
        out.push(Element { length, outer, inner, material, tag: tag.clone(), damping, layers: layers.clone() });
    }
    Ok(())
}

/// A shaft element's (or layer's) own damping `(α, β)`, 1/s and s, in the
/// ranges of `[damping]`'s coefficients (zero where not given).
fn element_damping(s: &Section) -> Result<[f64; 2], RotorFileError> {
    Ok([s.opt_f64("alpha", DAMPING_ALPHA)?.unwrap_or(0.0), s.opt_f64("beta", DAMPING_BETA)?.unwrap_or(0.0)])
}

/// `α` of a damping `C = αM + βK`, 1/s.
const DAMPING_ALPHA: Range64 = Range64::closed(0.0, 1e6, "1/s");
/// `β` of a damping `C = αM + βK`, s.
const DAMPING_BETA: Range64 = Range64::closed(0.0, 1.0, "s");

/// The fields of a `[[disc]]` (by its mass and inertias, or by its dimensions).
const DISC_FIELDS: &[&str] = &[
    "name",
    "node",
    "mass",
    "polar_inertia",
    "diametral_inertia",
    "outer_diameter",
    "inner_diameter",
    "width",
    "material",
];

fn disc(s: &Section, i: usize, nodes: &Nodes, materials: &[NamedMaterial]) -> Result<Disc, RotorFileError> {
    s.known(DISC_FIELDS)?;
    let name = identifier(s, "name", format!("disc{}", i + 1))?;
    let node = nodes.read(s, "node")?;
    let element = if s.has("mass") {
        let mass = s.f64("mass", MASS)?;
        let ip = s.f64("polar_inertia", INERTIA)?;
        let id = s.f64("diametral_inertia", INERTIA)?;
        // A rigid body's principal moments obey Ip ≤ 2 Id (Ix ≤ Iy + Iz).
        if ip > 2.0 * id * (1.0 + 1e-9) {
            return Err(s.error(
                Some("polar_inertia"),
                format!("is {ip:e} kg·m², more than twice the diametral {id:e} kg·m²: no rigid body has Ip > 2 Id"),
            ));
        }
        DiscElement::new(mass, ip, id)
    } else {
        let outer = s.f64("outer_diameter", DIMENSION)?;
        let inner = s.opt_f64("inner_diameter", INNER)?.unwrap_or(0.0);
        let width = s.f64("width", DIMENSION)?;
        if inner >= outer {
            return Err(s.error(
                Some("inner_diameter"),
                format!("is {inner:e} m, not less than the outer diameter {outer:e} m"),
            ));
        }
        let material = materials[material_index(s, materials)?].material;
        DiscElement::from_dimensions(outer, inner, width, material)
    };
    s.finish(DISC_FIELDS)?;
    Ok(Disc { name, node, element })
}

fn pedestal(s: &Section, i: usize) -> Result<Pedestal, RotorFileError> {
    let name = identifier(s, "name", format!("pedestal{}", i + 1))?;
    let mass = s.f64("mass", MASS)?;
    let stiffness = s
        .opt_one_or_pair("stiffness", STIFFNESS)?
        .ok_or_else(|| s.error(None, "the field `stiffness` is missing: the support's stiffness in N/m, or [x, y]"))?;
    let damping = s.opt_one_or_pair("damping", DAMPING0)?.unwrap_or([0.0; 2]);
    let looseness = match s.opt_table("looseness")? {
        None => None,
        Some(l) => {
            let enabled = l.opt_bool("enabled")?.unwrap_or(true);
            let bolt_stiffness = l.f64("bolt_stiffness", STIFFNESS0)?;
            let gap = l.f64("gap", Range64::closed(0.0, 0.01, "m"))?;
            l.finish(&["enabled", "bolt_stiffness", "gap"])?;
            Some(Looseness { enabled, bolt_stiffness, gap })
        }
    };
    s.finish(&["name", "mass", "stiffness", "damping", "looseness"])?;
    Ok(Pedestal { name, mass, stiffness, damping, looseness })
}

const FILM_FIELDS: &[&str] = &["length", "diameter", "clearance", "viscosity", "wall_stiffness"];
const LINEAR_FIELDS: &[&str] =
    &["speed", "speed_rpm", "interpolation", "kxx", "kxy", "kyx", "kyy", "cxx", "cxy", "cyx", "cyy"];

/// The fields of every `[[bearing]]`, beside those of its film or linear law.
const BEARING_FIELDS: &[&str] = &["name", "node", "type", "pedestal"];

fn bearing(s: &Section, i: usize, nodes: &Nodes, pedestals: &[Pedestal]) -> Result<Bearing, RotorFileError> {
    s.known(&[BEARING_FIELDS, FILM_FIELDS, LINEAR_FIELDS].concat())?;
    let name = identifier(s, "name", format!("bearing{}", i + 1))?;
    let node = nodes.read(s, "node")?;
    let kind = s
        .opt_choice("type", &["film", "linear"])?
        .ok_or_else(|| s.error(None, "the field `type` is missing: it must be \"film\" or \"linear\""))?;
    let law = match kind {
        "film" => {
            let diameter = s.f64("diameter", DIMENSION)?;
            let clearance = s.f64("clearance", CLEARANCE)?;
            // Journal bearings run at c/R of about 1e-3; beyond 0.05 the
            // short-bearing film is no bearing (a unit slip: mm for m).
            if clearance > 0.05 * diameter / 2.0 {
                return Err(s.error(
                    Some("clearance"),
                    format!(
                        "is {clearance:e} m on a {diameter:e} m bearing, c/R = {:.3}: it must be at most 0.05 R (a unit slip?)",
                        clearance / (diameter / 2.0)
                    ),
                ));
            }
            let p = BearingParameters {
                length: s.f64("length", DIMENSION)?,
                diameter,
                clearance,
                viscosity: s.f64("viscosity", Range64::closed(0.0, 10.0, "Pa·s"))?,
                wall_stiffness: s.opt_f64("wall_stiffness", STIFFNESS)?.unwrap_or(1e9),
            };
            BearingLaw::Film(p)
        }
        _ => linear(s)?,
    };
    let pedestal = match s.opt_str("pedestal")? {
        None => None,
        Some(p) => Some(
            pedestals
                .iter()
                .position(|q| q.name == p)
                .ok_or_else(|| s.error(Some("pedestal"), format!("is \"{p}\", which no [[pedestal]] names")))?,
        ),
    };
    s.finish(&[BEARING_FIELDS, if kind == "film" { FILM_FIELDS } else { LINEAR_FIELDS }].concat())?;
    Ok(Bearing { name, node, law, pedestal })
}

fn linear(s: &Section) -> Result<BearingLaw, RotorFileError> {
    let speeds = match (s.opt_f64_array("speed", SPEED)?, s.opt_f64_array("speed_rpm", SPEED_RPM)?) {
        (Some(_), Some(_)) => return Err(s.error(Some("speed_rpm"), "is given with `speed`: give one of them")),
        (Some(v), None) => Some(v),
        (None, Some(v)) => Some(v.into_iter().map(|n| n * RPM).collect()),
        (None, None) => None,
    };
    let n = speeds.as_ref().map_or(1, Vec::len);
    if n == 0 {
        return Err(s.error(Some("speed"), "is empty: give at least one speed, or none for constant coefficients"));
    }
    if let Some(v) = &speeds {
        if v.windows(2).any(|w| w[1] <= w[0]) {
            return Err(s.error(Some(if s.has("speed") { "speed" } else { "speed_rpm" }), "must ascend strictly"));
        }
    }
    let read = |field: &str, direct: bool, unit: Range64| -> Result<Vec<f64>, RotorFileError> {
        let range = if direct { Range64 { min: 0.0, min_inclusive: true, ..unit } } else { unit };
        let values = match s.opt_number_or_array(field, range)? {
            None => vec![0.0; n],
            Some(v) if v.len() == 1 && speeds.is_none() => v,
            Some(v) if v.len() == n && speeds.is_some() => v,
            Some(v) => {
                return Err(s.error(
                    Some(field),
                    format!("has {} values: give one a speed of the bearing's `speed` table ({n})", v.len()),
                ))
            }
        };
        Ok(values)
    };
    let k = Range64::closed(-1e13, 1e13, "N/m");
    let c = Range64::closed(-1e10, 1e10, "N·s/m");
    let kk = [read("kxx", true, k)?, read("kxy", false, k)?, read("kyx", false, k)?, read("kyy", true, k)?];
    let cc = [read("cxx", true, c)?, read("cxy", false, c)?, read("cyx", false, c)?, read("cyy", true, c)?];
    if kk.iter().chain(&cc).all(|v| v.iter().all(|&x| x == 0.0)) {
        return Err(s.error(None, "a linear bearing needs at least one of kxx, kxy, kyx, kyy, cxx, cxy, cyx, cyy"));
    }
    let table = (0..n)
        .map(|i| Coefficients {
            speed: speeds.as_ref().map_or(0.0, |v| v[i]),
            stiffness: [[kk[0][i], kk[1][i]], [kk[2][i], kk[3][i]]],
            damping: [[cc[0][i], cc[1][i]], [cc[2][i], cc[3][i]]],
        })
        .collect();
    let interpolation = match s.opt_choice("interpolation", &["linear", "ross_linear", "ross_pchip"])? {
        Some(_) if n == 1 => {
            return Err(
                s.error(Some("interpolation"), "is for a table against `speed`: these coefficients are constant")
            )
        }
        None | Some("linear") => Interpolation::Linear,
        Some("ross_linear") => Interpolation::RossLinear,
        Some(_) => Interpolation::RossPchip,
    };
    Ok(BearingLaw::Linear { table, interpolation })
}

/// The fields of a `[[rub]]` (a compliant or rigid casing, centred or not).
const RUB_FIELDS: &[&str] = &[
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
];

fn rub(s: &Section, i: usize, nodes: &Nodes) -> Result<Rub, RotorFileError> {
    s.known(RUB_FIELDS)?;
    let name = identifier(s, "name", format!("rub{}", i + 1))?;
    let node = nodes.read(s, "node")?;
    let enabled = s.opt_bool("enabled")?.unwrap_or(true);
    let clearance = s.f64("clearance", CLEARANCE)?;
    let stiffness = s.f64("stiffness", STIFFNESS)?;
    let friction = s.f64("friction", Range64::closed(0.0, 2.0, ""))?;
    let radius = s.f64("radius", DIMENSION)?;
    if clearance > 0.2 * radius {
        return Err(s.error(
            Some("clearance"),
            format!("is {clearance:e} m against a contact radius of {radius:e} m: it must be at most a fifth of it (a unit slip?)"),
        ));
    }
    let casing = s.opt_choice("casing", &["compliant", "rigid"])?.unwrap_or("compliant");
    let tolerance = match (casing, s.opt_f64("tolerance", Range64::open(0.0, 0.01, "m"))?) {
        ("compliant", None) => f64::INFINITY,
        ("compliant", Some(_)) => {
            return Err(s.error(Some("tolerance"), "is for a rigid casing: write `casing = \"rigid\"` or drop it"))
        }
        (_, t) => t.unwrap_or(rotorbed_core::params::RIGID_CASING_TOLERANCE),
    };
    let centre = match s.opt_raw("centre")? {
        None => None,
        Some(Value::String(v)) if v.value() == "auto" => None,
        Some(v) => Some(s.pair_of("centre", v, POSITION)?),
    };
    let centre = match centre {
        Some(xy) => {
            if s.has("reference_speed_rpm") {
                return Err(
                    s.error(Some("reference_speed_rpm"), "is for `centre = \"auto\"`: a fixed centre needs none")
                );
            }
            CasingCentre::Fixed(xy)
        }
        None => {
            let rpm = s.opt_f64("reference_speed_rpm", SPEED_RPM)?.unwrap_or(0.0);
            CasingCentre::Auto { reference_speed: rpm * RPM }
        }
    };
    s.finish(RUB_FIELDS)?;
    Ok(Rub { name, node, enabled, clearance, stiffness, friction, radius, tolerance, centre })
}

fn unbalance(s: &Section, nodes: &Nodes) -> Result<Unbalance, RotorFileError> {
    let node = nodes.read(s, "node")?;
    let magnitude = s.f64("magnitude", Range64::closed(0.0, 1.0, "kg·m"))?;
    let phase = s.opt_f64("phase", Range64::closed(-100.0, 100.0, "rad"))?.unwrap_or(0.0);
    s.finish(&["node", "magnitude", "phase"])?;
    Ok(Unbalance { node, magnitude, phase })
}

/// The fields of a `[[probe]]` (at a node, nodes or a pedestal).
const PROBE_FIELDS: &[&str] = &["name", "node", "nodes", "pedestal", "directions"];

fn probe(s: &Section, nodes: &Nodes, pedestals: &[Pedestal]) -> Result<Probe, RotorFileError> {
    s.known(PROBE_FIELDS)?;
    let name = identifier(s, "name", String::new())?;
    let at = match (s.opt_usize_array("nodes")?, s.opt_i64("node")?, s.opt_str("pedestal")?) {
        (Some(list), None, None) if !list.is_empty() => {
            ProbeAt::Nodes(list.into_iter().map(|n| nodes.index(s, "nodes", n)).collect::<Result<_, _>>()?)
        }
        (None, Some(n), None) => ProbeAt::Nodes(vec![nodes.index(s, "node", n)?]),
        (None, None, Some(p)) => ProbeAt::Pedestal(
            pedestals
                .iter()
                .position(|q| q.name == p)
                .ok_or_else(|| s.error(Some("pedestal"), format!("is \"{p}\", which no [[pedestal]] names")))?,
        ),
        _ => return Err(s.error(None, "must name exactly one of `node`, `nodes` (their mean) or `pedestal`")),
    };
    let directions = match s.opt_str_array("directions")? {
        None => [true, true],
        Some(d) => {
            if let Some(bad) = d.iter().find(|x| !matches!(**x, "x" | "y")) {
                return Err(s.error(Some("directions"), format!("has \"{bad}\": the directions are \"x\" and \"y\"")));
            }
            if d.is_empty() {
                return Err(s.error(Some("directions"), "is empty: give \"x\", \"y\" or both"));
            }
            [d.contains(&"x"), d.contains(&"y")]
        }
    };
    s.finish(PROBE_FIELDS)?;
    Ok(Probe { name, at, directions })
}

/// The fields of `[damping]` (ratios or coefficients).
const DAMPING_FIELDS: &[&str] = &["xi1", "xi2", "support_stiffness", "alpha", "beta"];

fn damping(s: &Section) -> Result<Damping, RotorFileError> {
    s.known(DAMPING_FIELDS)?;
    let ratio = Range64 { max: 0.999_999, ..Range64::closed(0.0, 1.0, "") };
    let d = if s.has("alpha") || s.has("beta") {
        for f in ["xi1", "xi2", "support_stiffness"] {
            if s.has(f) {
                return Err(s.error(Some(f), "is given with `alpha`/`beta`: give the ratios or the coefficients"));
            }
        }
        Damping::Coefficients {
            alpha: s.opt_f64("alpha", DAMPING_ALPHA)?.unwrap_or(0.0),
            beta: s.opt_f64("beta", DAMPING_BETA)?.unwrap_or(0.0),
        }
    } else {
        Damping::Rayleigh {
            xi: [s.f64("xi1", ratio)?, s.f64("xi2", ratio)?],
            support_stiffness: s.opt_f64("support_stiffness", STIFFNESS)?.unwrap_or(1e9),
        }
    };
    s.finish(DAMPING_FIELDS)?;
    Ok(d)
}

/// The fields of `[reduction]` (a count or a frequency).
const REDUCTION_FIELDS: &[&str] = &["modes", "max_frequency"];

fn reduction(s: &Section) -> Result<ReductionChoice, RotorFileError> {
    s.known(REDUCTION_FIELDS)?;
    let r = match (s.opt_usize("modes", 0)?, s.opt_f64("max_frequency", Range64::open(0.0, 1e6, "Hz"))?) {
        (Some(m), None) if m % 2 == 0 => ReductionChoice::Modes(m),
        (Some(m), None) => {
            return Err(s.error(Some("modes"), format!("is {m}: modes come in x/y twins, so it must be even")))
        }
        (None, Some(f)) => ReductionChoice::MaxFrequency(f),
        _ => return Err(s.error(None, "needs exactly one of `modes` (an even count) or `max_frequency` (Hz)")),
    };
    s.finish(REDUCTION_FIELDS)?;
    Ok(r)
}
