//! The monitor's outputs and parameters for a rotor model: what a
//! machinery monitor reports for each probe (the core's
//! `rotorbed_core::monitor`, which defines every indicator), as FMI
//! variables named from the rotor's probes, bearings, rubs and pedestals.
//!
//! Outputs, for each probe `P` and each direction `d` it reads (`x`, `y`):
//! `P.d.gap`, `P.d.direct`, and `P.d.ORDER.amplitude` / `.phase` for the
//! orders `half_x`, `one_x`, `two_x`, `three_x` (m zero to peak; rad, the
//! lag from the keyphasor); for a probe that reads both, `P.smax`,
//! `P.one_x.forward` and `P.one_x.backward`; `P.alert` and `P.danger`.
//! For each film bearing `B`: `B.eccentricity`, `B.attitude`. For each rub
//! `R`: `R.contact_fraction`, `R.impacts`. For each pedestal `Q`:
//! `Q.lift_fraction`. And `monitor.speed`, `monitor.revolutions`,
//! `monitor.ready`. Every output holds its value of the last whole window
//! (0 before the first revolution).

use rotorbed_core::layout::MAX_PROBES;
use rotorbed_core::monitor::{AlarmSettings, Alarms, Channels, DirectLevels, Indicators, Levels, Monitor};

use crate::model::{Kind, Model, Variable};

/// The largest window, revolutions.
pub const WINDOW_CAPACITY: usize = 64;

/// A rotor model's monitor.
pub type RotorMonitor = Monitor<MAX_PROBES, WINDOW_CAPACITY>;

/// The monitor's parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MonitorParameters {
    /// Revolutions of the window (even, 2 to [`WINDOW_CAPACITY`]).
    pub window: f64,
    /// Revolutions a level must stay crossed before a relay changes.
    pub delay: f64,
    /// The relays' dead band, a fraction of the level.
    pub hysteresis: f64,
    /// Whether the direct levels are ISO 7919-3's at the window's speed
    /// (capped by the smallest diametral clearance of a film bearing).
    pub direct_iso: bool,
    /// Fixed direct levels, m peak to peak (when not ISO's; 0: off).
    pub direct: Levels,
    /// 1X levels, m zero to peak (0: off).
    pub once: Levels,
}

impl Default for MonitorParameters {
    /// An 8-revolution window, ISO's direct levels, 1X levels off, a delay
    /// of 3 revolutions and a 5 % dead band.
    fn default() -> Self {
        Self {
            window: 8.0,
            delay: 3.0,
            hysteresis: 0.05,
            direct_iso: true,
            direct: Levels::default(),
            once: Levels::default(),
        }
    }
}

impl MonitorParameters {
    /// The window and the alarm settings; the error names the parameter
    /// that is wrong and why. `diametral_clearance`: the smallest `2c` of
    /// the rotor's film bearings, m (∞ with none).
    pub fn settings(&self, diametral_clearance: f64) -> Result<(usize, AlarmSettings), String> {
        let whole = |name: &str, v: f64, lo: f64, hi: f64, what: &str| {
            if v.fract() == 0.0 && (lo..=hi).contains(&v) {
                Ok(v as usize)
            } else {
                Err(format!("parameter `{name}` = {v}: must be {what}"))
            }
        };
        let window = whole(
            "monitor.window",
            self.window,
            2.0,
            WINDOW_CAPACITY as f64,
            &format!("an even whole number of revolutions from 2 to {WINDOW_CAPACITY}"),
        )?;
        if window % 2 != 0 {
            return Err(format!(
                "parameter `monitor.window` = {}: must be even (½X has a period of two revolutions)",
                self.window
            ));
        }
        let delay = whole("alarm.delay", self.delay, 1.0, 1000.0, "a whole number of revolutions from 1 to 1000")?;
        if !(0.0..1.0).contains(&self.hysteresis) {
            return Err(format!("parameter `alarm.hysteresis` = {}: must be at least 0 and below 1", self.hysteresis));
        }
        for (name, levels) in [("alarm.direct", self.direct), ("alarm.one_x", self.once)] {
            for (field, v) in [("alert", levels.alert), ("danger", levels.danger)] {
                if !(v.is_finite() && v >= 0.0) {
                    return Err(format!("parameter `{name}.{field}` = {v}: must be a level of 0 (off) or more, m"));
                }
            }
            if levels.alert > 0.0 && levels.danger > 0.0 && levels.danger < levels.alert {
                return Err(format!(
                    "parameter `{name}.danger` = {}: must not be below `{name}.alert` = {}",
                    levels.danger, levels.alert
                ));
            }
        }
        let direct =
            if self.direct_iso { DirectLevels::Iso { diametral_clearance } } else { DirectLevels::Fixed(self.direct) };
        let settings = AlarmSettings { direct, once: self.once, delay: delay as u16, hysteresis: self.hysteresis };
        settings.validate().map_err(|e| format!("monitor: {e}"))?;
        Ok((window, settings))
    }
}

