//! The force laws that the parameters describe.

use heapless::Vec;

use super::RotorModel;
use crate::forces::looseness::Looseness;
use crate::forces::oil_film::ShortBearing;
use crate::forces::rub::Rub;
use crate::geometry::DISC_RADIUS;
use crate::layout::{Bearing, BearingLaw, CasingCentre, Layout, Pedestal, Probe, RubSite, Unbalance};
use crate::params::{BearingParameters, LoosenessParameters, Parameters, RubParameters};
use crate::reduced::{LEFT_JOURNAL, PEDESTAL, RIGHT_JOURNAL};

impl From<&BearingParameters> for ShortBearing {
    fn from(b: &BearingParameters) -> Self {
        Self {
            length: b.length,
            diameter: b.diameter,
            clearance: b.clearance,
            viscosity: b.viscosity,
            wall_stiffness: b.wall_stiffness,
        }
    }
}

/// The pedestal's vertical support: the looseness law with the loose bolt,
/// or, with looseness off, the foundation stiffness `k_f3` alone (the law
/// with `k_f2 = k_f3`, which is linear).
impl From<&LoosenessParameters> for Looseness {
    fn from(l: &LoosenessParameters) -> Self {
        let bolt_stiffness = if l.enabled { l.bolt_stiffness } else { l.foundation_stiffness };
        Self { foundation_stiffness: l.foundation_stiffness, bolt_stiffness, gap: l.gap }
    }
}

/// The rub of disc 2 (radius from [`crate::geometry`]) on the casing.
impl From<&RubParameters> for Rub {
    fn from(r: &RubParameters) -> Self {
        Self { clearance: r.clearance, stiffness: r.stiffness, friction: r.friction, disc_radius: DISC_RADIUS }
    }
}

impl Layout {
    /// The paper rotor's layout with the values of `p`, on the shaft
    /// `rotor` (the core's reduction or the full-order model, whose disc
    /// coordinates differ): both journals' films, the right one on the
    /// pedestal with its looseness, the rub at node 19 (disc 2's radius),
    /// half of each disc's unbalance on each of its two nodes, and the
    /// probes of [`crate::Outputs`] (discs 1 and 2, both journals, the
    /// pedestal).
    #[cold] // once per build; out of line, its temporaries out of callers' frames
    #[inline(never)]
    pub fn paper<const H: usize>(p: &Parameters, rotor: &RotorModel<H>) -> Self {
        let film = BearingLaw::Film(ShortBearing::from(&p.bearing));
        let l = &p.looseness;
        let pedestal = Pedestal {
            mass: p.pedestal.mass,
            damping: [p.pedestal.damping; 2],
            stiffness_x: l.foundation_stiffness,
            support: Looseness {
                foundation_stiffness: l.foundation_stiffness,
                bolt_stiffness: l.bolt_stiffness,
                gap: l.gap,
            },
            loose: l.enabled,
        };
        let centre = if p.rub.casing_auto {
            CasingCentre::Auto(p.rub.casing_reference_speed)
        } else {
            CasingCentre::Fixed(p.rub.casing_centre)
        };
        let [a, b] = rotor.disc1;
        let [c, d] = rotor.disc2;
        let byte = |i: usize| i as u8;
        let probe = |coordinates: &[usize]| Probe { coordinates: coordinates.iter().map(|&i| byte(i)).collect() };
        Self {
            nonlinear_pairs: 3,
            bearings: Vec::from_slice(&[
                Bearing { journal: 0, pedestal: None, law: film },
                Bearing { journal: 1, pedestal: Some(0), law: film },
            ])
            .expect("two bearings"),
            coefficients: Vec::new(),
            pedestals: Vec::from_slice(&[pedestal]).expect("one pedestal"),
            rubs: Vec::from_slice(&[RubSite { pair: 2, rub: Rub::from(&p.rub), enabled: p.rub.enabled, centre }])
                .expect("one rub"),
            rub_tolerance: p.rub.tolerance,
            unbalances: Vec::from_slice(&[Unbalance {
                magnitude: 0.5 * p.unbalance,
                phase: [1.0, 0.0],
                coordinates: [a, b, c, d].iter().map(|&i| byte(i)).collect(),
            }])
            .expect("one group"),
            probes: [
                probe(&rotor.disc1),
                probe(&rotor.disc2),
                probe(&[LEFT_JOURNAL]),
                probe(&[RIGHT_JOURNAL]),
                probe(&[PEDESTAL]),
            ]
            .into_iter()
            .collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::Parameters;

    /// Every law takes the parameter of its own name (distinct values, so a
    /// swapped field shows), and looseness off is the foundation alone.
    #[test]
    fn each_law_takes_its_own_parameters() {
        let mut p = Parameters::default();
        p.bearing =
            BearingParameters { length: 1.0, diameter: 2.0, clearance: 3.0, viscosity: 4.0, wall_stiffness: 5.0 };
        let b = ShortBearing::from(&p.bearing);
        assert_eq!([b.length, b.diameter, b.clearance, b.viscosity, b.wall_stiffness], [1.0, 2.0, 3.0, 4.0, 5.0]);
        p.rub.clearance = 6.0;
        p.rub.stiffness = 7.0;
        p.rub.friction = 8.0;
        let r = Rub::from(&p.rub);
        assert_eq!([r.clearance, r.stiffness, r.friction, r.disc_radius], [6.0, 7.0, 8.0, DISC_RADIUS]);
        p.looseness = LoosenessParameters { enabled: true, foundation_stiffness: 9.0, bolt_stiffness: 10.0, gap: 11.0 };
        let l = Looseness::from(&p.looseness);
        assert_eq!([l.foundation_stiffness, l.bolt_stiffness, l.gap], [9.0, 10.0, 11.0]);
        let sound = Looseness::from(&LoosenessParameters { enabled: false, ..p.looseness });
        for y in [-5.0, 3.0, 20.0] {
            assert_eq!(sound.force(y), (-9.0 * y, -9.0), "looseness off at y = {y}");
        }
    }
}
