//! `rotorbed campbell`: natural frequencies against speed, with the 1X line
//! and the critical speeds where a forward mode meets it; each mode's
//! damping ratio and logarithmic decrement against speed, and the onset
//! speed of instability.

use std::io::Write;
use std::path::PathBuf;

use rayon::prelude::*;

use super::{modes, CliError, ModelKind};
use crate::linear::{Whirl, WhirlingMode};
use crate::plot::{line_chart, Chart, Series, Style};

/// Options of `rotorbed campbell`.
#[derive(Debug, Clone, clap::Args)]
pub struct Args {
    /// Stand the shaft on isotropic linear springs of this stiffness, N/m, at
    /// nodes 1 and 25; without it, on the oil films linearised at the static
    /// equilibrium of each speed.
    #[arg(long)]
    pub supports: Option<f64>,
    /// Model: `full` or `reduced`.
    #[arg(long, value_enum, default_value = "reduced")]
    pub model: ModelKind,
    /// Top speed of the diagram, rpm.
    #[arg(long, default_value_t = 12000.0)]
    pub max_rpm: f64,
    /// Speed step, rpm.
    #[arg(long, default_value_t = 200.0)]
    pub step_rpm: f64,
    /// Frequencies shown, up to this, Hz.
    #[arg(long, default_value_t = 300.0)]
    pub max_hz: f64,
    /// Parameter file (TOML) for the oil-film case.
    #[arg(long)]
    pub params: Option<PathBuf>,
    /// Print one JSON object (modes at each speed, critical speeds, onset of
    /// instability) instead of the text.
    #[arg(long)]
    pub json: bool,
    /// Rotor file (TOML, docs/rotor-file.md); without it the paper's rotor.
    #[arg(long, value_name = "FILE.toml")]
    pub rotor: Option<PathBuf>,
    /// Output folder: `campbell.png`, `damping.png`, `log_decrement.png`,
    /// `campbell.csv`, `critical_speeds.csv`. Without it nothing is written.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// A critical speed: where forward mode `mode` (counted from the lowest)
/// crosses the 1X line.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Critical {
    /// Speed, rpm.
    pub rpm: f64,
    /// Index of the forward mode.
    pub mode: usize,
}

/// Logarithmic decrement of a mode of damping ratio `zeta`: the natural
/// logarithm of the ratio of successive peaks of its free vibration,
/// `δ = 2πζ / √(1 − ζ²)` (negative for a growing mode).
pub fn log_decrement(zeta: f64) -> f64 {
    std::f64::consts::TAU * zeta / (1.0 - zeta * zeta).sqrt()
}

/// The least-damped forward mode among `modes`.
pub fn least_damped_forward(modes: &[WhirlingMode]) -> Option<WhirlingMode> {
    modes
        .iter()
        .filter(|m| m.whirl == Whirl::Forward)
        .min_by(|a, b| a.damping_ratio.total_cmp(&b.damping_ratio))
        .copied()
}

/// The onset of instability: the lowest speed at which the least-damped
/// forward mode's damping ratio crosses zero, rising in speed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Onset {
    /// Speed, rpm: the middle of the final bracket.
    pub rpm: f64,
    /// The bracket `[stable, unstable]`, rpm, at most 1 rpm wide.
    pub bracket: (f64, f64),
    /// Frequency of the mode that goes unstable, Hz (at the unstable end).
    pub frequency_hz: f64,
}

/// Width to which [`onset`] brackets the onset speed, rpm.
pub const ONSET_RESOLUTION_RPM: f64 = 1.0;