/// What the outputs read: the monitor's indicators and alarms after the
/// last step.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MonitorReadings {
    /// The window's indicators.
    pub indicators: Indicators<MAX_PROBES>,
    /// The relays.
    pub alarms: Alarms<MAX_PROBES>,
    /// Revolutions completed.
    pub revolutions: u32,
    /// Whether the window is full.
    pub ready: bool,
}

impl MonitorReadings {
    /// What `monitor` reports now.
    pub fn of(monitor: &RotorMonitor) -> Self {
        Self {
            indicators: monitor.indicators(),
            alarms: *monitor.alarms(),
            revolutions: monitor.revolutions(),
            ready: monitor.ready(),
        }
    }
}

/// Size of a monitor's byte form, bytes (the same for every rotor).
pub fn state_bytes() -> usize {
    RotorMonitor::new(Channels::default(), 2, AlarmSettings::default(), 0.0).map_or(0, |m| m.byte_len())
}

/// The names the outputs are made from: each probe's name and the
/// directions it reads, each film bearing's, rub's and pedestal's name
/// (a pedestal with an empty name has no outputs).
pub struct Names {
    /// Probes.
    pub probes: Vec<(String, [bool; 2])>,
    /// Film bearings, in the monitor's order.
    pub journals: Vec<String>,
    /// Rubs.
    pub rubs: Vec<String>,
    /// Pedestals.
    pub pedestals: Vec<String>,
}

fn leak(s: String) -> &'static str {
    Box::leak(s.into_boxed_str())
}

/// The monitor's output variables of a model whose readings `read` gives,
/// value references from `next`.
pub fn outputs<M: Model>(
    names: &Names,
    next: &mut impl FnMut() -> u32,
    read: fn(&M) -> &MonitorReadings,
) -> Vec<Variable<M>> {
    let mut v = Vec::new();
    let mut real = |v: &mut Vec<Variable<M>>,
                    name: String,
                    unit: &'static str,
                    description: String,
                    get: Box<dyn Fn(&M) -> f64 + Send + Sync>| {
        v.push(Variable {
            name: leak(name),
            value_reference: next(),
            description: leak(description),
            kind: Kind::RealOutput { unit, get },
        })
    };
    const ORDERS: [(&str, &str); 4] = [("half_x", "½X"), ("one_x", "1X"), ("two_x", "2X"), ("three_x", "3X")];
    for (i, (probe, reads)) in names.probes.iter().enumerate() {
        for (k, d) in ["x", "y"].into_iter().enumerate().filter(|&(k, _)| reads[k]) {
            let axis = move |m: &M| read(m).indicators.probes[i].axes[k];
            real(
                &mut v,
                format!("{probe}.{d}.gap"),
                "m",
                format!("Probe {probe}, {d}: mean position over the window"),
                Box::new(move |m: &M| axis(m).gap),
            );
            real(
                &mut v,
                format!("{probe}.{d}.direct"),
                "m",
                format!("Probe {probe}, {d}: peak-to-peak over the window"),
                Box::new(move |m: &M| axis(m).direct),
            );
            for (o, (order, label)) in ORDERS.into_iter().enumerate() {
                real(
                    &mut v,
                    format!("{probe}.{d}.{order}.amplitude"),
                    "m",
                    format!("Probe {probe}, {d}: {label} amplitude, zero to peak"),
                    Box::new(move |m: &M| axis(m).orders[o].amplitude),
                );
                real(
                    &mut v,
                    format!("{probe}.{d}.{order}.phase"),
                    "rad",
                    format!("Probe {probe}, {d}: {label} phase lag from the keyphasor, [0, 2 pi)"),
                    Box::new(move |m: &M| axis(m).orders[o].phase),
                );
            }
        }
        if reads[0] && reads[1] {
            let p = move |m: &M| read(m).indicators.probes[i];
            real(
                &mut v,
                format!("{probe}.smax"),
                "m",
                format!("Probe {probe}: Smax, the largest distance from the mean position (ISO 7919-1)"),
                Box::new(move |m: &M| p(m).smax),
            );
            real(
                &mut v,
                format!("{probe}.one_x.forward"),
                "m",
                format!("Probe {probe}: radius of the 1X orbit's forward circle"),
                Box::new(move |m: &M| p(m).forward),
            );
            real(
                &mut v,
                format!("{probe}.one_x.backward"),
                "m",
                format!("Probe {probe}: radius of the 1X orbit's backward circle"),
                Box::new(move |m: &M| p(m).backward),
            );
        }
    }
    for (j, bearing) in names.journals.iter().enumerate() {
        let journal = move |m: &M| read(m).indicators.journals[j];
        real(
            &mut v,
            format!("{bearing}.eccentricity"),
            "1",
            format!("Bearing {bearing}: mean eccentricity ratio over the window"),
            Box::new(move |m: &M| journal(m).eccentricity),
        );
        real(
            &mut v,
            format!("{bearing}.attitude"),
            "rad",
            format!("Bearing {bearing}: attitude angle from the load line (-y), positive with the rotation"),
            Box::new(move |m: &M| journal(m).attitude),
        );
    }
    for (r, rub) in names.rubs.iter().enumerate() {
        real(
            &mut v,
            format!("{rub}.contact_fraction"),
            "1",
            format!("Rub {rub}: fraction of the window's time in contact"),
            Box::new(move |m: &M| read(m).indicators.contact[r]),
        );
        real(
            &mut v,
            format!("{rub}.impacts"),
            "1",
            format!("Rub {rub}: contacts begun in the window"),
            Box::new(move |m: &M| read(m).indicators.impacts[r] as f64),
        );
    }
    for (q, pedestal) in names.pedestals.iter().enumerate().filter(|(_, n)| !n.is_empty()) {
        real(
            &mut v,
            format!("{pedestal}.lift_fraction"),
            "1",
            format!("Pedestal {pedestal}: fraction of the window's time lifted from its seat"),
            Box::new(move |m: &M| read(m).indicators.lift[q]),
        );
    }
    real(
        &mut v,
        "monitor.speed".into(),
        "rad/s",
        "Mean speed over the window".into(),
        Box::new(move |m: &M| read(m).indicators.speed),
    );
    real(
        &mut v,
        "monitor.revolutions".into(),
        "1",
        "Whole revolutions completed since the start".into(),
        Box::new(move |m: &M| read(m).revolutions as f64),
    );
    let mut boolean =
        |v: &mut Vec<Variable<M>>, name: String, description: String, get: Box<dyn Fn(&M) -> bool + Send + Sync>| {
            v.push(Variable {
                name: leak(name),
                value_reference: next(),
                description: leak(description),
                kind: Kind::BooleanOutput { get },
            })
        };
    for (i, (probe, _)) in names.probes.iter().enumerate() {
        boolean(
            &mut v,
            format!("{probe}.alert"),
            format!("Probe {probe}: alert (direct or 1X above its alert level, with the delay)"),
            Box::new(move |m: &M| read(m).alarms.probes[i].alert()),
        );
        boolean(
            &mut v,
            format!("{probe}.danger"),
            format!("Probe {probe}: danger (direct or 1X above its danger level, with the delay)"),
            Box::new(move |m: &M| read(m).alarms.probes[i].danger()),
        );
    }
    boolean(
        &mut v,
        "monitor.ready".into(),
        "The window holds its whole number of revolutions".into(),
        Box::new(move |m: &M| read(m).ready),
    );
    v
}

