//! The committed model descriptions (`modelDescription/`) against the code:
//! the generator's output, and (read back with an XML parser, independently
//! of the generator) every value reference, type, causality, unit and start
//! value against the core's tables.

use rotorbed_core::params::{BOOLEAN_PARAMETERS, REAL_PARAMETERS};
use rotorbed_core::{Outputs, Parameters};
use rotorbed_fmu::description::{self, Version};
use rotorbed_fmu::instance::LOG_CATEGORIES;
use rotorbed_fmu::rotorbed::{
    Rotorbed, REAL_OUTPUTS, RUB_CONTACT_NAME, VR_BOOLEAN_PARAMETERS, VR_MONITOR_OUTPUTS, VR_MONITOR_PARAMETERS,
    VR_REAL_PARAMETERS, VR_RUB_CONTACT, VR_SPEED,
};

type Expected = (&'static str, &'static str, Option<String>, Option<String>);

/// The monitor's outputs of the paper rotor as docs/fmu.md lists them, in
/// value-reference order from 300: (name, type, unit).
fn monitor_outputs() -> Vec<(String, &'static str, Option<String>)> {
    let probes = ["disc1", "disc2", "journal_left", "journal_right", "pedestal"];
    let real = |n: String, u: &str| (n, "Real", Some(u.to_string()));
    let mut out = Vec::new();
    for p in probes {
        for d in ["x", "y"] {
            out.push(real(format!("{p}.{d}.gap"), "m"));
            out.push(real(format!("{p}.{d}.direct"), "m"));
            for o in ["half_x", "one_x", "two_x", "three_x"] {
                out.push(real(format!("{p}.{d}.{o}.amplitude"), "m"));
                out.push(real(format!("{p}.{d}.{o}.phase"), "rad"));
            }
        }
        out.push(real(format!("{p}.smax"), "m"));
        out.push(real(format!("{p}.one_x.forward"), "m"));
        out.push(real(format!("{p}.one_x.backward"), "m"));
    }
    for b in ["bearing_left", "bearing_right"] {
        out.push(real(format!("{b}.eccentricity"), "1"));
        out.push(real(format!("{b}.attitude"), "rad"));
    }
    out.push(real("rub.contact_fraction".into(), "1"));
    out.push(real("rub.impacts".into(), "1"));
    out.push(real("pedestal.lift_fraction".into(), "1"));
    out.push(real("monitor.speed".into(), "rad/s"));
    out.push(real("monitor.revolutions".into(), "1"));
    for p in probes {
        out.push((format!("{p}.alert"), "Boolean", None));
        out.push((format!("{p}.danger"), "Boolean", None));
    }
    out.push(("monitor.ready".into(), "Boolean", None));
    out
}

/// The monitor's parameters, from 500: (name, type, unit, start).
const MONITOR_PARAMETERS: [(&str, &str, Option<&str>, &str); 8] = [
    ("monitor.window", "Real", Some("1"), "8.0"),
    ("alarm.delay", "Real", Some("1"), "3.0"),
    ("alarm.hysteresis", "Real", Some("1"), "0.05"),
    ("alarm.direct.alert", "Real", Some("m"), "0.0"),
    ("alarm.direct.danger", "Real", Some("m"), "0.0"),
    ("alarm.one_x.alert", "Real", Some("m"), "0.0"),
    ("alarm.one_x.danger", "Real", Some("m"), "0.0"),
    ("alarm.direct.iso", "Boolean", None, "true"),
];

fn committed(path: &str) -> String {
    let p = format!("{}/../modelDescription/{path}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{p}: {e}"))
}

const FILES: [(&str, Version); 2] =
    [("modelDescription.xml", Version::Fmi2), ("fmi3/modelDescription.xml", Version::Fmi3)];

#[test]
fn committed_xml_is_the_generated_one() {
    for (path, v) in FILES {
        assert!(
            committed(path) == description::xml::<Rotorbed>(&(), v),
            "modelDescription/{path} is stale: run `cargo xtask model-description`"
        );
    }
    assert!(
        committed("drive/modelDescription.xml") == description::xml::<rotorbed_fmu::drive::Drive>(&(), Version::Fmi2),
        "modelDescription/drive/modelDescription.xml is stale: run `cargo xtask model-description`"
    );
}

