//! Alarms: a monitor's relay logic on each probe's direct and 1X
//! amplitude, updated once a revolution when the window is full.
//!
//! Each probe has an **alert** and a **danger** relay. A relay goes on when
//! its value has been above the level for `delay` revolutions in a row,
//! and off when it has been below `level (1 − hysteresis)` for `delay`
//! revolutions in a row (a monitor's time delay and dead band: a value
//! that dithers about the level does not chatter the relay). Alert is on
//! when either its direct or its 1X relay is; danger likewise. A level of
//! 0 is off.
//!
//! The values: the **direct** is the larger of the probe's x and y
//! peak-to-peak, m; the **1X** is the larger of its x and y 1X amplitudes,
//! m, zero to peak.
//!
//! With [`DirectLevels::Iso`] the direct levels follow the speed: the
//! zone boundaries of ISO 7919-3:2009 (continued in ISO 20816-3) for the
//! relative shaft displacement of an industrial machine,
//! `S_(p-p) = 9000/√n` µm (B/C: alert) and `13200/√n` µm (C/D: danger)
//! at `n` r/min the window's mean speed, each at most the rotor's smallest
//! diametral clearance times the boundary's share of the C/D one
//! (`danger ≤ 2c`, `alert ≤ (9000/13200) 2c`): no journal can move more
//! than its clearance, so at low speed the standard's levels would never
//! be reached.

use super::Channels;

/// Alert and danger levels, m (0: off).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Levels {
    /// m.
    pub alert: f64,
    /// m.
    pub danger: f64,
}

/// The rule of the direct levels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DirectLevels {
    /// Fixed levels, m peak to peak.
    Fixed(Levels),
    /// ISO 7919-3's zone boundaries at the window's speed (module docs),
    /// capped by the smallest diametral clearance, m (∞: no film bearing).
    Iso {
        /// `2c`, m.
        diametral_clearance: f64,
    },
}

impl DirectLevels {
    /// The levels at `speed` (rad/s).
    pub fn at(&self, speed: f64) -> Levels {
        match *self {
            Self::Fixed(levels) => levels,
            Self::Iso { diametral_clearance } => {
                let rpm = libm::fabs(speed) * 60.0 / core::f64::consts::TAU;
                let boundary = |k: f64| {
                    let iso = if rpm > 0.0 { k * 1e-6 / libm::sqrt(rpm) } else { f64::INFINITY };
                    iso.min(diametral_clearance * k / ISO_DANGER)
                };
                Levels { alert: boundary(ISO_ALERT), danger: boundary(ISO_DANGER) }
            }
        }
    }
}

/// ISO 7919-3's B/C boundary constant, µm·(r/min)^½.
pub const ISO_ALERT: f64 = 9000.0;
/// ISO 7919-3's C/D boundary constant, µm·(r/min)^½.
pub const ISO_DANGER: f64 = 13200.0;

/// What the alarms compare and how.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AlarmSettings {
    /// On the direct peak-to-peak.
    pub direct: DirectLevels,
    /// On the 1X amplitude (zero to peak), m.
    pub once: Levels,
    /// Revolutions a level must stay crossed before a relay changes (≥ 1).
    pub delay: u16,
    /// The dead band below a level a relay goes off at, as a fraction of
    /// the level, `[0, 1)`.
    pub hysteresis: f64,
}

impl Default for AlarmSettings {
    /// Every level off, a delay of 3 revolutions, 5 % dead band.
    fn default() -> Self {
        Self { direct: DirectLevels::Fixed(Levels::default()), once: Levels::default(), delay: 3, hysteresis: 0.05 }
    }
}

impl AlarmSettings {
    /// The direct levels of ISO 7919-3 ([`DirectLevels::Iso`]) capped by
    /// the smallest diametral clearance of `channels`' film journals (none:
    /// uncapped), the 1X levels off, the default delay and dead band.
    pub fn iso(channels: &Channels) -> Self {
        let radial = channels.clearances.iter().copied().fold(f64::INFINITY, f64::min);
        Self { direct: DirectLevels::Iso { diametral_clearance: 2.0 * radial }, ..Self::default() }
    }

    /// Refuses levels that are negative or not finite, a danger below its
    /// alert, a delay of 0 and a dead band outside `[0, 1)`.
    pub fn validate(&self) -> Result<(), &'static str> {
        let check = |l: &Levels| {
            if !(l.alert.is_finite() && l.alert >= 0.0 && l.danger.is_finite() && l.danger >= 0.0) {
                Err("a level is negative or not finite")
            } else if l.alert > 0.0 && l.danger > 0.0 && l.danger < l.alert {
                Err("a danger level is below its alert level")
            } else {
                Ok(())
            }
        };
        match self.direct {
            DirectLevels::Fixed(l) => check(&l)?,
            DirectLevels::Iso { diametral_clearance: c } if c.is_nan() || c <= 0.0 => {
                return Err("the ISO levels' clearance is not positive")
            }
            DirectLevels::Iso { .. } => {}
        }
        check(&self.once)?;
        if self.delay == 0 {
            return Err("the delay is 0 revolutions (at least 1)");
        }
        if !(0.0..1.0).contains(&self.hysteresis) {
            return Err("the dead band is not in [0, 1)");
        }
        Ok(())
    }
}

