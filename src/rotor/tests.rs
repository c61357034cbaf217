//! The rotor file: the paper's rotor read from `rotors/paper.toml` is the
//! rotor of the core's constants, and bad files are refused with the line,
//! element and field.

use rotorbed_core::geometry;
use rotorbed_core::params::{Parameters, RPM};

use super::*;

#[test]
fn the_paper_rotor_file_is_table_1_and_the_default_parameters() {
    let r = Rotor::paper();
    assert_eq!(r.elements.len(), geometry::N_ELEMENTS);
    assert_eq!(r.n_nodes(), geometry::N_SHAFT_NODES);
    for (e, el) in r.elements.iter().enumerate() {
        assert_eq!(el.length, geometry::ELEMENT_LENGTH[e], "element {}", e + 1);
        assert_eq!(el.outer, [geometry::ELEMENT_DIAMETER[e]; 2], "element {}", e + 1);
        assert_eq!(el.inner, [0.0; 2]);
        assert_eq!(r.materials[el.material].material, Material::STEEL);
    }
    let p = Parameters::default();
    assert_eq!(r.bearings.len(), 2);
    for b in &r.bearings {
        assert_eq!(b.law, BearingLaw::Film(p.bearing));
    }
    assert_eq!(r.node_number(r.bearings[0].node), geometry::LEFT_JOURNAL_NODE);
    assert_eq!(r.node_number(r.bearings[1].node), geometry::RIGHT_JOURNAL_NODE);
    assert_eq!((r.bearings[0].pedestal, r.bearings[1].pedestal), (None, Some(0)));
    let ped = &r.pedestals[0];
    assert_eq!(ped.mass, p.pedestal.mass);
    assert_eq!(ped.damping, [p.pedestal.damping; 2]);
    assert_eq!(ped.stiffness, [p.looseness.foundation_stiffness; 2]);
    let l = ped.looseness.expect("the pedestal is loose");
    assert_eq!((l.enabled, l.bolt_stiffness, l.gap), (true, p.looseness.bolt_stiffness, p.looseness.gap));
    let rub = &r.rubs[0];
    assert_eq!(r.node_number(rub.node), geometry::RUB_NODE);
    assert_eq!(
        (rub.enabled, rub.clearance, rub.stiffness, rub.friction, rub.tolerance),
        (p.rub.enabled, p.rub.clearance, p.rub.stiffness, p.rub.friction, p.rub.tolerance)
    );
    assert_eq!(rub.radius, geometry::DISC_RADIUS);
    assert_eq!(rub.centre, CasingCentre::Auto { reference_speed: p.rub.casing_reference_speed });
    // Half of each disc's unbalance on each of its two nodes, exactly.
    let nodes: Vec<usize> = r.unbalances.iter().map(|u| r.node_number(u.node)).collect();
    let mut expected = geometry::DISC1_NODES.to_vec();
    expected.extend(geometry::DISC2_NODES);
    assert_eq!(nodes, expected);
    assert!(r.unbalances.iter().all(|u| u.magnitude == 0.5 * p.unbalance && u.phase == 0.0));
    assert_eq!(r.damping, Damping::Rayleigh { xi: [p.rayleigh_xi1, p.rayleigh_xi2], support_stiffness: 1e9 });
    assert_eq!(r.reduction, ReductionChoice::Modes(rotorbed_core::reduced::N_MODES));
    // The nonlinear coordinates of the core: both journals, node 19, the pedestal.
    assert_eq!(r.nonlinear_coordinates(), rotorbed_core::reduced::N_NONLINEAR);
    assert_eq!(r.full_order_coordinates(), geometry::N_FULL_DOF);
    assert!(r.discs.is_empty(), "the paper's discs are thick shaft elements");
    let length: f64 = r.elements.iter().map(|e| e.length).sum();
    assert!((length - 0.860).abs() < 1e-12);
}

#[test]
fn the_built_in_paper_rotor_is_the_file_in_rotors() {
    let on_disk = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/rotors/paper.toml")).unwrap();
    assert_eq!(on_disk, PAPER_TOML);
}

/// The paper's file with `from` replaced by `to` (exactly once).
fn edited(from: &str, to: &str) -> String {
    assert_eq!(PAPER_TOML.matches(from).count(), 1, "`{from}` must occur once in paper.toml");
    PAPER_TOML.replacen(from, to, 1)
}

fn error_of(text: &str) -> RotorFileError {
    Rotor::from_toml(text, "bad.toml").expect_err("the file must be refused")
}

