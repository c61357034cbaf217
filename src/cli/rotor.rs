//! `rotorbed rotor FILE`: checks a rotor file, prints what it describes and
//! the size of its models, and draws it.

use std::path::PathBuf;

use crate::core_model::{image, ImageSizes};
use crate::full::FullShaft;
use crate::linear::{distinct, natural_frequencies_hz};
use crate::reduction::Reduction;
use crate::rotor::{draw, BearingLaw, CasingCentre, Damping, ProbeAt, Rotor};

use super::CliError;

/// Options of `rotorbed rotor`.
#[derive(Debug, Clone, clap::Args)]
pub struct Args {
    /// The rotor file (TOML, docs/rotor-file.md).
    pub file: PathBuf,
    /// Output folder: `rotor.png`, the rotor drawn. Without it nothing is written.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print one JSON object instead of the text.
    #[arg(long)]
    pub json: bool,
    /// Also write the rotor's model image to this file: its reduced shaft,
    /// layout, run parameters and names as bytes, what the firmware's build
    /// reads (docs/embedded.md) and an FMU carries.
    #[arg(long)]
    pub image: Option<PathBuf>,
    /// With --image: the rotor's own sizes (`exact`, the firmware's) or the
    /// general simulator's (`padded`, the FMU's).
    #[arg(long, value_enum, default_value_t = Sizes::Exact, requires = "image")]
    pub image_sizes: Sizes,
    /// With --image: the run's parameters (gravity, initial_speed,
    /// solver.*), as for `simulate --rotor`.
    #[arg(long, requires = "image")]
    pub params: Option<PathBuf>,
}

/// The sizes of `--image`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Sizes {
    /// The rotor's own.
    Exact,
    /// The general simulator's.
    Padded,
}

/// What `rotorbed rotor` reports of a rotor.
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    /// Shaft nodes.
    pub nodes: usize,
    /// Shaft elements.
    pub elements: usize,
    /// Length, m.
    pub length: f64,
    /// Shaft and discs, kg.
    pub mass: f64,
    /// Coordinates of the full-order model.
    pub full_coordinates: usize,
    /// Coordinates the nonlinear forces act on.
    pub nonlinear_coordinates: usize,
    /// Boundary translations of the reduction.
    pub boundary: usize,
    /// Interior modes the reduction keeps.
    pub modes: usize,
    /// Highest fixed-interface frequency kept, Hz (none without modes).
    pub resolves_hz: Option<f64>,
    /// The shaft's first bending frequencies on the Rayleigh reference
    /// supports at rest, Hz.
    pub bending_hz: Vec<f64>,
}

/// The summary of `rotor`.
pub fn summary(rotor: &Rotor) -> Summary {
    let shaft = FullShaft::of(rotor);
    let red = Reduction::of_rotor(&shaft, rotor);
    let k = shaft.stiffness_on_supports(shaft.rayleigh_support_stiffness);
    let bending = distinct(&natural_frequencies_hz(&shaft.mass, &k), 1e-6);
    let z = rotor.node_positions();
    Summary {
        nodes: rotor.n_nodes(),
        elements: rotor.elements.len(),
        length: z[z.len() - 1],
        mass: rotor.rotor_mass(),
        full_coordinates: rotor.full_order_coordinates(),
        nonlinear_coordinates: rotor.nonlinear_coordinates(),
        boundary: 2 * rotor.boundary_nodes().len(),
        modes: red.interface_frequencies_hz.len(),
        resolves_hz: red.interface_frequencies_hz.last().copied(),
        bending_hz: bending.into_iter().take(4).collect(),
    }
}

fn mm(x: f64) -> String {
    format!("{:.3} mm", x * 1e3)
}