/// One relay: on or off, and the revolutions its level has stayed
/// crossed the other way.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Relay {
    pub(super) on: bool,
    pub(super) count: u16,
}

impl Relay {
    /// Whether it is on.
    pub fn on(&self) -> bool {
        self.on
    }

    /// One revolution's update with `value` against `level` (0: off).
    fn update(&mut self, value: f64, level: f64, s: &AlarmSettings) {
        if level <= 0.0 {
            *self = Self::default();
            return;
        }
        let crossed = if self.on { value < level * (1.0 - s.hysteresis) } else { value > level };
        if crossed {
            self.count += 1;
            if self.count >= s.delay {
                *self = Self { on: !self.on, count: 0 };
            }
        } else {
            self.count = 0;
        }
    }
}

/// A probe's relays: alert and danger, each on the direct and on 1X.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ProbeAlarms {
    /// `[direct, 1X]`.
    pub alert: [Relay; 2],
    /// `[direct, 1X]`.
    pub danger: [Relay; 2],
}

impl ProbeAlarms {
    /// Whether the alert is on (its direct or 1X relay).
    pub fn alert(&self) -> bool {
        self.alert.iter().any(Relay::on)
    }

    /// Whether the danger is on.
    pub fn danger(&self) -> bool {
        self.danger.iter().any(Relay::on)
    }
}

/// Every probe's relays.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Alarms<const C: usize> {
    /// Each probe's (the first of the monitor's probes).
    pub probes: [ProbeAlarms; C],
}

impl<const C: usize> Default for Alarms<C> {
    fn default() -> Self {
        Self { probes: [ProbeAlarms::default(); C] }
    }
}

impl<const C: usize> Alarms<C> {
    /// One revolution's update at the window's mean `speed` (rad/s) from
    /// each probe's `(direct, 1X)` (module docs).
    pub(super) fn update(&mut self, s: &AlarmSettings, speed: f64, values: impl Iterator<Item = (f64, f64)>) {
        let direct = s.direct.at(speed);
        for (relays, (d, once)) in self.probes.iter_mut().zip(values) {
            relays.alert[0].update(d, direct.alert, s);
            relays.alert[1].update(once, s.once.alert, s);
            relays.danger[0].update(d, direct.danger, s);
            relays.danger[1].update(once, s.once.danger, s);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_relay_waits_its_delay_and_its_dead_band() {
        let s = AlarmSettings { delay: 3, hysteresis: 0.1, ..Default::default() };
        let mut r = Relay::default();
        let level = 1.0;
        // Over twice, under once: the count starts again.
        for (value, on) in [(1.2, false), (1.2, false), (0.9, false), (1.2, false), (1.2, false), (1.2, true)] {
            r.update(value, level, &s);
            assert_eq!(r.on(), on, "{value}");
        }
        // Below the level but inside the dead band (0.9 ≤ v): stays on.
        for _ in 0..5 {
            r.update(0.95, level, &s);
            assert!(r.on());
        }
        // Below the dead band for three revolutions: off at the third.
        for (value, on) in [(0.85, true), (0.85, true), (0.85, false)] {
            r.update(value, level, &s);
            assert_eq!(r.on(), on, "{value}");
        }
        // Level 0: off whatever the value.
        for _ in 0..4 {
            r.update(1e9, 0.0, &s);
        }
        assert!(!r.on());
    }

    #[test]
    fn the_iso_levels_are_the_zone_boundaries_within_the_clearance() {
        let rpm_to_rad = core::f64::consts::TAU / 60.0;
        let levels = DirectLevels::Iso { diametral_clearance: 1.0 };
        // At 3600 r/min: 9000/60 = 150 µm and 13200/60 = 220 µm.
        let l = levels.at(3600.0 * rpm_to_rad);
        assert!((l.alert - 150e-6).abs() < 1e-12 && (l.danger - 220e-6).abs() < 1e-12, "{l:?}");
        // A clearance of 0.2 mm caps the danger at 0.2 mm, the alert at
        // its share.
        let l = DirectLevels::Iso { diametral_clearance: 0.2e-3 }.at(3600.0 * rpm_to_rad);
        assert!((l.danger - 0.2e-3).abs() < 1e-15 && (l.alert - 0.2e-3 * 9000.0 / 13200.0).abs() < 1e-15, "{l:?}");
        // At rest: the caps.
        let l = DirectLevels::Iso { diametral_clearance: 0.2e-3 }.at(0.0);
        assert!(l.danger == 0.2e-3 && l.alert.is_finite());
        assert!(AlarmSettings { delay: 0, ..Default::default() }.validate().is_err());
        let bad = Levels { alert: 2.0, danger: 1.0 };
        assert!(AlarmSettings { once: bad, ..Default::default() }.validate().is_err());
    }
}