/// The 1-based line of the first occurrence of `needle` in `text`.
fn line_of(text: &str, needle: &str) -> usize {
    text[..text.find(needle).expect("needle in text")].matches('\n').count() + 1
}

#[test]
fn an_unknown_field_is_named_with_its_line_and_element() {
    let text = edited("clearance = 200e-6", "clearence = 200e-6");
    let e = error_of(&text);
    assert_eq!(e.line, Some(line_of(&text, "clearence")));
    assert_eq!(e.element.as_deref(), Some("[[rub]] 1 \"rub\""));
    assert_eq!(e.field.as_deref(), Some("clearence"));
    assert!(e.message.contains("did you mean `clearance`"), "{e}");
    assert!(e.to_string().starts_with(&format!("bad.toml:{}:", line_of(&text, "clearence"))), "{e}");
}

#[test]
fn a_clearance_in_millimetres_is_a_unit_slip() {
    // 0.3 (mm meant) on the left bearing: c/R = 30.
    let text = PAPER_TOML.replacen("clearance = 0.3e-3         # m", "clearance = 0.3", 1);
    let e = error_of(&text);
    assert_eq!(e.field.as_deref(), Some("clearance"));
    assert_eq!(e.element.as_deref(), Some("[[bearing]] 1 \"journal_left\""));
    assert_eq!(e.line, Some(line_of(&text, "clearance = 0.3\n")));
    assert!(e.message.contains("unit slip"), "{e}");
}

#[test]
fn a_bearing_at_a_node_that_does_not_exist_is_refused() {
    let text = edited("node = 25", "node = 26");
    let e = error_of(&text);
    assert_eq!(e.element.as_deref(), Some("[[bearing]] 2 \"journal_right\""));
    assert_eq!(e.field.as_deref(), Some("node"));
    assert!(e.message.contains("nodes are 1 to 25"), "{e}");
}

#[test]
fn fewer_than_two_supports_are_refused() {
    let start = PAPER_TOML.find("[[bearing]]\nname = \"journal_right\"").unwrap();
    let end = PAPER_TOML.find("[[rub]]").unwrap();
    let text = format!("{}{}", &PAPER_TOML[..start], &PAPER_TOML[end..]).replace("pedestal = \"pedestal\"", "");
    let text = text.replacen("[[probe]]\nname = \"pedestal\"\npedestal = \"pedestal\"", "", 1);
    // Without the right bearing the pedestal carries nothing: drop it too.
    let p0 = text.find("[[pedestal]]").unwrap();
    let p1 = text.find("[[bearing]]").unwrap();
    let text = format!("{}{}", &text[..p0], &text[p1..]);
    let e = error_of(&text);
    assert!(e.message.contains("at least two supports"), "{e}");
}

#[test]
fn a_zero_length_element_is_refused() {
    let text = edited(
        "length = 0.010\nouter_diameter = 0.020\nmaterial = \"steel\"\n\n[[shaft]]\ncount = 5",
        "length = 0.0\nouter_diameter = 0.020\nmaterial = \"steel\"\n\n[[shaft]]\ncount = 5",
    );
    let e = error_of(&text);
    assert_eq!(e.element.as_deref(), Some("[[shaft]] 1"));
    assert_eq!(e.field.as_deref(), Some("length"));
    assert!(e.message.contains("more than 0"), "{e}");
}

#[test]
fn a_rub_with_no_clearance_is_refused() {
    let text = edited("clearance = 200e-6         # m\n", "");
    let e = error_of(&text);
    assert_eq!(e.element.as_deref(), Some("[[rub]] 1 \"rub\""));
    assert!(e.message.contains("`clearance` is missing"), "{e}");
}

#[test]
fn more_bad_values_name_what_they_must_be() {
    let cases: [(&str, &str, &str); 8] = [
        ("youngs_modulus = 2.06e11", "youngs_modulus = 206", "youngs_modulus"),
        ("viscosity = 0.04           # Pa·s", "viscosity = -0.04", "viscosity"),
        ("mass = 1.0                 # kg (chosen)", "mass = -1.0", "mass"),
        ("material = \"steel\"\n\n[[shaft]]\ncount = 10", "material = \"iron\"\n\n[[shaft]]\ncount = 10", "material"),
        ("friction = 0.3", "friction = \"0.3\"", "friction"),
        ("pedestal = \"pedestal\"\n\n[[rub]]", "pedestal = \"plinth\"\n\n[[rub]]", "pedestal"),
        ("modes = 12", "modes = 11", "modes"),
        ("magnitude = 78e-6          # kg·m", "magnitude = 78", "magnitude"),
    ];
    for (from, to, field) in cases {
        let text = edited(from, to);
        let e = error_of(&text);
        assert_eq!(e.field.as_deref(), Some(field), "{from} -> {to}: {e}");
        assert!(e.line.is_some(), "{e}");
    }
}