/// What the core's tables say a variable is: (type, causality, unit, start).
fn expected(name: &str, vr: u32) -> Expected {
    let d = Parameters::default();
    if vr == 0 {
        return ("Real", "independent", Some("s".into()), None);
    }
    if vr == VR_SPEED {
        assert_eq!(name, "speed");
        return ("Real", "input", Some("rad/s".into()), Some("0.0".into()));
    }
    // 2–13 the first twelve outputs in the core's order, 15 `drive.torque`.
    let output_vrs = (2..14).chain([15]);
    if let Some(i) = output_vrs.clone().position(|x| x == vr) {
        assert_eq!(name, REAL_OUTPUTS[i].name);
        assert_eq!(REAL_OUTPUTS[i].value_reference, vr);
        return ("Real", "output", Some(REAL_OUTPUTS[i].unit.into()), None);
    }
    assert_eq!(output_vrs.count(), REAL_OUTPUTS.len());
    if vr == VR_RUB_CONTACT {
        assert_eq!(name, RUB_CONTACT_NAME);
        return ("Boolean", "output", None, None);
    }
    if let Some(p) = vr.checked_sub(VR_REAL_PARAMETERS).and_then(|i| REAL_PARAMETERS.get(i as usize)) {
        assert_eq!(name, p.name);
        let v = (p.get)(&d);
        let text = if v.is_infinite() { "INF".to_string() } else { format!("{v:?}") };
        return ("Real", "parameter", Some(p.unit.into()), Some(text));
    }
    if let Some(p) = vr.checked_sub(VR_BOOLEAN_PARAMETERS).and_then(|i| BOOLEAN_PARAMETERS.get(i as usize)) {
        assert_eq!(name, p.name);
        return ("Boolean", "parameter", None, Some((p.get)(&d).to_string()));
    }
    if let Some((n, ty, unit)) =
        vr.checked_sub(VR_MONITOR_OUTPUTS).and_then(|i| monitor_outputs().get(i as usize).cloned())
    {
        assert_eq!(name, n);
        return (ty, "output", unit, None);
    }
    if let Some((n, ty, unit, start)) =
        vr.checked_sub(VR_MONITOR_PARAMETERS).and_then(|i| MONITOR_PARAMETERS.get(i as usize))
    {
        assert_eq!(name, *n);
        return (ty, "parameter", unit.map(String::from), Some(start.to_string()));
    }
    panic!("{name}: value reference {vr} is not one of the code's")
}