/// Finds the onset of instability: the first neighbouring pair of grid
/// speeds where the least-damped forward mode's damping ratio goes from
/// positive to zero or below, narrowed by bisection on `zeta_at` (the mode
/// at any speed) until the bracket is at most [`ONSET_RESOLUTION_RPM`] wide.
/// `None` when the grid has no such pair (stable throughout, or unstable
/// from its lowest speed: see [`least_damped_forward`] there).
pub fn onset(
    grid: &[(f64, Option<WhirlingMode>)],
    zeta_at: impl Fn(f64) -> Result<Option<WhirlingMode>, CliError>,
) -> Result<Option<Onset>, CliError> {
    let unstable = |m: &Option<WhirlingMode>| m.is_some_and(|m| m.damping_ratio <= 0.0);
    let stable = |m: &Option<WhirlingMode>| m.is_some_and(|m| m.damping_ratio > 0.0);
    let Some(pair) = grid.windows(2).find(|w| stable(&w[0].1) && unstable(&w[1].1)) else {
        return Ok(None);
    };
    let (mut lo, mut hi) = (pair[0].0, pair[1].0);
    let mut at_hi = pair[1].1.expect("unstable means a mode");
    while (hi - lo).abs() > ONSET_RESOLUTION_RPM {
        let mid = 0.5 * (lo + hi);
        let m = zeta_at(mid)?;
        if unstable(&m) {
            hi = mid;
            at_hi = m.expect("unstable means a mode");
        } else {
            lo = mid;
        }
    }
    Ok(Some(Onset { rpm: 0.5 * (lo + hi), bracket: (lo, hi), frequency_hz: at_hi.frequency_hz }))
}

/// The modes at `rpm` as `args` define them.
fn modes_at(args: &Args, rpm: f64) -> Result<Vec<WhirlingMode>, CliError> {
    modes::compute(&modes::Args {
        model: args.model,
        speed_rpm: rpm,
        supports: args.supports,
        max_hz: args.max_hz,
        params: args.params.clone(),
        json: false,
        rotor: args.rotor.clone(),
    })
}

/// The modes over the speed grid.
#[derive(Clone, Debug)]
pub struct Diagram {
    /// Each speed (rpm) with its modes, ascending in speed.
    pub speeds: Vec<(f64, Vec<WhirlingMode>)>,
    /// Speeds left out, with why: where the core finds no static
    /// equilibrium to linearise about (a journal on its wall at low speed
    /// with a thin oil, for instance).
    pub skipped: Vec<(f64, CliError)>,
}

/// The modes at each speed of the grid. A speed whose modes cannot be
/// computed is skipped (and listed) as long as some speed can; when none
/// can, the first speed's error is returned.
pub fn diagram(args: &Args) -> Result<Diagram, CliError> {
    if !(args.max_rpm.is_finite() && args.max_rpm > 0.0 && args.step_rpm.is_finite() && args.step_rpm > 0.0) {
        return Err("--max-rpm and --step-rpm must be positive numbers".into());
    }
    let count = (args.max_rpm / args.step_rpm).floor() as usize;
    // The oil film has no stiffness at rest: start at the first step then.
    let first = if args.supports.is_some() { 0 } else { 1 };
    let speeds: Vec<f64> = (first..=count).map(|i| i as f64 * args.step_rpm).collect();
    let all: Vec<(f64, Result<Vec<WhirlingMode>, CliError>)> =
        speeds.par_iter().map(|&rpm| (rpm, modes_at(args, rpm))).collect();
    let mut out = Diagram { speeds: Vec::new(), skipped: Vec::new() };
    for (rpm, r) in all {
        match r {
            Ok(m) => out.speeds.push((rpm, m)),
            Err(e) => out.skipped.push((rpm, e)),
        }
    }
    if out.speeds.is_empty() {
        return Err(out.skipped.into_iter().next().map_or_else(|| "no speeds in the grid".into(), |s| s.1));
    }
    Ok(out)
}

/// The onset of instability over the diagram's grid, bisected to 1 rpm.
pub fn stability_onset(args: &Args, data: &[(f64, Vec<WhirlingMode>)]) -> Result<Option<Onset>, CliError> {
    let grid: Vec<(f64, Option<WhirlingMode>)> = data.iter().map(|(r, m)| (*r, least_damped_forward(m))).collect();
    onset(&grid, |rpm| modes_at(args, rpm).map(|m| least_damped_forward(&m)))
}

