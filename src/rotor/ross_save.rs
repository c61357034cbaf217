//! A rotor written as ROSS saves one (`Rotor.save`, ross-rotordynamics
//! 3.x TOML), for ROSS's `Rotor.load`: shaft elements with their
//! materials, disks, and every bearing as ROSS's linear `BearingElement`
//! against speed, a film's coefficients linearised about the static
//! equilibrium at each speed of the table (`rotorbed export-ross`). The
//! reverse of [`super::ross`].
//!
//! A pedestal is written as ROSS models one: a `PointMass` at a node
//! beyond the shaft's (the shaft's last node + 1 + its index), the bearing
//! it carries linked to it (`n_link`), and a `BearingElement` from it to
//! the ground with the pedestal's stiffness and damping in x and y (in y
//! the linear support k_f3: a loose bolt is left out) — what
//! [`super::ross`] reads back as the pedestal.
//!
//! What ROSS's linear rotor has no place for is not written, and the file
//! says so in its head: rubs, looseness, unbalances, probes.

use std::fmt::Write;

use super::ross::{num, quote};
use super::{Coefficients, Rotor};

/// An array as ROSS writes one (`[ a, b,]`).
fn list(v: impl IntoIterator<Item = f64>) -> String {
    format!("[ {},]", v.into_iter().map(num).collect::<Vec<_>>().join(", "))
}

