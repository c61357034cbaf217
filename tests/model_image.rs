//! The model image (`rotorbed_core::image`): what the FMU and the firmware
//! read instead of a rotor file. Decoded, it runs as the model it was
//! written from, bit for bit; bytes that are not an image, or an image
//! with a value out of range, are refused with the part or element named.

use std::path::Path;

use rotorbed::core_model::{core_model, image, GeneralSimulator, ImageSizes, H_MAX};
use rotorbed::rotor::Rotor;
use rotorbed_core::image::{Image, ImageError, Named};
use rotorbed_core::layout::ElementKind;
use rotorbed_core::params::{Parameters, RPM};
use rotorbed_core::RotorModel;

fn with_big_stack<T: Send + 'static>(f: impl FnOnce() -> T + Send + 'static) -> T {
    std::thread::Builder::new().stack_size(64 << 20).spawn(f).unwrap().join().unwrap()
}

fn rotor(name: &str) -> Rotor {
    Rotor::from_file(&Path::new(env!("CARGO_MANIFEST_DIR")).join("rotors").join(name)).unwrap()
}

fn run() -> Parameters {
    let mut p = Parameters::default();
    p.initial_speed = 2500.0 * RPM;
    p
}

/// Every rotor's padded image, decoded, builds the simulator `core_model`
/// builds (the same shaft, layout and parameters) and steps bit for bit as
/// it does through a run-up with both faults; also the overhung rotor with
/// a damping pair of its own on each shaft element (the image's `C_e`).
#[test]
fn a_padded_image_runs_as_the_model_it_was_written_from() {
    with_big_stack(|| {
        let mut damped = rotor("overhung.toml");
        for (i, e) in damped.elements.iter_mut().enumerate() {
            e.damping = [2.0 * (i % 3) as f64, 1e-4 * (1 + i % 2) as f64];
        }
        let rotors = ["paper.toml", "overhung.toml", "three-bearing.toml", "loose-left.toml"].map(|n| (n, rotor(n)));
        for (name, r) in rotors.into_iter().chain([("overhung.toml, elements' own damping", damped)]) {
            let direct = core_model(&r, &run()).unwrap();
            let bytes = image(&r, &run(), ImageSizes::Padded).unwrap();
            let decoded = Image::decode(&bytes).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!(decoded.layout, direct.layout, "{name}");
            assert_eq!(decoded.parameters, direct.params, "{name}");
            let mut shaft = Box::new(RotorModel::<H_MAX> { ..*direct.rotor });
            shaft.mass.fill(f64::NAN);
            shaft.element_damping.fill(f64::NAN);
            decoded.shaft_into(&mut shaft).unwrap();
            assert!(shaft.mass == direct.rotor.mass && shaft.gyroscopic == direct.rotor.gyroscopic, "{name}");
            assert!(shaft.element_damping == direct.rotor.element_damping, "{name}");
            let own = name.contains("own damping");
            assert_eq!(shaft.element_damping.amax() > 0.0, own, "{name}");
            let shaft: &'static RotorModel<H_MAX> = Box::leak(shaft);
            let mut a = direct.simulator().unwrap();
            let mut b = Box::new(GeneralSimulator::with_layout(decoded.parameters, shaft, decoded.layout).unwrap());
            for k in 0..400 {
                let speed = (2500.0 + 2.0 * k as f64) * RPM;
                a.step(1e-3, speed).unwrap();
                b.step(1e-3, speed).unwrap();
            }
            assert_eq!(a.readings(), b.readings(), "{name}");
            assert_eq!(a.outputs().drive_torque.to_bits(), b.outputs().drive_torque.to_bits(), "{name}");
            let names = decoded.names;
            assert_eq!(names.rotor, r.name);
            for (i, p) in r.probes.iter().enumerate() {
                assert_eq!(names.of(Named::Probe, i), p.name);
            }
            for (i, b) in r.bearings.iter().enumerate() {
                assert_eq!(names.of(Named::Element(ElementKind::Bearing), i), b.name);
            }
        }
    });
}

