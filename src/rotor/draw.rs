//! The rotor drawn as rotordynamics tools draw it: the shaft's profile in
//! section along its axis (to scale; the radii magnified only when the
//! rotor is too slender to read, and then the title says by how much),
//! rigid discs, bearings (films and linear ones) with their pedestals and
//! looseness, casings with their clearance, probes and node numbers, each
//! labelled.

use std::path::Path;

use plotters::prelude::*;

use super::{BearingLaw, ProbeAt, Rotor};
use crate::plot::{ensure_font, FONT};

const WIDTH: u32 = 1600;
const HEIGHT: u32 = 720;
/// Left and right margin, px.
const MARGIN: f64 = 90.0;
/// The axis's height in the picture, px.
const AXIS: f64 = 330.0;
/// The tallest half-section drawn, px: radii are magnified to reach it at most.
const MAX_HALF: f64 = 120.0;
/// The thinnest a shaft may look, px: below this the radii are magnified.
const MIN_HALF: f64 = 6.0;

const STEEL: RGBColor = RGBColor(176, 184, 196);
const BORE: RGBColor = RGBColor(255, 255, 255);
const DISC: RGBColor = RGBColor(70, 110, 170);
const FILM: RGBColor = RGBColor(200, 120, 30);
const LINEAR: RGBColor = RGBColor(40, 140, 90);
const RUB: RGBColor = RGBColor(200, 30, 30);
const PROBE: RGBColor = RGBColor(120, 40, 160);
const INK: RGBColor = RGBColor(30, 30, 30);