/// Critical speeds: sign changes of `f_k(Ω) − Ω/60` of the k-th forward
/// mode between neighbouring speeds, interpolated linearly.
pub fn critical_speeds(diagram: &[(f64, Vec<WhirlingMode>)]) -> Vec<Critical> {
    let forward = |m: &[WhirlingMode]| -> Vec<f64> {
        m.iter().filter(|m| m.whirl == Whirl::Forward).map(|m| m.frequency_hz).collect()
    };
    let mut out = Vec::new();
    for pair in diagram.windows(2) {
        let ((r0, m0), (r1, m1)) = (&pair[0], &pair[1]);
        let (f0, f1) = (forward(m0), forward(m1));
        for k in 0..f0.len().min(f1.len()) {
            let (g0, g1) = (f0[k] - r0 / 60.0, f1[k] - r1 / 60.0);
            if g0 > 0.0 && g1 <= 0.0 {
                out.push(Critical { rpm: r0 + (r1 - r0) * g0 / (g0 - g1), mode: k });
            }
        }
    }
    out
}

/// `rotorbed campbell`.
pub fn run(args: &Args) -> Result<(), CliError> {
    let diagram = diagram(args)?;
    for (rpm, why) in &diagram.skipped {
        eprintln!("rotorbed campbell: {rpm} rpm left out: {why}");
    }
    let data = diagram.speeds;
    let criticals = critical_speeds(&data);
    let onset = stability_onset(args, &data)?;
    if let Some(dir) = &args.out {
        write_files(args, dir, &data, &criticals, onset)?;
    }
    let least: Vec<(f64, Option<WhirlingMode>)> = data.iter().map(|(r, m)| (*r, least_damped_forward(m))).collect();
    let top = data.last().map_or(0.0, |d| d.0);
    if args.json {
        let speeds: Vec<serde_json::Value> = data
            .iter()
            .map(|(rpm, modes)| {
                let list: Vec<serde_json::Value> = modes
                    .iter()
                    .map(|m| {
                        serde_json::json!({
                            "frequency_hz": m.frequency_hz,
                            "damping_ratio": m.damping_ratio,
                            "log_decrement": log_decrement(m.damping_ratio),
                            "whirl": m.whirl.name(),
                        })
                    })
                    .collect();
                serde_json::json!({"speed_rpm": rpm, "modes": list})
            })
            .collect();
        let crit: Vec<serde_json::Value> = criticals
            .iter()
            .map(|c| serde_json::json!({"speed_rpm": c.rpm, "frequency_hz": c.rpm / 60.0, "forward_mode": c.mode + 1}))
            .collect();
        let least_json: Vec<serde_json::Value> = least
            .iter()
            .filter_map(|(rpm, m)| {
                m.map(|m| {
                    serde_json::json!({"speed_rpm": rpm, "frequency_hz": m.frequency_hz, "damping_ratio": m.damping_ratio, "log_decrement": log_decrement(m.damping_ratio)})
                })
            })
            .collect();
        let onset_json = onset.map(|o| {
            serde_json::json!({"speed_rpm": o.rpm, "bracket_rpm": [o.bracket.0, o.bracket.1], "frequency_hz": o.frequency_hz})
        });
        let out = serde_json::json!({
            "model": args.model.name(),
            "supports": args.supports,
            "max_rpm": top,
            "speeds": speeds,
            "critical_speeds": crit,
            "skipped_rpm": diagram.skipped.iter().map(|s| s.0).collect::<Vec<f64>>(),
            "least_damped_forward": least_json,
            "onset": onset_json,
        });
        say!("{out}");
        return Ok(());
    }
    for c in &criticals {
        say!("critical speed: {:.0} rpm (forward mode {}, {:.2} Hz)", c.rpm, c.mode + 1, c.rpm / 60.0);
    }
    match onset {
        Some(o) => say!(
            "onset of instability: {:.1} rpm (between {:.1} and {:.1} rpm): the forward mode at {:.2} Hz loses its damping",
            o.rpm,
            o.bracket.0,
            o.bracket.1,
            o.frequency_hz
        ),
        None => {
            let first_unstable = least.first().and_then(|l| l.1).is_some_and(|m| m.damping_ratio <= 0.0);
            let worst = least
                .iter()
                .filter_map(|(r, m)| m.map(|m| (*r, m)))
                .min_by(|a, b| a.1.damping_ratio.total_cmp(&b.1.damping_ratio));
            if first_unstable {
                say!("onset of instability: below {} rpm (unstable at the lowest speed of the grid)", least[0].0);
            } else if let Some((r, m)) = worst {
                say!(
                    "onset of instability: none up to {top} rpm (least damping ratio of a forward mode {:.4}, log decrement {:.4}, at {:.2} Hz, {r} rpm)",
                    m.damping_ratio,
                    log_decrement(m.damping_ratio),
                    m.frequency_hz
                );
            } else {
                say!("onset of instability: no forward mode below {} Hz", args.max_hz);
            }
        }
    }
    if let Some(dir) = &args.out {
        say!("wrote {}", dir.display());
    }
    Ok(())
}