/// An exact image is the leading block of the padded one: the same
/// matrices without the padding's unit oscillators.
#[test]
fn an_exact_image_is_the_rotors_own_size() {
    let r = rotor("overhung.toml");
    let exact = Image::decode(&image(&r, &run(), ImageSizes::Exact).unwrap()).unwrap().pairs;
    let reduction = rotorbed::reduction::Reduction::of_rotor(&rotorbed::full::FullShaft::of(&r), &r);
    assert_eq!(exact, reduction.len() / 2);
    assert!(exact < H_MAX);
}

/// Bytes that are cut, altered in their header or carrying a value out of
/// range are refused, naming what is wrong.
#[test]
fn a_broken_image_is_refused_with_what_is_wrong() {
    let bytes = image(&rotor("overhung.toml"), &run(), ImageSizes::Exact).unwrap();
    for cut in [0, 3, 11, 100, bytes.len() / 2, bytes.len() - 1] {
        let e = Image::decode(&bytes[..cut]).unwrap_err();
        assert!(matches!(e, ImageError::Header | ImageError::Truncated(_)), "cut at {cut}: {e}");
    }
    let mut other = bytes.clone();
    other[4] = 9;
    assert_eq!(Image::decode(&other).unwrap_err(), ImageError::Header);
    let mut longer = bytes.clone();
    longer.push(0);
    assert_eq!(Image::decode(&longer).unwrap_err(), ImageError::Trailing);
    // A bearing's clearance made negative, found by its bytes.
    let clearance = 60e-6f64.to_le_bytes();
    let at = bytes.windows(8).position(|w| w == clearance).expect("the film's clearance is in the image");
    let mut bad = bytes.clone();
    bad[at..at + 8].copy_from_slice(&(-60e-6f64).to_le_bytes());
    let e = Image::decode(&bad).unwrap_err();
    assert!(matches!(e, ImageError::Element(l) if l.field == "clearance" && l.element == ElementKind::Bearing), "{e}");
    assert!(e.to_string().contains("bearing 0 clearance"), "{e}");
    // A shaft matrix of another size than the simulator's.
    let decoded = Image::decode(&bytes).unwrap();
    let mut model = Box::new(RotorModel::<H_MAX> { ..*core_model(&rotor("overhung.toml"), &run()).unwrap().rotor });
    assert!(matches!(decoded.shaft_into(&mut model), Err(ImageError::Size { .. })));
}

/// A rotor's linear bearings go into the image with their tables' rule
/// (ROSS's pchip and linear ones here): decoded, the same layout. A rule
/// code that is none, speeds out of order or a coefficient not finite are
/// refused.
#[test]
fn a_tables_rule_goes_into_the_image_and_bad_tables_are_refused() {
    let ross = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/ross/tapered_three_bearing.toml");
    let r = Rotor::from_file(&ross).unwrap();
    let bytes = image(&r, &run(), ImageSizes::Padded).unwrap();
    let decoded = Image::decode(&bytes).unwrap();
    let direct = with_big_stack(move || core_model(&r, &run()).unwrap().layout);
    assert_eq!(decoded.layout, direct);
    // Bearing 0: on the ground (255), linear (1), rows 0..6, pchip (2).
    let at = bytes.windows(5).position(|w| w == [255, 1, 0, 6, 2]).expect("bearing 0's law in the image") + 4;
    let mut bad = bytes.clone();
    bad[at] = 3;
    assert_eq!(Image::decode(&bad).unwrap_err(), ImageError::Invalid("layout"));
    let with = |old: f64, new: f64| {
        let at = bytes.windows(8).position(|w| w == old.to_le_bytes()).expect("the value in the image");
        let mut bad = bytes.clone();
        bad[at..at + 8].copy_from_slice(&new.to_le_bytes());
        Image::decode(&bad).unwrap_err()
    };
    for (old, new, requirement) in [(150.0, 400.0, "above the speed of the row before"), (1.9e7, f64::NAN, "finite")] {
        let e = with(old, new);
        assert!(
            matches!(e, ImageError::Element(l) if l.field == "coefficients" && l.requirement == requirement),
            "{old} -> {new}: {e}"
        );
    }
}