/// `rotorbed rotor`.
pub fn run(args: &Args) -> Result<(), CliError> {
    let rotor = Rotor::from_file(&args.file).map_err(|e| e.to_string())?;
    if let Some(path) = &args.image {
        let run = super::rotor_run_parameters(args.params.as_deref())?;
        let sizes = match args.image_sizes {
            Sizes::Exact => ImageSizes::Exact,
            Sizes::Padded => ImageSizes::Padded,
        };
        let bytes = image(&rotor, &run, sizes)?;
        std::fs::write(path, bytes).map_err(|e| format!("{}: {e}", path.display()))?;
    }
    let s = summary(&rotor);
    let number = |n: usize| rotor.node_number(n);
    if args.json {
        let bearings: Vec<serde_json::Value> = rotor
            .bearings
            .iter()
            .map(|b| {
                serde_json::json!({
                    "name": b.name,
                    "node": number(b.node),
                    "type": match b.law { BearingLaw::Film(_) => "film", BearingLaw::Linear { .. } => "linear" },
                    "pedestal": b.pedestal.map(|p| rotor.pedestals[p].name.clone()),
                })
            })
            .collect();
        let out = serde_json::json!({
            "name": rotor.name,
            "nodes": s.nodes,
            "elements": s.elements,
            "length_m": s.length,
            "mass_kg": s.mass,
            "bearings": bearings,
            "pedestals": rotor.pedestals.iter().map(|p| p.name.clone()).collect::<Vec<_>>(),
            "rubs": rotor.rubs.iter().map(|r| serde_json::json!({"name": r.name, "node": number(r.node)})).collect::<Vec<_>>(),
            "probes": rotor.probes.iter().map(|p| p.name.clone()).collect::<Vec<_>>(),
            "full_order_coordinates": s.full_coordinates,
            "nonlinear_coordinates": s.nonlinear_coordinates,
            "reduced_coordinates": s.boundary + s.modes + 2 * rotor.pedestals.len(),
            "modes_kept": s.modes,
            "resolves_hz": s.resolves_hz,
            "bending_hz": s.bending_hz,
            "damping": damping(&rotor),
        });
        say!("{out}");
    } else {
        say!("rotor \"{}\": {}", rotor.name, rotor.description);
        if !rotor.source.is_empty() {
            say!("  source: {}", rotor.source);
        }
        say!(
            "  shaft: {} elements, {} nodes ({} to {}), {:.3} m; shaft and discs {:.3} kg",
            s.elements,
            s.nodes,
            number(0),
            number(s.nodes - 1),
            s.length,
            s.mass
        );
        for d in &rotor.discs {
            let e = &d.element;
            say!(
                "  disc {} at node {}: {:.3} kg, Ip {:.3e} kg·m², Id {:.3e} kg·m²",
                d.name,
                number(d.node),
                e.mass,
                e.polar_inertia,
                e.diametral_inertia
            );
        }
        for b in &rotor.bearings {
            let law = match &b.law {
                BearingLaw::Film(p) => format!(
                    "film: L {}, D {}, c {}, η {} Pa·s",
                    mm(p.length),
                    mm(p.diameter),
                    mm(p.clearance),
                    p.viscosity
                ),
                BearingLaw::Linear { table, .. } if table.len() == 1 => "linear, constant coefficients".into(),
                BearingLaw::Linear { table, .. } => format!("linear, coefficients at {} speeds", table.len()),
            };
            let seat = match b.pedestal {
                Some(p) => format!("on pedestal {}", rotor.pedestals[p].name),
                None => "on the ground".into(),
            };
            say!("  bearing {} at node {}: {law}, {seat}", b.name, number(b.node));
        }
        for p in &rotor.pedestals {
            let loose = match p.looseness {
                Some(l) => format!(
                    ", looseness {} (bolts {:e} N/m, gap {:.1} µm)",
                    if l.enabled { "on" } else { "off" },
                    l.bolt_stiffness,
                    l.gap * 1e6
                ),
                None => String::new(),
            };
            say!(
                "  pedestal {}: {:.3} kg, k {:e} / {:e} N/m, d {:e} / {:e} N·s/m (x / y){loose}",
                p.name,
                p.mass,
                p.stiffness[0],
                p.stiffness[1],
                p.damping[0],
                p.damping[1]
            );
        }
        for r in &rotor.rubs {
            let centre = match r.centre {
                CasingCentre::Auto { reference_speed } => {
                    format!(
                        "centred on the node's faults-off equilibrium at {:.0} rpm",
                        reference_speed * 30.0 / std::f64::consts::PI
                    )
                }
                CasingCentre::Fixed([x, y]) => format!("centred at ({x:e}, {y:e}) m"),
            };
            say!(
                "  rub {} at node {}: clearance {:.1} µm, k_r {:e} N/m, f {}, radius {}, {} casing, {centre}{}",
                r.name,
                number(r.node),
                r.clearance * 1e6,
                r.stiffness,
                r.friction,
                mm(r.radius),
                if r.tolerance.is_infinite() { "compliant" } else { "rigid" },
                if r.enabled { "" } else { " (off)" }
            );
        }
        if !rotor.unbalances.is_empty() {
            let nodes: Vec<String> = rotor.unbalances.iter().map(|u| number(u.node).to_string()).collect();
            let total: f64 = rotor.unbalances.iter().map(|u| u.magnitude).sum();
            say!("  unbalance at nodes {}: {:e} kg·m in all", nodes.join(", "), total);
        }
        for p in &rotor.probes {
            let at = match &p.at {
                ProbeAt::Nodes(n) if n.len() == 1 => format!("node {}", number(n[0])),
                ProbeAt::Nodes(n) => {
                    format!("mean of nodes {}", n.iter().map(|&i| number(i).to_string()).collect::<Vec<_>>().join(", "))
                }
                ProbeAt::Pedestal(q) => format!("pedestal {}", rotor.pedestals[*q].name),
            };
            let dirs: Vec<&str> = ["x", "y"].iter().zip(p.directions).filter(|(_, on)| *on).map(|(d, _)| *d).collect();
            say!(
                "  probe {} ({at}): {}",
                p.name,
                dirs.iter().map(|d| format!("{}.{d}", p.name)).collect::<Vec<_>>().join(", ")
            );
        }
        say!("  damping: {}", damping(&rotor));
        say!(
            "  full-order model: {} coordinates; nonlinear coordinates: {}",
            s.full_coordinates,
            s.nonlinear_coordinates
        );
        let resolves = match s.resolves_hz {
            Some(f) => format!(", fixed-interface modes up to {f:.1} Hz: it resolves up to {:.1} Hz", f / 4.0),
            None => String::new(),
        };
        say!(
            "  reduction: {} boundary translations + {} modes{resolves} (+ {} pedestal): {} coordinates",
            s.boundary,
            s.modes,
            2 * rotor.pedestals.len(),
            s.boundary + s.modes + 2 * rotor.pedestals.len()
        );
        let f: Vec<String> = s.bending_hz.iter().map(|f| format!("{f:.2}")).collect();
        say!("  shaft bending frequencies on the Rayleigh reference supports at rest: {} Hz", f.join(", "));
    }
    if let Some(dir) = &args.out {
        std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
        let png = dir.join("rotor.png");
        draw(&rotor, &png)?;
        if !args.json {
            say!("  drawn: {}", png.display());
        }
    }
    Ok(())
}

/// The shaft's damping in words: the rotor's pair, and how many elements
/// (and layers) add one of their own.
fn damping(rotor: &Rotor) -> String {
    let pair = match rotor.damping {
        Damping::Rayleigh { xi, support_stiffness } => {
            format!("Rayleigh, ξ₁ = {}, ξ₂ = {} (reference supports {support_stiffness:e} N/m)", xi[0], xi[1])
        }
        Damping::Coefficients { alpha, beta } => format!("α = {alpha} 1/s, β = {beta} s"),
    };
    if !rotor.has_element_damping() {
        return pair;
    }
    let own = rotor.elements.iter().filter(|e| e.damping != [0.0; 2]).count();
    let layers: Vec<_> = rotor.elements.iter().flat_map(|e| &e.layers).collect();
    let own_layers = layers.iter().filter(|l| l.damping != [0.0; 2]).count();
    let mut text = format!("{pair}; the elements' own α, β on {own} of {} elements", rotor.elements.len());
    if !layers.is_empty() {
        text += &format!(" and {own_layers} of {} layers", layers.len());
    }
    text
}
