//! What `sweep` and `runup` both report: the measured signals, the
//! frequency bands (`bands.csv`, `components.csv`, the printed table) and
//! the ½X, 1X and 2X chart.

use std::io::Write;

use super::simulate::LOCATIONS;
use super::CliError;
use crate::bands::{self, Detection};
use crate::plot::{line_chart, Chart, Series, Style};

/// A measured signal: a location of [`LOCATIONS`] and an axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum BandSignal {
    /// Disc 2, horizontal.
    Disc2X,
    /// Disc 2, vertical.
    Disc2Y,
    /// Right journal (node 25), horizontal.
    JournalRightX,
    /// Right journal (node 25), vertical.
    JournalRightY,
}

impl BandSignal {
    /// All four, in the order of [`LOCATIONS`] × (x, y).
    pub const ALL: [BandSignal; 4] =
        [BandSignal::Disc2X, BandSignal::Disc2Y, BandSignal::JournalRightX, BandSignal::JournalRightY];

    /// Position in [`Self::ALL`].
    pub fn position(self) -> usize {
        let (l, a) = self.index();
        2 * l + a
    }

    /// `(location index, axis index)`.
    pub fn index(self) -> (usize, usize) {
        match self {
            BandSignal::Disc2X => (0, 0),
            BandSignal::Disc2Y => (0, 1),
            BandSignal::JournalRightX => (1, 0),
            BandSignal::JournalRightY => (1, 1),
        }
    }

    /// `disc2_x`, …, as in the CSV files.
    pub fn name(self) -> String {
        let (l, a) = self.index();
        format!("{}_{}", LOCATIONS[l].stem, ["x", "y"][a])
    }

    /// `disc 2, y`, … for people.
    pub fn label(self) -> String {
        let (l, a) = self.index();
        format!("{} {}", LOCATIONS[l].name, ["x (horizontal)", "y (vertical)"][a])
    }
}

/// Checks the band threshold: a fraction in (0, 1].
pub fn check_band_threshold(t: f64) -> Result<(), CliError> {
    if !(t.is_finite() && t > 0.0 && t <= 1.0) {
        return Err(format!("--band-threshold must be a fraction of the 1X amplitude in (0, 1], got {t}"));
    }
    Ok(())
}

/// The ½X, 1X and 2X amplitudes against speed: `rows` of (speed in rpm,
/// the three in x, the three in y, m); y solid, x dashed, in µm.
pub fn order_chart(path: &std::path::Path, title: &str, rows: &[(f64, [f64; 3], [f64; 3])]) -> Result<(), CliError> {
    let mut series = Vec::new();
    for (order, name) in ["½X", "1X", "2X"].iter().enumerate() {
        let pick = |axis: usize| -> Vec<(f64, f64)> {
            rows.iter().map(|(rpm, x, y)| (*rpm, [x, y][axis][order] * 1e6)).collect()
        };
        series.push(Series::new(format!("{name} y (vertical)"), pick(1), Style::Line));
        series.push(Series::new(format!("{name} x (horizontal)"), pick(0), Style::Dashed));
    }
    line_chart(
        path,
        &Chart {
            title,
            x_label: "rotor speed (rpm)",
            y_label: "amplitude (µm)",
            series,
            x_range: None,
            y_range: None,
            equal_aspect: false,
        },
    )
}

/// The measured signals of `places` (file stem, name for people): each
/// place's x then y, as (`{stem}_x`, `{name} x (horizontal)`), … — the
/// order of the detections [`write_bands`] and [`print_bands`] read.
pub fn signals_of(places: &[(String, String)]) -> Vec<(String, String)> {
    places
        .iter()
        .flat_map(|(stem, name)| {
            [("x", "x (horizontal)"), ("y", "y (vertical)")]
                .map(|(axis, label)| (format!("{stem}_{axis}"), format!("{name} {label}")))
        })
        .collect()
}

/// The places of the paper rotor's signals, [`LOCATIONS`].
pub fn paper_places() -> Vec<(String, String)> {
    LOCATIONS.iter().map(|l| (l.stem.to_string(), l.name.to_string())).collect()
}

/// Prints the band table of the signal `label` from its detections, one a
/// speed.
pub fn print_bands(label: &str, threshold: f64, grid: &str, column: &[Detection]) {
    say!("\nfrequency bands at {label} (components above {} % of 1X; {grid}):", 100.0 * threshold);
    say!("{}", bands::table(&bands::bands(column)).trim_end());
}

/// Signal `s` of each row of `detections`.
pub fn column(detections: &[Vec<Detection>], s: usize) -> Vec<Detection> {
    detections.iter().map(|d| d[s].clone()).collect()
}

/// `bands.csv` (the bands of each signal) and `components.csv` (per speed
/// and signal, each component's peak amplitude, 0 where absent, and
/// `f_n1`), from `detections` (one row a speed, the signals in the order
/// of `names`).
pub fn write_bands(dir: &std::path::Path, names: &[String], detections: &[Vec<Detection>]) -> Result<(), CliError> {
    let path = dir.join("bands.csv");
    let io = |e: std::io::Error| format!("cannot write {}: {e}", path.display());
    let mut out = std::io::BufWriter::new(std::fs::File::create(&path).map_err(io)?);
    writeln!(out, "signal,from_rpm,to_rpm,speeds,components,fn1_min_hz,fn1_max_hz").map_err(io)?;
    for (s, name) in names.iter().enumerate() {
        for b in bands::bands(&column(detections, s)) {
            let (lo, hi) =
                b.natural_hz.map_or((String::new(), String::new()), |(lo, hi)| (lo.to_string(), hi.to_string()));
            let components: Vec<String> = b.components.iter().map(|c| c.to_string()).collect();
            writeln!(out, "{name},{},{},{},{},{lo},{hi}", b.from_rpm, b.to_rpm, b.speeds, components.join(" "))
                .map_err(io)?;
        }
    }
    out.flush().map_err(io)?;

    let path = dir.join("components.csv");
    let io = |e: std::io::Error| format!("cannot write {}: {e}", path.display());
    let mut out = std::io::BufWriter::new(std::fs::File::create(&path).map_err(io)?);
    let all: Vec<bands::Component> = bands::orders()
        .into_iter()
        .chain([bands::Component::Natural, bands::Component::Difference, bands::Component::Sum])
        .collect();
    let headers: Vec<String> = all.iter().map(|c| format!("{c}_m")).collect();
    writeln!(out, "speed_rpm,signal,fn1_hz,{}", headers.join(",")).map_err(io)?;
    for row in detections {
        for (name, d) in names.iter().zip(row) {
            let amps: Vec<String> = all
                .iter()
                .map(|c| d.components.iter().find(|x| x.0 == *c).map_or(0.0, |x| x.2))
                .map(|v| format!("{v:e}"))
                .collect();
            let fn1 = d.natural_hz.map_or(String::new(), |f| f.to_string());
            writeln!(out, "{},{name},{fn1},{}", d.speed_rpm, amps.join(",")).map_err(io)?;
        }
    }
    out.flush().map_err(io)
}
