//! The drive's adapter (`rotorbed_fmu::drive`) against the drive crate it
//! adapts: a step through the `Model` trait is the crate's step bit for bit
//! (held and ramped loads), the variable table reads the outputs and
//! writes the parameters it names, states continue bit for bit, and bad
//! parameters and state bytes are refused with the reason.

use rotorbed_drive::params::REAL_PARAMETERS;
use rotorbed_fmu::drive::{Drive, Inputs, REAL_OUTPUTS, VR_LOAD_TORQUE, VR_REAL_PARAMETERS, VR_VOLTAGE_LIMITED};
use rotorbed_fmu::model::{Kind, Model, StepFailure};

fn steps() -> Vec<(f64, f64, f64)> {
    (0..300)
        .map(|k| (if k % 3 == 0 { 1e-3 } else { 2.5e-4 }, 0.01 * (k % 7) as f64, if k % 2 == 1 { 3.0 } else { 0.0 }))
        .collect()
}

#[test]
fn a_step_is_the_drive_crates_step_bit_for_bit() {
    let p = rotorbed_drive::Parameters { setpoint_ramp_time: 0.1, ..Default::default() };
    let mut fmu = Drive::new(&(), &p).unwrap();
    let mut crate_drive = rotorbed_drive::Drive::new(p).unwrap();
    let mut limited = 0;
    for (h, load, rate) in steps() {
        fmu.step(h, &Inputs { load_torque: load }, &Inputs { load_torque: rate }).unwrap();
        crate_drive.step(h, load, rate).unwrap();
        assert_eq!(*fmu.outputs(), crate_drive.outputs());
        limited += crate_drive.outputs().voltage_limited as u32;
    }
    // A ramp to 10000 rpm in 0.1 s runs into the supply limit.
    assert!(limited > 10, "{limited}");
}

#[test]
fn the_table_reads_the_outputs_and_writes_the_parameters_it_names() {
    let vars = Drive::variables(&());
    let mut fmu = Drive::new(&(), &Drive::default_parameters(&())).unwrap();
    fmu.step(0.05, &Inputs { load_torque: 0.02 }, &Inputs { load_torque: 0.0 }).unwrap();
    let o = *fmu.outputs();
    let fields = [o.speed, o.angle, o.current, o.voltage, o.torque, o.torque_mean, o.speed_setpoint];
    for (i, out) in REAL_OUTPUTS.iter().enumerate() {
        let v = vars.iter().find(|v| v.name == out.name).unwrap();
        assert_eq!(v.value_reference, 2 + i as u32);
        let Kind::RealOutput { get, .. } = &v.kind else { panic!("{} is not a Real output", v.name) };
        assert_eq!(get(&fmu), fields[i], "{}", out.name);
    }
    assert!(fields.iter().all(|x| *x != 0.0), "{fields:?}");
    let limited = vars.iter().find(|v| v.value_reference == VR_VOLTAGE_LIMITED).unwrap();
    assert!(matches!(limited.kind, Kind::BooleanOutput { .. }) && limited.name == "voltage_limited");
    assert_eq!(vars.iter().find(|v| v.value_reference == VR_LOAD_TORQUE).unwrap().name, "load_torque");
    // Each parameter variable writes the field its name says.
    for (i, p) in REAL_PARAMETERS.iter().enumerate() {
        let v = vars.iter().find(|v| v.value_reference == VR_REAL_PARAMETERS + i as u32).unwrap();
        assert_eq!(v.name, p.name);
        let Kind::RealParameter { set, get, .. } = &v.kind else { panic!("{} is not a parameter", v.name) };
        let mut params = Drive::default_parameters(&());
        set(&mut params, 0.123);
        assert_eq!(params.real(p.name), Some(0.123));
        assert_eq!(get(&params), 0.123);
    }
}

#[test]
fn states_continue_bit_for_bit_and_bad_bytes_are_refused() {
    let p = Drive::default_parameters(&());
    let mut a = Drive::new(&(), &p).unwrap();
    let (held, ramp) = (Inputs { load_torque: 0.05 }, Inputs { load_torque: 1.0 });
    a.step(0.1, &held, &ramp).unwrap();
    let saved = a.state();
    assert_eq!(saved.len(), Drive::state_bytes(&()));
    a.step(0.1, &held, &ramp).unwrap();
    let mut b = Drive::new(&(), &p).unwrap();
    b.set_state(&saved).unwrap();
    b.step(0.1, &held, &ramp).unwrap();
    assert_eq!(a.outputs(), b.outputs());
    assert_eq!(a.state(), b.state());
    let e = b.set_state(&saved[1..]).unwrap_err();
    assert!(e.contains("not a drive state"), "{e}");
    let mut nan = saved.clone();
    nan[8 + 8..8 + 16].copy_from_slice(&f64::NAN.to_le_bytes());
    assert!(b.set_state(&nan).is_err());
}

#[test]
fn bad_parameters_and_steps_are_refused_by_name() {
    let p = rotorbed_drive::Parameters { resistance: 0.0, ..Default::default() };
    let e = Drive::new(&(), &p).err().unwrap();
    assert!(e.contains("motor.resistance"), "{e}");
    let mut d = Drive::new(&(), &Drive::default_parameters(&())).unwrap();
    let e = d.step(1e300, &Inputs { load_torque: 0.0 }, &Inputs { load_torque: 0.0 }).unwrap_err();
    assert!(matches!(e, StepFailure::Error(ref m) if m.contains("2^32")), "{e:?}");
}