/// The CSV files and the pictures.
fn write_files(
    args: &Args,
    dir: &std::path::Path,
    data: &[(f64, Vec<WhirlingMode>)],
    criticals: &[Critical],
    onset: Option<Onset>,
) -> Result<(), CliError> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let io = |e: std::io::Error| format!("cannot write to {}: {e}", dir.display());

    let mut csv = std::io::BufWriter::new(std::fs::File::create(dir.join("campbell.csv")).map_err(io)?);
    writeln!(csv, "speed_rpm,frequency_hz,damping_ratio,log_decrement,whirl").map_err(io)?;
    for (rpm, modes) in data {
        for m in modes {
            writeln!(
                csv,
                "{rpm},{},{},{},{}",
                m.frequency_hz,
                m.damping_ratio,
                log_decrement(m.damping_ratio),
                m.whirl.name()
            )
            .map_err(io)?;
        }
    }
    csv.flush().map_err(io)?;
    let mut crit = std::io::BufWriter::new(std::fs::File::create(dir.join("critical_speeds.csv")).map_err(io)?);
    writeln!(crit, "speed_rpm,frequency_hz,forward_mode").map_err(io)?;
    for c in criticals {
        writeln!(crit, "{},{},{}", c.rpm, c.rpm / 60.0, c.mode + 1).map_err(io)?;
    }
    crit.flush().map_err(io)?;

    let points = |w: Whirl, value: &dyn Fn(&WhirlingMode) -> f64| -> Vec<(f64, f64)> {
        data.iter().flat_map(|(rpm, m)| m.iter().filter(|m| m.whirl == w).map(|m| (*rpm, value(m)))).collect()
    };
    let top = args.max_rpm;
    let frequency = |m: &WhirlingMode| m.frequency_hz;
    let series = vec![
        Series::new("forward whirl", points(Whirl::Forward, &frequency), Style::Points),
        Series::new("backward whirl", points(Whirl::Backward, &frequency), Style::Points),
        Series::new("1X", vec![(0.0, 0.0), (top, top / 60.0)], Style::Dashed),
        Series::new("critical speeds", criticals.iter().map(|c| (c.rpm, c.rpm / 60.0)).collect(), Style::Points),
    ];
    let on = match args.supports {
        Some(k) => format!("on {k:e} N/m supports"),
        None => "on the linearised oil films".into(),
    };
    let title = format!("Campbell diagram, {} model {on}", args.model.name());
    line_chart(
        &dir.join("campbell.png"),
        &Chart {
            title: &title,
            x_label: "speed (rpm)",
            y_label: "damped natural frequency (Hz)",
            series,
            x_range: Some((0.0, top)),
            y_range: Some((0.0, args.max_hz)),
            equal_aspect: false,
        },
    )?;
    for (file, name, value) in [
        ("damping.png", "damping ratio", &(|m: &WhirlingMode| m.damping_ratio) as &dyn Fn(&WhirlingMode) -> f64),
        ("log_decrement.png", "logarithmic decrement", &|m: &WhirlingMode| log_decrement(m.damping_ratio)),
    ] {
        let mut series = vec![
            Series::new("forward whirl", points(Whirl::Forward, value), Style::Points),
            Series::new("backward whirl", points(Whirl::Backward, value), Style::Points),
            Series::new("", vec![(0.0, 0.0), (top, 0.0)], Style::Dashed),
        ];
        if let Some(o) = onset {
            series.push(Series::new(
                format!("onset of instability, {:.0} rpm", o.rpm),
                vec![(o.rpm, 0.0)],
                Style::Points,
            ));
        }
        // The lightly damped modes are what matters: from the least value
        // (or a little below zero) to 0.2 in damping ratio.
        let scale = value(&WhirlingMode { frequency_hz: 0.0, damping_ratio: 0.2, whirl: Whirl::Forward }) / 0.2;
        let least = data.iter().flat_map(|(_, m)| m.iter().map(value)).fold(0.0f64, f64::min);
        let y_range = Some(((-0.02 * scale).min(1.1 * least), 0.2 * scale));
        line_chart(
            &dir.join(file),
            &Chart {
                title: &format!("Modal {name}, {} model {on} (modes below {} Hz)", args.model.name(), args.max_hz),
                x_label: "speed (rpm)",
                y_label: name,
                series,
                x_range: Some((0.0, top)),
                y_range,
                equal_aspect: false,
            },
        )?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_decrement_is_the_log_of_successive_peaks() {
        // x = e^{−ζωt} cos(ω_d t): peaks one damped period T_d = 2π/ω_d
        // apart shrink by e^{−ζω T_d} = e^{−2πζ/√(1−ζ²)}.
        for zeta in [0.01, 0.2, 0.7, -0.05] {
            let (w, wd) = (1.0, (1.0f64 - zeta * zeta).sqrt());
            let td = std::f64::consts::TAU / wd;
            let ratio = (-zeta * w * td).exp();
            assert!((log_decrement(zeta) + ratio.ln()).abs() < 1e-12, "{zeta}");
        }
    }

    fn mode(rpm: f64, zeta: f64) -> Option<WhirlingMode> {
        Some(WhirlingMode { frequency_hz: 20.0 + rpm / 1000.0, damping_ratio: zeta, whirl: Whirl::Forward })
    }

    /// ζ(rpm) = 0.05 − 1e-5 (rpm − 1000): zero at 6000 rpm; the grid
    /// brackets it and bisection narrows it to within 1 rpm.
    #[test]
    fn bisection_brackets_the_zero_crossing_to_a_revolution_a_minute() {
        let zeta = |rpm: f64| 0.05 - 1e-5 * (rpm - 1000.0);
        let grid: Vec<(f64, Option<WhirlingMode>)> =
            (1..=40).map(|i| i as f64 * 250.0).map(|r| (r, mode(r, zeta(r)))).collect();
        let calls = std::cell::Cell::new(0);
        let o = onset(&grid, |r| {
            calls.set(calls.get() + 1);
            Ok(mode(r, zeta(r)))
        })
        .unwrap()
        .unwrap();
        assert!(o.bracket.1 - o.bracket.0 <= 1.0 && o.bracket.0 < 6000.0 && 6000.0 <= o.bracket.1, "{o:?}");
        assert!((o.rpm - 6000.0).abs() <= 0.5);
        assert!((o.frequency_hz - 26.0).abs() < 1e-2);
        // 250 rpm halved to ≤ 1 rpm: 8 evaluations.
        assert_eq!(calls.get(), 8);
        // Stable throughout: none. Unstable from the start: none (reported apart).
        let stable: Vec<_> = grid.iter().map(|&(r, _)| (r, mode(r, 0.01))).collect();
        assert_eq!(onset(&stable, |r| Ok(mode(r, 0.01))).unwrap(), None);
        let unstable: Vec<_> = grid.iter().map(|&(r, _)| (r, mode(r, -0.01))).collect();
        assert_eq!(onset(&unstable, |r| Ok(mode(r, -0.01))).unwrap(), None);
    }

    #[test]
    fn the_least_damped_forward_mode_ignores_backward_ones() {
        let m = [
            WhirlingMode { frequency_hz: 10.0, damping_ratio: -0.1, whirl: Whirl::Backward },
            WhirlingMode { frequency_hz: 27.0, damping_ratio: 0.03, whirl: Whirl::Forward },
            WhirlingMode { frequency_hz: 60.0, damping_ratio: 0.02, whirl: Whirl::Forward },
        ];
        assert_eq!(least_damped_forward(&m).unwrap().frequency_hz, 60.0);
        assert_eq!(least_damped_forward(&m[..1]), None);
    }
}