/// Draws `rotor` into the PNG at `path`.
pub fn draw(rotor: &Rotor, path: &Path) -> Result<(), String> {
    ensure_font();
    let root = BitMapBackend::new(path, (WIDTH, HEIGHT)).into_drawing_area();
    let fail = |e: &dyn std::fmt::Display| format!("drawing {}: {e}", path.display());
    root.fill(&WHITE).map_err(|e| fail(&e))?;

    let z = rotor.node_positions();
    let length = z[z.len() - 1];
    let sx = (WIDTH as f64 - 2.0 * MARGIN) / length;
    let max_radius = rotor
        .elements
        .iter()
        .flat_map(|e| e.outer)
        .map(|d| d / 2.0)
        .chain(rotor.discs.iter().map(|d| disc_radius(d.element.mass, d.element.polar_inertia)))
        .fold(0.0, f64::max);
    let min_radius = rotor.elements.iter().flat_map(|e| e.outer).map(|d| d / 2.0).fold(f64::INFINITY, f64::min);
    // To scale unless too tall or too thin to read.
    let mut sy = sx;
    if max_radius * sy > MAX_HALF {
        sy = MAX_HALF / max_radius;
    }
    if min_radius * sy < MIN_HALF {
        sy = (MIN_HALF / min_radius).min(MAX_HALF / max_radius);
    }
    let magnified = sy / sx;
    let px = |zz: f64| MARGIN + zz * sx;
    let py = |r: f64| AXIS - r * sy;
    let pt = |zz: f64, r: f64| (px(zz).round() as i32, py(r).round() as i32);
    // Labels kept inside the picture (their width estimated from the font size).
    let text = |s: &str, at: (i32, i32), size: f64, colour: RGBColor| {
        let width = (0.56 * size * s.chars().count() as f64) as i32;
        let x = at.0.min(WIDTH as i32 - width - 6).max(6);
        root.draw(&Text::new(s.to_string(), (x, at.1), (FONT, size).into_font().color(&colour))).map_err(|e| fail(&e))
    };

    let scale = if (magnified - 1.0).abs() < 1e-9 {
        "to scale".to_string()
    } else {
        format!("radii at {magnified:.2}× the axial scale")
    };
    let title = format!(
        "{}: {} elements, {} nodes, {:.3} m, {:.2} kg ({scale})",
        rotor.name,
        rotor.elements.len(),
        rotor.n_nodes(),
        length,
        rotor.rotor_mass()
    );
    text(&title, (20, 16), 26.0, INK)?;
    if !rotor.description.is_empty() {
        text(&rotor.description, (20, 48), 17.0, INK)?;
    }

    // The shaft: each element's section as a polygon (tapers as trapezia),
    // the bore in white.
    for (e, el) in rotor.elements.iter().enumerate() {
        let (z0, z1) = (z[e], z[e + 1]);
        for sign in [1.0, -1.0] {
            let outer =
                vec![pt(z0, 0.0), pt(z0, sign * el.outer[0] / 2.0), pt(z1, sign * el.outer[1] / 2.0), pt(z1, 0.0)];
            root.draw(&Polygon::new(outer.clone(), STEEL.filled())).map_err(|e| fail(&e))?;
            root.draw(&PathElement::new(outer[1..3].to_vec(), INK.stroke_width(1))).map_err(|e| fail(&e))?;
            if el.inner.iter().any(|&d| d > 0.0) {
                let bore =
                    vec![pt(z0, 0.0), pt(z0, sign * el.inner[0] / 2.0), pt(z1, sign * el.inner[1] / 2.0), pt(z1, 0.0)];
                root.draw(&Polygon::new(bore, BORE.filled())).map_err(|e| fail(&e))?;
            }
        }
        // Element boundaries, thin.
        root.draw(&PathElement::new(vec![pt(z0, el.outer[0] / 2.0), pt(z0, -el.outer[0] / 2.0)], INK.mix(0.35)))
            .map_err(|e| fail(&e))?;
    }
    // The axis, dash-dotted.
    let mut x = px(0.0) - 20.0;
    while x < px(length) + 20.0 {
        let seg = vec![(x as i32, AXIS as i32), ((x + 14.0) as i32, AXIS as i32)];
        root.draw(&PathElement::new(seg, INK.stroke_width(1))).map_err(|e| fail(&e))?;
        x += 22.0;
    }
    // Node numbers along the bottom, thinned to stay legible.
    let every = (rotor.n_nodes() as f64 / 30.0).ceil().max(1.0) as usize;
    for (i, &zz) in z.iter().enumerate() {
        if i % every == 0 || i == z.len() - 1 {
            let at = (px(zz) as i32 - 6, (AXIS + MAX_HALF + 90.0) as i32);
            text(&rotor.node_number(i).to_string(), at, 14.0, RGBColor(90, 90, 90))?;
            root.draw(&PathElement::new(vec![(px(zz) as i32, at.1 - 6), (px(zz) as i32, at.1 - 2)], INK))
                .map_err(|e| fail(&e))?;
        }
    }
    text("node", (20, (AXIS + MAX_HALF + 90.0) as i32), 14.0, INK)?;

    // Rigid discs: a block of the radius of a solid disc of the same mass
    // and polar inertia (r = √(2 Ip / m)), a fixed width.
    for d in &rotor.discs {
        let r = disc_radius(d.element.mass, d.element.polar_inertia);
        let zz = z[d.node];
        let half_w = 6.0;
        let rect = [((px(zz) - half_w) as i32, py(r) as i32), ((px(zz) + half_w) as i32, py(-r) as i32)];
        root.draw(&Rectangle::new(rect, DISC.filled())).map_err(|e| fail(&e))?;
        text(
            &format!("{} ({:.2} kg)", d.name, d.element.mass),
            ((px(zz) - 30.0) as i32, py(r) as i32 - 22),
            15.0,
            DISC,
        )?;
    }

    // Bearings below the shaft: a film as a bearing block, a linear one as
    // a spring; a pedestal as a block with its support beneath.
    for b in &rotor.bearings {
        let zz = z[b.node];
        let r = rotor.radius_at(b.node);
        let top = py(-r) + 2.0;
        let (colour, kind) = match &b.law {
            BearingLaw::Film(_) => (FILM, "film"),
            BearingLaw::Linear { table, .. } => (LINEAR, if table.len() > 1 { "linear(Ω)" } else { "linear" }),
        };
        let x = px(zz);
        match &b.law {
            BearingLaw::Film(_) => {
                root.draw(&Rectangle::new(
                    [((x - 12.0) as i32, top as i32), ((x + 12.0) as i32, (top + 26.0) as i32)],
                    colour.filled(),
                ))
                .map_err(|e| fail(&e))?;
            }
            BearingLaw::Linear { .. } => spring(&root, x, top, top + 26.0, colour).map_err(|e| fail(&e))?,
        }
        let mut bottom = top + 26.0;
        if let Some(p) = b.pedestal {
            let ped = &rotor.pedestals[p];
            root.draw(&Rectangle::new(
                [((x - 22.0) as i32, bottom as i32), ((x + 22.0) as i32, (bottom + 20.0) as i32)],
                INK.mix(0.6).filled(),
            ))
            .map_err(|e| fail(&e))?;
            bottom += 20.0;
            spring(&root, x, bottom, bottom + 28.0, INK).map_err(|e| fail(&e))?;
            bottom += 28.0;
            let loose = match ped.looseness {
                Some(l) if l.enabled => format!(", loose (gap {:.0} µm)", l.gap * 1e6),
                _ => String::new(),
            };
            text(
                &format!("{} {:.2} kg{loose}", ped.name, ped.mass),
                ((x - 40.0) as i32, bottom as i32 + 26),
                14.0,
                INK,
            )?;
        }
        // Ground hatching.
        root.draw(&PathElement::new(
            vec![((x - 26.0) as i32, bottom as i32), ((x + 26.0) as i32, bottom as i32)],
            INK.stroke_width(2),
        ))
        .map_err(|e| fail(&e))?;
        for k in 0..6 {
            let x0 = x - 26.0 + 9.0 * k as f64;
            root.draw(&PathElement::new(
                vec![(x0 as i32, bottom as i32), ((x0 - 7.0) as i32, (bottom + 7.0) as i32)],
                INK,
            ))
            .map_err(|e| fail(&e))?;
        }
        text(&format!("{} ({kind})", b.name), ((x - 40.0) as i32, bottom as i32 + 10), 14.0, colour)?;
    }

    // Rub points: the casing drawn above the shaft at the contact radius
    // plus the clearance (the clearance itself magnified to be seen).
    for rb in &rotor.rubs {
        let zz = z[rb.node];
        let x = px(zz);
        let y = py(rb.radius) - 8.0;
        root.draw(&PathElement::new(
            vec![((x - 20.0) as i32, y as i32), ((x + 20.0) as i32, y as i32)],
            RUB.stroke_width(4),
        ))
        .map_err(|e| fail(&e))?;
        root.draw(&PathElement::new(
            vec![((x - 20.0) as i32, (AXIS * 2.0 - y) as i32), ((x + 20.0) as i32, (AXIS * 2.0 - y) as i32)],
            RUB.stroke_width(4),
        ))
        .map_err(|e| fail(&e))?;
        let casing = if rb.tolerance.is_infinite() { "compliant" } else { "rigid" };
        text(
            &format!("{}: casing, {:.0} µm, {casing}", rb.name, rb.clearance * 1e6),
            ((x - 40.0) as i32, (AXIS * 2.0 - y) as i32 + 10),
            14.0,
            RUB,
        )?;
    }

    // Probes: an arrow onto the shaft from above, labelled.
    for (k, p) in rotor.probes.iter().enumerate() {
        let (zz, label) = match &p.at {
            ProbeAt::Nodes(n) => (n.iter().map(|&i| z[i]).sum::<f64>() / n.len() as f64, p.name.clone()),
            ProbeAt::Pedestal(q) => {
                let b = rotor.bearings.iter().find(|b| b.pedestal == Some(*q)).expect("a pedestal carries a bearing");
                (z[b.node], format!("{} (pedestal)", p.name))
            }
        };
        let x = px(zz);
        let y_tip = AXIS - MAX_HALF - 30.0;
        let y_tail = y_tip - 40.0 - 18.0 * (k % 3) as f64;
        root.draw(&PathElement::new(vec![(x as i32, y_tail as i32), (x as i32, y_tip as i32)], PROBE.stroke_width(2)))
            .map_err(|e| fail(&e))?;
        root.draw(&Polygon::new(
            vec![(x as i32, y_tip as i32 + 8), (x as i32 - 5, y_tip as i32 - 2), (x as i32 + 5, y_tip as i32 - 2)],
            PROBE.filled(),
        ))
        .map_err(|e| fail(&e))?;
        let dirs: Vec<&str> = ["x", "y"].iter().zip(p.directions).filter(|(_, on)| *on).map(|(d, _)| *d).collect();
        text(&format!("{label} [{}]", dirs.join(", ")), (x as i32 - 30, y_tail as i32 - 18), 14.0, PROBE)?;
    }

    // Unbalances: a small mark above the node.
    for u in &rotor.unbalances {
        let x = px(z[u.node]);
        let y = AXIS - 12.0;
        root.draw(&Circle::new((x as i32, y as i32), 4, RUB.filled())).map_err(|e| fail(&e))?;
    }
    if !rotor.unbalances.is_empty() {
        let total: f64 = rotor.unbalances.iter().map(|u| u.magnitude).sum();
        text(
            &format!("● unbalance: {} at nodes, {:.3e} kg·m in all", rotor.unbalances.len(), total),
            (20, HEIGHT as i32 - 30),
            14.0,
            RUB,
        )?;
    }
    root.present().map_err(|e| fail(&e))
}

/// Radius of a solid disc of mass `m` and polar inertia `ip`: `√(2 Ip / m)`, m.
fn disc_radius(m: f64, ip: f64) -> f64 {
    if m > 0.0 {
        (2.0 * ip / m).sqrt()
    } else {
        0.0
    }
}

/// A zig-zag spring from `top` to `bottom` at `x`.
fn spring<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    x: f64,
    top: f64,
    bottom: f64,
    colour: RGBColor,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let n = 6;
    let mut pts = vec![(x as i32, top as i32)];
    for k in 1..n {
        let y = top + (bottom - top) * k as f64 / n as f64;
        let dx = if k % 2 == 0 { -8.0 } else { 8.0 };
        pts.push(((x + dx) as i32, y as i32));
    }
    pts.push((x as i32, bottom as i32));
    root.draw(&PathElement::new(pts, colour.stroke_width(2)))
}