#[test]
fn every_variable_agrees_with_the_core_tables() {
    for (path, version) in FILES {
        let text = committed(path);
        let doc = roxmltree::Document::parse(&text).expect("well-formed XML");
        let root = doc.root_element();
        let fmi3 = version == Version::Fmi3;
        assert_eq!(root.attribute("fmiVersion"), Some(if fmi3 { "3.0" } else { "2.0" }));
        let token =
            if fmi3 { description::fmi3_token::<Rotorbed>(&()) } else { description::fmi2_guid::<Rotorbed>(&()) };
        assert_eq!(root.attribute(if fmi3 { "instantiationToken" } else { "guid" }), Some(token.as_str()));
        let cs = root.children().find(|n| n.has_tag_name("CoSimulation")).expect("CoSimulation");
        assert_eq!(cs.attribute("modelIdentifier"), Some("rotorbed"));
        let caps: &[&str] = if fmi3 {
            &["canHandleVariableCommunicationStepSize", "canGetAndSetFMUState", "canSerializeFMUState"]
        } else {
            &[
                "canHandleVariableCommunicationStepSize",
                "canGetAndSetFMUstate",
                "canSerializeFMUstate",
                "canInterpolateInputs",
            ]
        };
        for cap in caps {
            assert_eq!(cs.attribute(*cap), Some("true"), "{path}: {cap}");
        }
        let cats: Vec<_> =
            root.descendants().filter(|n| n.has_tag_name("Category")).map(|n| n.attribute("name").unwrap()).collect();
        assert_eq!(cats, LOG_CATEGORIES.iter().map(|c| c.0).collect::<Vec<_>>());

        // The variables: FMI 2.0 ScalarVariable with a typed child, FMI 3.0 typed elements.
        let mv = root.children().find(|n| n.has_tag_name("ModelVariables")).expect("ModelVariables");
        let vars: Vec<_> = mv.children().filter(|n| n.is_element()).collect();
        assert_eq!(
            vars.len(),
            1 + 1
                + REAL_OUTPUTS.len()
                + 1
                + REAL_PARAMETERS.len()
                + BOOLEAN_PARAMETERS.len()
                + monitor_outputs().len()
                + MONITOR_PARAMETERS.len()
        );
        let mut vrs = Vec::new();
        let mut outputs = Vec::new();
        for (index, v) in vars.iter().enumerate() {
            let (ty_node, ty) = if fmi3 {
                (*v, v.tag_name().name())
            } else {
                let t = v.first_element_child().expect("a type element");
                (t, t.tag_name().name())
            };
            let ty = if ty == "Float64" { "Real" } else { ty };
            let name = v.attribute("name").unwrap();
            let vr: u32 = v.attribute("valueReference").unwrap().parse().unwrap();
            let (want_ty, causality, unit, start) = expected(name, vr);
            assert_eq!((ty, v.attribute("causality").unwrap()), (want_ty, causality), "{path}: {name}");
            assert_eq!(ty_node.attribute("unit").map(String::from), unit.filter(|u| u != "1"), "{path}: {name} unit");
            // Real start values compare as numbers, bit for bit.
            let number = |s: &str| s.replace("INF", "inf").parse::<f64>().map(f64::to_bits).ok();
            let got = ty_node.attribute("start");
            match (got, &start) {
                (Some(g), Some(s)) if want_ty == "Real" => assert_eq!(number(g), number(s), "{path}: {name} start"),
                _ => assert_eq!(got, start.as_deref(), "{path}: {name} start"),
            }
            vrs.push(vr);
            if causality == "output" {
                outputs.push((index + 1, vr));
            }
        }
        vrs.sort();
        let n = vrs.len();
        vrs.dedup();
        assert_eq!(vrs.len(), n, "{path}: value references must be unique over all variables");

        // Every output is in ModelStructure, without dependencies (no feedthrough).
        let ms = root.children().find(|n| n.has_tag_name("ModelStructure")).expect("ModelStructure");
        if fmi3 {
            let listed: Vec<u32> = ms
                .children()
                .filter(|n| n.has_tag_name("Output"))
                .inspect(|n| assert_eq!(n.attribute("dependencies"), Some("")))
                .map(|n| n.attribute("valueReference").unwrap().parse().unwrap())
                .collect();
            assert_eq!(listed, outputs.iter().map(|o| o.1).collect::<Vec<_>>());
        } else {
            let s = ms.children().find(|n| n.has_tag_name("Outputs")).unwrap();
            let listed: Vec<usize> = s
                .children()
                .filter(|n| n.is_element())
                .inspect(|n| assert_eq!(n.attribute("dependencies"), Some("")))
                .map(|n| n.attribute("index").unwrap().parse().unwrap())
                .collect();
            assert_eq!(listed, outputs.iter().map(|o| o.0).collect::<Vec<_>>());
        }
    }
}

#[test]
fn outputs_are_the_cores_list() {
    let core: Vec<(&str, &str)> = Outputs::NAMES
        .iter()
        .zip(Outputs::UNITS.iter())
        .filter(|(n, _)| **n != "rub.contact")
        .map(|(n, u)| (*n, *u))
        .collect();
    let fmu: Vec<(&str, &str)> = REAL_OUTPUTS.iter().map(|o| (o.name, o.unit)).collect();
    assert_eq!(fmu, core);
    assert!(Outputs::NAMES.contains(&RUB_CONTACT_NAME));
    // The getters read the fields the core's `values` lists.
    let o = Outputs {
        disc1_x: 1.0,
        disc1_y: 2.0,
        disc2_x: 3.0,
        disc2_y: 4.0,
        journal_left_x: 5.0,
        journal_left_y: 6.0,
        journal_right_x: 7.0,
        journal_right_y: 8.0,
        pedestal_x: 9.0,
        pedestal_y: 10.0,
        rub_normal_force: 11.0,
        rub_contact: true,
        rotor_angle: 13.0,
        drive_torque: 14.0,
    };
    let values = o.values();
    for r in REAL_OUTPUTS.iter() {
        let i = Outputs::NAMES.iter().position(|n| *n == r.name).unwrap();
        assert_eq!((r.get)(&o), values[i], "{}", r.name);
    }
}
