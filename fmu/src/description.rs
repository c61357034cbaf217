//! `modelDescription.xml` (FMI 2.0 and 3.0) and `documentation/index.html`
//! of any [`Model`], written from its variable table. The GUID (FMI 2.0) and
//! the instantiation token (FMI 3.0) hash the rest of the description, so any
//! change of the interface changes them.

use std::fmt::Write;

use crate::instance::LOG_CATEGORIES;
use crate::model::{Kind, Model, Variable, TIME_VALUE_REFERENCE};

/// FMI version of a description.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Version {
    /// FMI 2.0.
    Fmi2,
    /// FMI 3.0.
    Fmi3,
}

/// Base units, in the order of FMI's `BaseUnit` attributes.
const BASE: [&str; 8] = ["kg", "m", "s", "A", "K", "mol", "cd", "rad"];

/// Exponents of [`BASE`] of a unit symbol (SI base and derived units).
fn symbol(s: &str) -> Option<[i32; 8]> {
    if let Some(i) = BASE.iter().position(|b| *b == s) {
        let mut e = [0; 8];
        e[i] = 1;
        return Some(e);
    }
    //         kg  m   s   A  K mol cd rad
    Some(match s {
        "g" => return None, // only kg: no prefixes
        "N" => [1, 1, -2, 0, 0, 0, 0, 0],
        "Pa" => [1, -1, -2, 0, 0, 0, 0, 0],
        "J" => [1, 2, -2, 0, 0, 0, 0, 0],
        "W" => [1, 2, -3, 0, 0, 0, 0, 0],
        "V" => [1, 2, -3, -1, 0, 0, 0, 0],
        "Ohm" => [1, 2, -3, -2, 0, 0, 0, 0],
        "Hz" => [0, 0, -1, 0, 0, 0, 0, 0],
        "C" => [0, 0, 1, 1, 0, 0, 0, 0],
        "H" => [1, 2, -2, -2, 0, 0, 0, 0],
        "Wb" => [1, 2, -2, -1, 0, 0, 0, 0],
        "T" => [1, 0, -2, -1, 0, 0, 0, 0],
        _ => return None,
    })
}

/// The base-unit exponents of a unit in Modelica notation: factors joined
/// by `.` (product) or `/` (divides by the next factor), each a symbol with
/// an optional integer exponent (`N.s/m`, `m/s2`, `kg.m2`). `None` for a
/// unit it cannot read.
pub fn base_unit(unit: &str) -> Option<[i32; 8]> {
    let mut total = [0; 8];
    let mut sign = 1;
    let mut rest = unit;
    loop {
        let end = rest.find(['.', '/']).unwrap_or(rest.len());
        let factor = &rest[..end];
        let digits = factor.find(|c: char| c.is_ascii_digit() || c == '-').unwrap_or(factor.len());
        let (name, power) = factor.split_at(digits);
        let power: i32 = if power.is_empty() { 1 } else { power.parse().ok()? };
        let e = symbol(name)?;
        for (t, x) in total.iter_mut().zip(e) {
            *t += sign * power * x;
        }
        if end == rest.len() {
            return Some(total);
        }
        sign = if rest.as_bytes()[end] == b'/' { -1 } else { 1 };
        rest = &rest[end + 1..];
    }
}

/// A double as XML text that reads back to the same bits.
pub fn real_text(v: f64) -> String {
    if v.is_infinite() {
        if v > 0.0 { "INF" } else { "-INF" }.into()
    } else {
        format!("{v:?}")
    }
}

/// Escapes text for XML attributes and HTML.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// The unit of a variable (`"1"`: dimensionless; Booleans have none).
fn unit_of<M: Model>(k: &Kind<M>) -> Option<&'static str> {
    match *k {
        Kind::RealParameter { unit, .. } | Kind::RealInput { unit, .. } | Kind::RealOutput { unit, .. } => Some(unit),
        _ => None,
    }
}