/// The ROSS file of `rotor`: `alpha_beta` its shaft's Rayleigh
/// coefficients (1/s, s), `tables[b]` bearing `b`'s coefficients at the
/// speeds of the table (rad/s, ascending, the same for every bearing).
pub fn ross_file(rotor: &Rotor, alpha_beta: [f64; 2], tables: &[Vec<Coefficients>]) -> Result<String, String> {
    // ROSS damps with one global pair or, when it is zero, with each shaft
    // element's own (its discs undamped): a rotor whose elements have their
    // own damping is written with the global pair folded into every
    // element's, exact when the global α is 0 or there is no disc.
    let (global, folded) = if rotor.has_element_damping() {
        if alpha_beta[0] != 0.0 && !rotor.discs.is_empty() {
            return Err(format!(
                "the rotor's shaft elements have damping of their own and its [damping] an alpha of {:e} 1/s, which \
                 damps the discs too: ROSS takes either one global pair or the elements' own (which leave the discs \
                 undamped), so give the damping as the elements' own pairs or as [damping] alone",
                alpha_beta[0]
            ));
        }
        ([0.0; 2], alpha_beta)
    } else {
        (alpha_beta, [0.0; 2])
    };
    let mut out = String::new();
    let w = &mut out;
    let _ = writeln!(w, "# Written by rotorbed export-ross from rotor \"{}\" ({}).", rotor.name, rotor.description);
    let _ = writeln!(w, "# ROSS's linear rotor: every bearing as linear coefficients against speed (a film's");
    let _ = writeln!(w, "# linearised about the static equilibrium at each speed); not written: rubs, looseness,");
    let _ = writeln!(w, "# unbalances and probes.\n");
    let _ = writeln!(w, "ross_version = \"3.1.0\"\n");
    let _ = writeln!(w, "[parameters]\ndefault_damping_ratio = 0.0");
    let _ = writeln!(w, "alpha = {}\nbeta = {}", num(global[0]), num(global[1]));
    let tag = |i: usize, e: &super::Element| e.tag.clone().unwrap_or_else(|| format!("Shaft Element {i}"));
    // Every layer of a section an element of its own at the section's n
    // (ROSS adds them), with its material.
    let sections = || {
        rotor.elements.iter().enumerate().flat_map(move |(i, e)| {
            let first = (tag(i, e), e.outer, e.inner, e.material, e.damping);
            let layers =
                e.layers.iter().enumerate().map(move |(k, l)| {
                    (format!("{} layer {}", tag(i, e), k + 2), l.outer, l.inner, l.material, l.damping)
                });
            std::iter::once(first).chain(layers).map(move |s| (i, e.length, s))
        })
    };
    for (i, length, (tag, outer, inner, _, [alpha, beta])) in sections() {
        let _ = writeln!(w, "\n[\"ShaftElement_{tag}\"]");
        let _ = writeln!(w, "L = {}", num(length));
        let _ = writeln!(w, "idl = {}\nodl = {}", num(inner[0]), num(outer[0]));
        let _ = writeln!(w, "idr = {}\nodr = {}", num(inner[1]), num(outer[1]));
        let _ = writeln!(w, "n = {i}\naxial_force = 0\ntorque = 0");
        let _ = writeln!(w, "shear_effects = true\nrotary_inertia = true\ngyroscopic = true");
        let _ = writeln!(w, "shear_method_calc = \"cowper\"\ntag = {}", quote(&tag));
        let _ = writeln!(w, "alpha = {}\nbeta = {}", num(alpha + folded[0]), num(beta + folded[1]));
    }
    for d in &rotor.discs {
        let e = &d.element;
        let _ = writeln!(w, "\n[\"DiskElement_{}\"]", d.name);
        let _ = writeln!(w, "Id = {}\nIp = {}\nm = {}", num(e.diametral_inertia), num(e.polar_inertia), num(e.mass));
        let _ = writeln!(w, "n = {}\nscale_factor = 1.0\ntag = {}", d.node, quote(&d.name));
    }
    for (b, table) in rotor.bearings.iter().zip(tables) {
        let _ = writeln!(w, "\n[\"BearingElement_{}\"]", b.name);
        for (name, i, j, stiffness) in [
            ("kxx", 0, 0, true),
            ("kxy", 0, 1, true),
            ("kyx", 1, 0, true),
            ("kyy", 1, 1, true),
            ("cxx", 0, 0, false),
            ("cxy", 0, 1, false),
            ("cyx", 1, 0, false),
            ("cyy", 1, 1, false),
        ] {
            let value = |c: &Coefficients| if stiffness { c.stiffness[i][j] } else { c.damping[i][j] };
            let _ = writeln!(w, "{name} = {}", list(table.iter().map(value)));
        }
        let zeros = list(table.iter().map(|_| 0.0));
        for name in ["kzz", "czz", "mxx", "mxy", "myx", "myy", "mzz"] {
            let _ = writeln!(w, "{name} = {zeros}");
        }
        if table.len() > 1 {
            let _ = writeln!(w, "frequency = {}", list(table.iter().map(|c| c.speed)));
        }
        let _ = writeln!(w, "interpolation = \"linear\"\nn = {}\nscale_factor = 1\ntag = {}", b.node, quote(&b.name));
        if let Some(p) = b.pedestal {
            let _ = writeln!(w, "n_link = {}", rotor.n_nodes() + p);
        }
    }
    for (p, ped) in rotor.pedestals.iter().enumerate() {
        let n = rotor.n_nodes() + p;
        let _ = writeln!(w, "\n[\"PointMass_{}\"]", ped.name);
        let m = num(ped.mass);
        let _ = writeln!(w, "n = {n}\nm = {m}\nmx = {m}\nmy = {m}\nmz = {m}\ntag = {}", quote(&ped.name));
        let support = format!("{}_support", ped.name);
        let _ = writeln!(w, "\n[\"BearingElement_{support}\"]");
        let [kx, ky] = ped.stiffness.map(|k| list([k]));
        let [cx, cy] = ped.damping.map(|c| list([c]));
        let _ = writeln!(w, "kxx = {kx}\nkyy = {ky}\ncxx = {cx}\ncyy = {cy}");
        let _ = writeln!(w, "n = {n}\nscale_factor = 1\ntag = {}", quote(&support));
    }
    for (_, _, (tag, _, _, material, _)) in sections() {
        let m = &rotor.materials[material];
        let g = m.material.youngs_modulus / (2.0 * (1.0 + m.material.poisson_ratio));
        let _ = writeln!(w, "\n[\"ShaftElement_{tag}\".material]");
        let _ = writeln!(w, "name = {}\nrho = {}", quote(&m.name), num(m.material.density));
        let _ = writeln!(w, "E = {}\nG_s = {}", num(m.material.youngs_modulus), num(g));
    }
    Ok(out)
}