#[test]
fn invalid_toml_names_the_line() {
    let text = edited("[damping]", "[damping");
    let e = error_of(&text);
    assert_eq!(e.line, Some(line_of(&text, "[damping")));
    assert!(e.message.contains("not valid TOML"), "{e}");
}

#[test]
fn linear_coefficients_interpolate_and_hold_beyond_the_table() {
    let text = edited(
        "type = \"film\"\nlength = 0.010             # m\ndiameter = 0.020           # m\nclearance = 0.3e-3         # m\nviscosity = 0.04           # Pa·s\nwall_stiffness = 1e9       # N/m (chosen)",
        "type = \"linear\"\nspeed_rpm = [0, 3000, 6000]\nkxx = [1e6, 2e6, 4e6]\nkyy = 3e6\nkxy = [0, 1e5, 3e5]\ncxx = [100, 100, 100]",
    );
    // kyy as one value beside a table of three is refused.
    let e = error_of(&text);
    assert_eq!(e.field.as_deref(), Some("kyy"), "{e}");
    let text = text.replace("kyy = 3e6", "kyy = [3e6, 3e6, 3e6]");
    let r = Rotor::from_toml(&text, "ok.toml").unwrap();
    let law = &r.bearings[0].law;
    let at = |rpm: f64| law.coefficients_at(rpm * RPM).unwrap();
    assert_eq!(at(1500.0).stiffness[0][0], 1.5e6);
    assert!((at(4500.0).stiffness[0][1] - 2e5).abs() < 1e-6);
    assert_eq!(at(9000.0).stiffness[0][0], 4e6, "held beyond the last speed");
    assert_eq!(at(-10.0).stiffness[0][0], 1e6, "held before the first");
    assert_eq!(at(4500.0).stiffness[1][1], 3e6);
    assert_eq!(at(4500.0).damping[0][0], 100.0);
}

#[test]
fn a_name_used_twice_is_named_at_its_second_use() {
    let text = edited("name = \"disc2\"\nnodes = [18, 19]", "name = \"disc1\"\nnodes = [18, 19]");
    let e = error_of(&text);
    assert_eq!(e.field.as_deref(), Some("name"));
    assert_eq!(e.element.as_deref(), Some("[[probe]] 2 \"disc1\""));
    assert_eq!(e.line, Some(line_of(&text, "name = \"disc1\"\nnodes = [18, 19]")));
    assert!(e.message.contains("the name of [[probe]] 1 too"), "{e}");
}

#[test]
fn a_pedestal_that_carries_no_bearing_is_named_with_its_line() {
    let text = edited("wall_stiffness = 1e9\npedestal = \"pedestal\"", "wall_stiffness = 1e9");
    let e = error_of(&text);
    assert_eq!(e.element.as_deref(), Some("[[pedestal]] 1 \"pedestal\""));
    assert_eq!(e.line, Some(line_of(&text, "[[pedestal]]")));
    assert!(e.message.contains("carries 0 bearings"), "{e}");
}

#[test]
fn the_top_level_tables_are_named_as_written() {
    let e = error_of(&edited("first_node = 1", "first_node = 2"));
    assert_eq!((e.element.as_deref(), e.field.as_deref()), (Some("[rotor]"), Some("first_node")));
    assert!(e.message.contains("1 (the default, as the paper numbers) or 0"), "{e}");
    let e = error_of(&edited("modes = 12", "modes = 13"));
    assert_eq!(e.element.as_deref(), Some("[reduction]"));
}

