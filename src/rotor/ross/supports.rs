//! ROSS's bearings and point masses as rotorbed's bearings, pedestals and
//! discs.
//!
//! ROSS models a bearing's support mass as a `PointMass` at a node beyond
//! the shaft's, linked to the journal by the bearing (its `n_link`) and to
//! the ground by a bearing at the point mass's node. That is a rotorbed
//! `[[pedestal]]`: the mass m on the ground bearing's `kxx`, `kyy` and
//! `cxx`, `cyy`, carrying the journal's bearing, whose force
//! `−K (u_j − u_p) − C (u̇_j − u̇_p)` on the journal (and its opposite on the
//! pedestal) is ROSS's linked bearing `[[K, −K], [−K, K]]` on (journal,
//! point mass). A point mass at a shaft node is a disc of that mass without
//! inertia. What does not map (a support to the ground that is
//! cross-coupled or speed-dependent, a point mass without a support or a
//! bearing, links in a chain or between shaft nodes) is refused.

use super::{Disc, PointMass, RossTable, Support};
use crate::rotor::RotorFileError;

/// A point mass on a bearing to the ground: a rotorbed pedestal.
pub(super) struct Pedestal {
    /// The point mass's tag, as a name.
    pub name: String,
    /// The point mass's table and the ground bearing's, for the file's comments.
    pub table: String,
    pub ground: String,
    /// kg.
    pub mass: f64,
    /// The ground bearing's `kxx`, `kyy` (N/m) and `cxx`, `cyy` (N·s/m).
    pub stiffness: [f64; 2],
    pub damping: [f64; 2],
    /// Whether an axial `mz`, `kzz` or `czz` was left out.
    pub axial: bool,
}

/// The supports of a ROSS rotor in rotorbed's terms.
pub(super) struct Supports {
    /// The bearings on a shaft node; `n_link` is the index of the pedestal
    /// a bearing stands on.
    pub bearings: Vec<Support>,
    pub pedestals: Vec<Pedestal>,
    /// The point masses at shaft nodes, as discs.
    pub masses: Vec<Disc>,
}

/// Sorts ROSS's bearings and point masses of a shaft of `nodes` nodes
/// into bearings, pedestals and discs.
pub(super) fn resolve(
    nodes: usize,
    supports: Vec<(RossTable, Support)>,
    point_masses: Vec<(RossTable, PointMass)>,
) -> Result<Supports, RotorFileError> {
    let shaft = format!("the shaft's nodes are 0 to {}", nodes - 1);
    let mut masses = Vec::new();
    let mut beyond: Vec<(RossTable, PointMass)> = Vec::new();
    for (t, pm) in point_masses {
        if pm.n < nodes {
            masses.push(Disc { name: pm.name, n: pm.n, m: pm.m, id: 0.0, ip: 0.0 });
        } else if let Some((other, _)) = beyond.iter().find(|(_, o)| o.n == pm.n) {
            return Err(t.error(Some("n"), format!("is the node of {} too: one point mass a node", other.name)));
        } else {
            beyond.push((t, pm));
        }
    }
    let at = |n: usize| beyond.iter().position(|(_, pm)| pm.n == n);
    let mut ground: Vec<Option<Pedestal>> = beyond.iter().map(|_| None).collect();
    let mut linked: Vec<Option<String>> = vec![None; beyond.len()];
    let mut bearings = Vec::new();
    for (t, mut b) in supports {
        if let Some(p) = b.n_link {
            if b.n >= nodes {
                return Err(t.error(
                    Some("n_link"),
                    format!(
                        "links node {}, a point mass's, to node {p}: a chain of linked supports; a rotorbed pedestal \
                         stands on the ground",
                        b.n
                    ),
                ));
            }
            let j = at(p).ok_or_else(|| {
                let what =
                    if p < nodes { "a shaft node: a bearing between two shaft nodes" } else { "no point mass's" };
                t.error(
                    Some("n_link"),
                    format!(
                        "is node {p}, {what}; rotorbed links a bearing only to a point mass on a support (a pedestal)"
                    ),
                )
            })?;
            if let Some(other) = &linked[j] {
                return Err(t.error(
                    Some("n_link"),
                    format!("is node {p}, which {other} links to already: a rotorbed pedestal carries one bearing"),
                ));
            }
            linked[j] = Some(t.name.clone());
            b.n_link = Some(j);
            bearings.push(b);
        } else if b.n >= nodes {
            let j = at(b.n).ok_or_else(|| {
                t.error(Some("n"), format!("is node {}, no point mass's and no shaft node ({shaft})", b.n))
            })?;
            if let Some(other) = &ground[j] {
                return Err(t.error(
                    Some("n"),
                    format!(
                        "is node {}, which {} holds to the ground already: one support a pedestal",
                        b.n, other.ground
                    ),
                ));
            }
            ground[j] = Some(support_of(&t, &b, &beyond[j].1)?);
        } else {
            bearings.push(b);
        }
    }
    let mut pedestals = Vec::new();
    for (((t, pm), g), l) in beyond.iter().zip(ground).zip(&linked) {
        let g = g.ok_or_else(|| {
            t.error(
                Some("n"),
                format!("is node {}, which no bearing holds to the ground: a point mass must stand on one", pm.n),
            )
        })?;
        if l.is_none() {
            return Err(t.error(
                Some("n"),
                format!("is node {}, which no bearing links to (`n_link`): a point mass carries a bearing", pm.n),
            ));
        }
        pedestals.push(Pedestal { table: t.name.clone(), ..g });
    }
    Ok(Supports { bearings, pedestals, masses })
}

/// The pedestal of point mass `pm` on the ground bearing `b` (table `t`):
/// constant, uncoupled and stiff in x and y.
fn support_of(t: &RossTable, b: &Support, pm: &PointMass) -> Result<Pedestal, RotorFileError> {
    if b.speeds.is_some() {
        let field = if t.value("frequency").is_some() { "frequency" } else { "speed" };
        return Err(t.error(
            Some(field),
            "is a table: a point mass's support to the ground is a rotorbed pedestal's, of constant stiffness and damping",
        ));
    }
    for (field, v) in [("kxy", b.k[1][0]), ("kyx", b.k[2][0]), ("cxy", b.c[1][0]), ("cyx", b.c[2][0])] {
        if v != 0.0 {
            return Err(t.error(
                Some(field),
                format!(
                    "is {v:e}: a point mass's support to the ground is a rotorbed pedestal's, uncoupled in x and y"
                ),
            ));
        }
    }
    for (field, v) in [("kxx", b.k[0][0]), ("kyy", b.k[3][0])] {
        if v <= 0.0 {
            return Err(
                t.error(Some(field), format!("is {v:e}: a pedestal's support to the ground must be stiff (> 0)"))
            );
        }
    }
    Ok(Pedestal {
        name: pm.name.clone(),
        table: String::new(),
        ground: t.name.clone(),
        mass: pm.m,
        stiffness: [b.k[0][0], b.k[3][0]],
        damping: [b.c[0][0], b.c[3][0]],
        axial: pm.axial || b.axial,
    })
}