/// Causality, variability and initial of a variable.
fn roles<M: Model>(k: &Kind<M>) -> (&'static str, &'static str, Option<&'static str>) {
    match k {
        Kind::RealParameter { .. } | Kind::BooleanParameter { .. } => ("parameter", "fixed", Some("exact")),
        Kind::RealInput { .. } => ("input", "continuous", None),
        Kind::BooleanInput { .. } => ("input", "discrete", None),
        Kind::RealOutput { .. } => ("output", "continuous", Some("calculated")),
        Kind::BooleanOutput { .. } => ("output", "discrete", Some("calculated")),
    }
}

/// The start value as XML text (parameters and inputs).
fn start<M: Model>(p: &M::Parameters, u: &M::Inputs, k: &Kind<M>) -> Option<String> {
    match k {
        Kind::RealParameter { get, .. } => Some(real_text(get(p))),
        Kind::BooleanParameter { get, .. } => Some(get(p).to_string()),
        Kind::RealInput { get, .. } => Some(real_text(get(u))),
        Kind::BooleanInput { get, .. } => Some(get(u).to_string()),
        _ => None,
    }
}

fn is_real<M: Model>(k: &Kind<M>) -> bool {
    unit_of(k).is_some()
}

fn is_output<M: Model>(k: &Kind<M>) -> bool {
    matches!(k, Kind::RealOutput { .. } | Kind::BooleanOutput { .. })
}

/// Stands for the GUID or token while hashing.
const TOKEN: &str = "@TOKEN@";

/// A GUID-shaped hash of `text` (two FNV-1a 64-bit hashes).
fn hash_guid(text: &str) -> String {
    let fnv = |offset: u64| text.bytes().fold(offset, |h, b| (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3));
    let (a, b) = (fnv(0xcbf2_9ce4_8422_2325), fnv(0xcbf2_9ce4_8422_2325 ^ 0x9e37_79b9_7f4a_7c15));
    format!(
        "{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}",
        a >> 32,
        (a >> 16) & 0xffff,
        a & 0xffff,
        b >> 48,
        b & 0xffff_ffff_ffff
    )
}

/// The FMI 2.0 GUID of `M`.
pub fn fmi2_guid<M: Model>(def: &'static M::Definition) -> String {
    hash_guid(&template::<M>(def, Version::Fmi2))
}

/// The FMI 3.0 instantiation token of `M`.
pub fn fmi3_token<M: Model>(def: &'static M::Definition) -> String {
    hash_guid(&template::<M>(def, Version::Fmi3))
}

/// The whole `modelDescription.xml` of `M` for `version`.
pub fn xml<M: Model>(def: &'static M::Definition, version: Version) -> String {
    let t = template::<M>(def, version);
    t.replace(TOKEN, &hash_guid(&t))
}