#[test]
fn no_more_modes_than_the_interior_has() {
    // 25 nodes, 6 on the boundary (journals, disc nodes, rub): 44 pairs.
    let text = edited("modes = 12", "modes = 90");
    let e = error_of(&text);
    assert_eq!((e.element.as_deref(), e.field.as_deref()), (Some("[reduction]"), Some("modes")));
    assert_eq!(e.line, Some(line_of(&text, "modes = 90")));
    assert!(e.message.contains("at most 88 modes"), "{e}");
    assert!(Rotor::from_toml(&edited("modes = 12", "modes = 88"), "ok.toml").is_ok());
    // One element on two bearings: 2 pairs, fewer than the default 12 modes need.
    let short = "[rotor]\nname = \"short\"\n\n[[material]]\nname = \"steel\"\ndensity = 7850\nyoungs_modulus = 2e11\n\
                 poisson_ratio = 0.3\n\n[[shaft]]\nlength = 0.1\nouter_diameter = 0.02\nmaterial = \"steel\"\n\n\
                 [[bearing]]\nnode = 1\ntype = \"linear\"\nkxx = 1e7\nkyy = 1e7\n\n\
                 [[bearing]]\nnode = 2\ntype = \"linear\"\nkxx = 1e7\nkyy = 1e7\n";
    let e = error_of(short);
    assert!(e.message.contains("has no [reduction] table, so the reduction keeps 12 modes"), "{e}");
    assert!(e.message.contains("at most 4 modes"), "{e}");
    let ok = format!("{short}\n[reduction]\nmodes = 4\n");
    assert!(Rotor::from_toml(&ok, "ok.toml").is_ok());
}

#[test]
fn a_misspelt_field_is_named_even_where_it_chooses_the_form() {
    // `mas`: not a disc by dimensions missing its `outer_diameter`.
    let text = format!("{PAPER_TOML}\n[[disc]]\nnode = 9\nmas = 1.2\npolar_inertia = 1e-3\ndiametral_inertia = 1e-3\n");
    let e = error_of(&text);
    assert_eq!((e.element.as_deref(), e.field.as_deref()), (Some("[[disc]] 1"), Some("mas")));
    assert!(e.message.contains("did you mean `mass`"), "{e}");
    // `beeta`: not the ratios missing their `xi1`.
    let e = error_of(&edited(
        "xi1 = 0.02                 # chosen\nxi2 = 0.02                 # chosen\n\
         support_stiffness = 1e9    # N/m: the reference modes' supports at the bearings",
        "alpha = 0.0\nbeeta = 1e-5",
    ));
    assert_eq!((e.element.as_deref(), e.field.as_deref()), (Some("[damping]"), Some("beeta")));
    // `sped_rpm`: not coefficients of the wrong count for constant ones.
    let text = edited(
        "type = \"film\"\nlength = 0.010             # m\ndiameter = 0.020           # m\nclearance = 0.3e-3         # m\nviscosity = 0.04           # Pa·s\nwall_stiffness = 1e9       # N/m (chosen)",
        "type = \"linear\"\nsped_rpm = [0, 3000]\nkxx = [1e6, 2e6]\nkyy = [1e6, 2e6]",
    );
    let e = error_of(&text);
    assert_eq!(e.field.as_deref(), Some("sped_rpm"), "{e}");
    assert!(e.message.contains("did you mean `speed_rpm`"), "{e}");
}

/// A shaft element's and a layer's own `alpha` and `beta` are read onto
/// each element of the `[[shaft]]` (every one of its `count`), and a
/// negative one is refused with its element and field.
#[test]
fn an_elements_own_damping_is_read_and_a_negative_one_refused() {
    let first = "length = 0.010\nouter_diameter = 0.020\nmaterial = \"steel\"\n\n[[shaft]]\ncount = 5";
    let own = |pair: &str| {
        edited(first, &first.replacen("material = \"steel\"", &format!("material = \"steel\"\n{pair}"), 1))
    };
    let r = Rotor::from_toml(&own("alpha = 2.5\nbeta = 1e-4"), "own.toml").unwrap();
    assert_eq!(r.elements[0].damping, [2.5, 1e-4]);
    assert!(r.elements[1..].iter().all(|e| e.damping == [0.0; 2]), "only the first [[shaft]] has its own");
    assert!(r.has_element_damping() && !Rotor::paper().has_element_damping());
    let e = error_of(&own("beta = -1e-4"));
    assert_eq!((e.element.as_deref(), e.field.as_deref()), (Some("[[shaft]] 1"), Some("beta")));
    let sleeve = own("layers = [{ outer_diameter = 0.03, inner_diameter = 0.02, material = \"steel\", alpha = 1.0 }]");
    let r = Rotor::from_toml(&sleeve, "sleeve.toml").unwrap();
    assert_eq!((r.elements[0].damping, r.elements[0].layers[0].damping), ([0.0; 2], [1.0, 0.0]));
    let e = error_of(&sleeve.replace("alpha = 1.0", "alpha = -1.0"));
    assert_eq!(e.field.as_deref(), Some("alpha"), "{e}");
}