/// The monitor's parameter variables of a model whose parameters hold
/// them where `of` says.
pub fn parameters<M: Model>(
    next: &mut impl FnMut() -> u32,
    of: fn(&M::Parameters) -> &MonitorParameters,
    of_mut: fn(&mut M::Parameters) -> &mut MonitorParameters,
) -> Vec<Variable<M>> {
    type Field =
        (&'static str, &'static str, &'static str, fn(&MonitorParameters) -> f64, fn(&mut MonitorParameters, f64));
    let reals: [Field; 7] = [
        (
            "monitor.window",
            "1",
            "Revolutions of the monitor's window (even, 2 to 64)",
            |p| p.window,
            |p, v| p.window = v,
        ),
        (
            "alarm.delay",
            "1",
            "Revolutions a level must stay crossed before an alarm changes",
            |p| p.delay,
            |p, v| p.delay = v,
        ),
        (
            "alarm.hysteresis",
            "1",
            "Dead band below a level an alarm clears at, a fraction of the level",
            |p| p.hysteresis,
            |p, v| p.hysteresis = v,
        ),
        (
            "alarm.direct.alert",
            "m",
            "Alert level of the direct peak-to-peak when alarm.direct.iso is off (0: off)",
            |p| p.direct.alert,
            |p, v| p.direct.alert = v,
        ),
        (
            "alarm.direct.danger",
            "m",
            "Danger level of the direct peak-to-peak when alarm.direct.iso is off (0: off)",
            |p| p.direct.danger,
            |p, v| p.direct.danger = v,
        ),
        (
            "alarm.one_x.alert",
            "m",
            "Alert level of the 1X amplitude, zero to peak (0: off)",
            |p| p.once.alert,
            |p, v| p.once.alert = v,
        ),
        (
            "alarm.one_x.danger",
            "m",
            "Danger level of the 1X amplitude, zero to peak (0: off)",
            |p| p.once.danger,
            |p, v| p.once.danger = v,
        ),
    ];
    let mut v: Vec<Variable<M>> = reals
        .into_iter()
        .map(|(name, unit, description, get, set)| Variable {
            name,
            value_reference: next(),
            description,
            kind: Kind::RealParameter {
                unit,
                get: Box::new(move |q: &M::Parameters| get(of(q))),
                set: Box::new(move |q: &mut M::Parameters, x| set(of_mut(q), x)),
            },
        })
        .collect();
    v.push(Variable {
        name: "alarm.direct.iso",
        value_reference: next(),
        description:
            "Direct levels from ISO 7919-3's zone boundaries B/C and C/D at the window's speed, capped by the \
                      smallest diametral clearance",
        kind: Kind::BooleanParameter {
            get: Box::new(move |q: &M::Parameters| of(q).direct_iso),
            set: Box::new(move |q: &mut M::Parameters, x| of_mut(q).direct_iso = x),
        },
    });
    v
}