/// The description with [`TOKEN`] for the GUID or token.
fn template<M: Model>(def: &'static M::Definition, version: Version) -> String {
    let info = &M::INFO;
    let vars = M::variables(def);
    let (p, u) = (M::default_parameters(def), M::default_inputs());
    let mut units: Vec<&str> = vec!["s"];
    for u in vars.iter().filter_map(|v| unit_of(&v.kind)) {
        if u != "1" && !units.contains(&u) {
            units.push(u);
        }
    }
    units.sort();
    let fmi3 = version == Version::Fmi3;

    let mut x = String::new();
    let w = &mut x;
    writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#).unwrap();
    writeln!(w, "<!-- Generated by rotorbed-fmu from the model's variable table: do not edit. -->").unwrap();
    writeln!(
        w,
        r#"<fmiModelDescription fmiVersion="{}" modelName="{}" {}="{TOKEN}" description="{}" generationTool="rotorbed-fmu {}" version="{}" variableNamingConvention="structured"{}>"#,
        if fmi3 { "3.0" } else { "2.0" },
        escape(&M::name(def)),
        if fmi3 { "instantiationToken" } else { "guid" },
        escape(&M::description(def)),
        env!("CARGO_PKG_VERSION"),
        escape(info.version),
        if fmi3 { "" } else { r#" numberOfEventIndicators="0""# },
    )
    .unwrap();
    let id = info.identifier;
    if fmi3 {
        writeln!(
            w,
            r#"  <CoSimulation modelIdentifier="{id}" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>"#
        )
        .unwrap();
    } else {
        writeln!(
            w,
            r#"  <CoSimulation modelIdentifier="{id}" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>"#
        )
        .unwrap();
    }
    writeln!(w, "  <UnitDefinitions>").unwrap();
    for u in &units {
        let e = base_unit(u).unwrap_or_else(|| panic!("unit `{u}` is not one the description can define"));
        let base: String = BASE.iter().zip(e).filter(|(_, e)| *e != 0).map(|(n, e)| format!(" {n}=\"{e}\"")).collect();
        writeln!(w, "    <Unit name=\"{}\">", escape(u)).unwrap();
        writeln!(w, "      <BaseUnit{base}/>").unwrap();
        for d in info.display_units.iter().filter(|d| d.unit == *u) {
            writeln!(w, "      <DisplayUnit name=\"{}\" factor=\"{}\"/>", escape(d.name), real_text(d.factor)).unwrap();
        }
        writeln!(w, "    </Unit>").unwrap();
    }
    writeln!(w, "  </UnitDefinitions>").unwrap();
    writeln!(w, "  <LogCategories>").unwrap();
    for (name, desc) in LOG_CATEGORIES {
        writeln!(w, "    <Category name=\"{name}\" description=\"{}\"/>", escape(desc)).unwrap();
    }
    writeln!(w, "  </LogCategories>").unwrap();
    let e = &info.experiment;
    writeln!(
        w,
        r#"  <DefaultExperiment startTime="{}" stopTime="{}" stepSize="{}"/>"#,
        real_text(e.start),
        real_text(e.stop),
        real_text(e.step)
    )
    .unwrap();
    writeln!(w, "  <ModelVariables>").unwrap();
    let time = r#"name="time" valueReference="0" causality="independent" variability="continuous" description="Simulation time""#;
    debug_assert_eq!(TIME_VALUE_REFERENCE, 0);
    if fmi3 {
        writeln!(w, r#"    <Float64 {time} unit="s"/>"#).unwrap();
    } else {
        writeln!(
            w,
            "    <!-- 1: time -->\n    <ScalarVariable {time}>\n      <Real unit=\"s\"/>\n    </ScalarVariable>"
        )
        .unwrap();
    }
    for (i, v) in vars.iter().enumerate() {
        variable(w, v, i + 2, version, start(&p, &u, &v.kind));
    }
    writeln!(w, "  </ModelVariables>").unwrap();
    writeln!(w, "  <ModelStructure>").unwrap();
    // Without direct feedthrough, an output at a communication point does
    // not depend on the inputs set there: they act over the next step.
    let deps = if info.direct_feedthrough { "" } else { r#" dependencies="""# };
    let outputs: Vec<(usize, u32)> =
        vars.iter().enumerate().filter(|(_, v)| is_output(&v.kind)).map(|(i, v)| (i + 2, v.value_reference)).collect();
    if fmi3 {
        for (_, vr) in &outputs {
            writeln!(w, "    <Output valueReference=\"{vr}\"{deps}/>").unwrap();
        }
        for (_, vr) in &outputs {
            writeln!(w, "    <InitialUnknown valueReference=\"{vr}\"/>").unwrap();
        }
    } else {
        writeln!(w, "    <Outputs>").unwrap();
        for (i, _) in &outputs {
            writeln!(w, "      <Unknown index=\"{i}\"{deps}/>").unwrap();
        }
        writeln!(w, "    </Outputs>").unwrap();
        writeln!(w, "    <InitialUnknowns>").unwrap();
        for (i, _) in &outputs {
            writeln!(w, "      <Unknown index=\"{i}\"/>").unwrap();
        }
        writeln!(w, "    </InitialUnknowns>").unwrap();
    }
    writeln!(w, "  </ModelStructure>").unwrap();
    writeln!(w, "</fmiModelDescription>").unwrap();
    x
}

/// One variable, `index` its 1-based position (FMI 2.0 comments and indices).
fn variable<M: Model>(w: &mut String, v: &Variable<M>, index: usize, version: Version, start: Option<String>) {
    let (causality, variability, initial) = roles(&v.kind);
    let mut common = format!(
        r#"name="{}" valueReference="{}" causality="{causality}" variability="{variability}""#,
        escape(v.name),
        v.value_reference
    );
    if let Some(i) = initial {
        write!(common, r#" initial="{i}""#).unwrap();
    }
    write!(common, r#" description="{}""#, escape(v.description)).unwrap();
    let mut typed = String::new();
    if let Some(u) = unit_of(&v.kind).filter(|u| *u != "1") {
        write!(typed, r#" unit="{}""#, escape(u)).unwrap();
    }
    if let Kind::RealInput { display_unit: Some(d), .. } = v.kind {
        write!(typed, r#" displayUnit="{}""#, escape(d)).unwrap();
    }
    if let Some(s) = start {
        write!(typed, r#" start="{s}""#).unwrap();
    }
    let ty = match (version, is_real(&v.kind)) {
        (Version::Fmi3, true) => "Float64",
        (Version::Fmi2, true) => "Real",
        (_, false) => "Boolean",
    };
    match version {
        Version::Fmi3 => writeln!(w, "    <{ty} {common}{typed}/>").unwrap(),
        Version::Fmi2 => writeln!(
            w,
            "    <!-- {index}: {} -->\n    <ScalarVariable {common}>\n      <{ty}{typed}/>\n    </ScalarVariable>",
            v.name
        )
        .unwrap(),
    }
}

/// `documentation/index.html`: the model's own text, then the interface
/// (input timing, states, logging), the log categories and the variables.
pub fn documentation<M: Model>(def: &'static M::Definition, version: Version) -> String {
    let info = &M::INFO;
    let (p, u) = (M::default_parameters(def), M::default_inputs());
    let mut rows = String::new();
    for v in M::variables(def) {
        let (causality, _, _) = roles(&v.kind);
        let ty = if is_real(&v.kind) { "Real" } else { "Boolean" };
        let unit = match v.kind {
            Kind::RealInput { unit, display_unit: Some(d), .. } => format!("{unit} (display {d})"),
            _ => unit_of(&v.kind).filter(|u| *u != "1").unwrap_or("").to_string(),
        };
        let default = start(&p, &u, &v.kind).unwrap_or_default();
        writeln!(
            rows,
            "<tr><td><code>{}</code></td><td>{}</td><td>{causality}</td><td>{ty}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            escape(v.name),
            v.value_reference,
            escape(&unit),
            escape(&default),
            escape(v.description)
        )
        .unwrap();
    }
    let cats: String =
        LOG_CATEGORIES.iter().map(|(n, d)| format!("<li><code>{n}</code>: {}</li>\n", escape(d))).collect();
    let (fmi, timing) = match version {
        Version::Fmi2 => (
            "FMI 2.0",
            "<li>An input set before <code>fmi2DoStep(t<sub>c</sub>, h)</code> is its value at t<sub>c</sub>. \
             Without a derivative it is held over the step. <code>fmi2SetRealInputDerivatives</code> with order 1 \
             sets its first derivative u&#775;: over the step the input is u + u&#775;&#183;(t &#8722; t<sub>c</sub>) \
             (<code>canInterpolateInputs=\"true\"</code>). A derivative holds, like a value, until it is set again \
             (set it to 0 to hold the input); higher orders are refused with <code>fmi2Error</code> and a logged \
             reason.</li>",
        ),
        Version::Fmi3 => (
            "FMI 3.0",
            "<li>An input set before <code>fmi3DoStep(t<sub>c</sub>, h)</code> is its value at t<sub>c</sub> and is \
             held over the step. FMI 3.0 has no input derivatives; it offers intermediate updates in their place, \
             which this FMU does not provide (<code>providesIntermediateUpdate=\"false\"</code>): for a ramp, step \
             at finer communication points or use the FMI 2.0 FMU with its input derivative.</li>",
        ),
    };
    let feedthrough = if info.direct_feedthrough {
        "Outputs depend directly on the inputs set at the same communication point."
    } else {
        "Outputs have no direct feedthrough: an output at a communication point does not depend on the inputs set \
         there."
    };
    format!(
        r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{name} FMU ({fmi})</title>
<style>body{{font-family:sans-serif;max-width:60em;margin:2em auto}} td,th{{border:1px solid #ccc;padding:2px 6px}} table{{border-collapse:collapse}}</style>
</head><body>
<h1>{name}: {description} ({fmi} Co-Simulation)</h1>
{model}
<h2>Co-simulation interface</h2>
<ul>
{timing}
<li>{feedthrough}</li>
<li>Every parameter is fixed: set it before leaving the initialization mode, where the model is built and every value
checked; a value the model refuses gives an error whose message names the parameter.</li>
<li>Variable communication step sizes, getting, setting and serializing the FMU state (a restored state continues bit
for bit, also in another process), several instances per process and instances on different threads are supported.</li>
<li>A step the solver cannot complete is discarded (<code>Discard</code>, the state kept at the last communication
point, the mode StepFailed/StepDiscarded): restore a saved state and retry with a smaller step. Bad arguments, values
and calls out of sequence give <code>Error</code> with a logged cause.</li>
<li>Discards and errors are always passed to the logger; other messages when their category is on.</li>
<li>Reference results: <code>extra/org.fmi-standard.fmi-ls-ref/</code> (see <a href="fmi-ls-ref.html">fmi-ls-ref.html</a>).</li>
</ul>
<h2>Log categories</h2>
<ul>
{cats}</ul>
<h2>Variables</h2>
<table><tr><th>name</th><th>value reference</th><th>causality</th><th>type</th><th>unit</th><th>start</th><th>description</th></tr>
<tr><td><code>time</code></td><td>0</td><td>independent</td><td>Real</td><td>s</td><td></td><td>Simulation time</td></tr>
{rows}</table>
</body></html>
"#,
        name = escape(&M::name(def)),
        description = escape(&M::description(def)),
        model = M::documentation(def),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_read_as_products_and_quotients_of_base_units() {
        assert_eq!(base_unit("m"), Some([0, 1, 0, 0, 0, 0, 0, 0]));
        assert_eq!(base_unit("rad/s"), Some([0, 0, -1, 0, 0, 0, 0, 1]));
        assert_eq!(base_unit("m/s2"), Some([0, 1, -2, 0, 0, 0, 0, 0]));
        // N.s/m = kg/s; Pa.s = kg/(m s); N.m = J.
        assert_eq!(base_unit("N.s/m"), Some([1, 0, -1, 0, 0, 0, 0, 0]));
        assert_eq!(base_unit("Pa.s"), Some([1, -1, -1, 0, 0, 0, 0, 0]));
        assert_eq!(base_unit("N.m"), base_unit("J"));
        assert_eq!(base_unit("kg.m2"), Some([1, 2, 0, 0, 0, 0, 0, 0]));
        // V.A = W; Ohm = V/A.
        assert_eq!(base_unit("V.A"), base_unit("W"));
        assert_eq!(base_unit("V/A"), base_unit("Ohm"));
        assert_eq!(base_unit("furlong"), None);
        assert_eq!(base_unit("m/"), None);
    }

    #[test]
    fn reals_round_trip_through_their_text() {
        for v in [0.1, 1e-300, 156e-6, f64::MAX, -0.0, 30.0 / std::f64::consts::PI] {
            assert_eq!(real_text(v).parse::<f64>().unwrap().to_bits(), v.to_bits());
        }
        assert_eq!(real_text(f64::INFINITY), "INF");
    }
}
