//! The observations file of `rotorbed fit` (docs/fit.md): the free
//! parameters with their bounds, the scalar features observed and the
//! measured records, read and checked. Every error names the table, its
//! entry and the field.

use std::path::{Path, PathBuf};

use toml::{Table, Value};

use super::super::{CliError, Faults};

/// How a free parameter is searched between its bounds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scale {
    /// Uniformly in the value.
    Linear,
    /// Uniformly in its logarithm (bounds of one sign, neither zero): for a
    /// quantity known to a factor rather than to a difference.
    Log,
}

/// A parameter the fit chooses.
#[derive(Clone, Debug, PartialEq)]
pub struct Free {
    /// Its dotted name: a parameter of the paper rotor (`bearing.viscosity`)
    /// or a rotor file's element field (`journal_left.clearance`).
    pub name: String,
    /// Smallest value searched.
    pub lower: f64,
    /// Largest value searched.
    pub upper: f64,
    /// How it is searched.
    pub scale: Scale,
}

impl Free {
    /// The value at `u` in `[0, 1]` of the search interval.
    pub fn value(&self, u: f64) -> f64 {
        match self.scale {
            Scale::Linear => self.lower + u * (self.upper - self.lower),
            Scale::Log => self.lower * (self.upper / self.lower).powf(u),
        }
    }

    /// The position in `[0, 1]` of the search interval of `value` (the
    /// inverse of [`Free::value`]).
    pub fn unit(&self, value: f64) -> f64 {
        match self.scale {
            Scale::Linear => (value - self.lower) / (self.upper - self.lower),
            Scale::Log => (value / self.lower).ln() / (self.upper / self.lower).ln(),
        }
    }
}

/// Which whirl a mode observation means.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WhirlChoice {
    /// Forward whirling modes only.
    Forward,
    /// Backward whirling modes only.
    Backward,
    /// Every mode, in order of frequency.
    Any,
}

/// A spectral component whose band of speeds is observed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Component {
    /// The ½X order.
    HalfX,
    /// `fn1`, the strongest peak that is no order: oil whirl or whip.
    Natural,
}

/// A steady run at one speed: what several features may share.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Steady {
    /// Speed, rpm.
    pub speed_rpm: f64,
    /// Time run at the speed before the record, s.
    pub settle_s: f64,
    /// Length of the record, s.
    pub record_s: f64,
    /// Faults on (`None`: as the model has them).
    pub faults: Option<Faults>,
}

/// What a scalar feature is.
#[derive(Clone, Debug, PartialEq)]
pub enum FeatureKind {
    /// A damped natural frequency at a speed, Hz: mode `mode` (from 0, in
    /// order of frequency) among those of `whirl`, of the rotor on its
    /// films linearised at the static equilibrium, faults off.
    NaturalFrequency { speed_rpm: f64, mode: usize, whirl: WhirlChoice },
    /// A critical speed, rpm: where forward mode `mode` meets the 1X line,
    /// looked for on a grid of `step_rpm` up to `max_rpm`.
    CriticalSpeed { mode: usize, max_rpm: f64, step_rpm: f64 },
    /// The onset of instability of the linearised rotor, rpm, looked for
    /// on a grid of `step_rpm` up to `max_rpm`.
    StabilityOnset { max_rpm: f64, step_rpm: f64 },
    /// The frequency of the mode that goes unstable at the onset, Hz.
    OnsetFrequency { max_rpm: f64, step_rpm: f64 },
    /// An order's amplitude (zero to peak, m) of a channel in a steady run.
    Amplitude { run: Steady, channel: String, order: f64 },
    /// The period of the motion of a place (its `_x_m`, `_y_m` channels)
    /// in a steady run: Poincaré points, 1 for a synchronous orbit; a
    /// motion of no period up to 12 counts as 13.
    Period { run: Steady, place: String },
    /// `fn1`'s frequency (Hz) in a channel's spectrum in a steady run.
    NaturalPeak { run: Steady, channel: String },
    /// The lowest speed of a grid (rpm) where a component is present
    /// (`appears`) or the speed past which it is gone (`vanishes`).
    ComponentSpeed { component: Component, appears: bool, channel: String, grid: Vec<f64>, run: Steady },
}

/// A scalar observation: a feature, its observed value and uncertainty.
#[derive(Clone, Debug, PartialEq)]
pub struct Feature {
    /// Name in the report (default: the kind and its speed).
    pub label: String,
    /// What is observed.
    pub kind: FeatureKind,
    /// The observed value, in the kind's unit.
    pub value: f64,
    /// Its standard uncertainty, same unit: the residual is
    /// `√weight (model − value) / tolerance`.
    pub tolerance: f64,
    /// Weight of its squared residual in the objective.
    pub weight: f64,
}

/// How a record's tracks are compared.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    /// The complex order vector (amplitude and phase together).
    Vector,
    /// The amplitude alone.
    Amplitude,
    /// The amplitude spectrum of each channel over the compared part of the
    /// record, bin by bin up to `max_hz` (orders and windows unused).
    Spectrum,
}

/// A measured record compared as order tracks.
#[derive(Clone, Debug, PartialEq)]
pub struct Record {
    /// Name in the report (default: the file's name).
    pub label: String,
    /// The CSV file.
    pub file: PathBuf,
    /// The model's channels compared (the CSV column names a rotorbed run
    /// writes: `disc2_y_m`, `probe_x_m`).
    pub channels: Vec<String>,
    /// The file's column of each channel (default: the same names).
    pub columns: Vec<String>,
    /// The file's time column, s.
    pub time_column: String,
    /// The file's speed column, rpm.
    pub speed_column: String,
    /// The file's rotor angle column, rad (default: the angle integrated
    /// from the speed).
    pub angle_column: Option<String>,
    /// Orders tracked.
    pub orders: Vec<f64>,
    /// What is compared.
    pub quantity: Quantity,
    /// The spectrum's top, Hz (default 3.5 × the record's top running
    /// frequency).
    pub max_hz: Option<f64>,
    /// Revolutions in each track window (even).
    pub window_revolutions: u32,
    /// Time before which the record is not compared, s (a start-up
    /// transient).
    pub start_s: f64,
    /// Time run at the record's first speed before it starts, s.
    pub settle_s: f64,
    /// Faults on (`None`: as the model has them).
    pub faults: Option<Faults>,
    /// Standard uncertainty of a track point, m (default: 1 % of the
    /// largest measured amplitude of its track).
    pub tolerance: Option<f64>,
    /// Weight of each of the record's squared residuals in the objective.
    pub weight: f64,
}

/// Settings of the search.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Search {
    /// Particles of the global search (particle swarm).
    pub particles: usize,
    /// Iterations of the global search.
    pub iterations: u64,
    /// Iterations of the local search (Nelder–Mead) from the global best.
    pub local_iterations: u64,
    /// Seed of the global search's random numbers.
    pub seed: u64,
    /// Step of the Jacobian's central differences, in the unit cube: small
    /// for smooth features, a grid step's worth for band edges and periods.
    pub jacobian_step: f64,
}

/// An observations file, read and checked.
#[derive(Clone, Debug, PartialEq)]
pub struct Observations {
    /// The free parameters.
    pub free: Vec<Free>,
    /// The scalar features.
    pub features: Vec<Feature>,
    /// The measured records.
    pub records: Vec<Record>,
    /// The search's settings.
    pub search: Search,
}

/// One table of the file being read: says which keys it has not used.
struct Entry<'a> {
    table: &'a Table,
    at: String,
    used: Vec<&'static str>,
}

impl<'a> Entry<'a> {
    fn new(table: &'a Table, at: String) -> Self {
        Self { table, at, used: Vec::new() }
    }

    fn err(&self, key: &str, what: impl std::fmt::Display) -> CliError {
        format!("observations: {}: `{key}` {what}", self.at)
    }

    fn get(&mut self, key: &'static str) -> Option<&'a Value> {
        self.used.push(key);
        self.table.get(key)
    }

    fn number(&mut self, key: &'static str) -> Result<Option<f64>, CliError> {
        match self.get(key) {
            None => Ok(None),
            Some(Value::Float(f)) if f.is_finite() => Ok(Some(*f)),
            Some(Value::Integer(i)) => Ok(Some(*i as f64)),
            Some(Value::Float(f)) => Err(self.err(key, format!("must be a finite number, got {f}"))),
            Some(other) => Err(self.err(key, format!("must be a number, got {}", other.type_str()))),
        }
    }

    fn required(&mut self, key: &'static str) -> Result<f64, CliError> {
        self.number(key)?.ok_or_else(|| self.err(key, "is missing"))
    }

    fn positive(&mut self, key: &'static str, default: Option<f64>) -> Result<f64, CliError> {
        let v = match (self.number(key)?, default) {
            (Some(v), _) | (None, Some(v)) => v,
            (None, None) => return Err(self.err(key, "is missing")),
        };
        if v > 0.0 {
            Ok(v)
        } else {
            Err(self.err(key, format!("must be positive, got {v}")))
        }
    }

    fn non_negative(&mut self, key: &'static str, default: f64) -> Result<f64, CliError> {
        let v = self.number(key)?.unwrap_or(default);
        if v >= 0.0 {
            Ok(v)
        } else {
            Err(self.err(key, format!("must not be negative, got {v}")))
        }
    }

    fn count(&mut self, key: &'static str, default: u64) -> Result<u64, CliError> {
        match self.get(key) {
            None => Ok(default),
            Some(Value::Integer(i)) if *i >= 0 => Ok(*i as u64),
            Some(other) => Err(self.err(key, format!("must be a whole number of at least 0, got {other}"))),
        }
    }

    fn text(&mut self, key: &'static str) -> Result<Option<String>, CliError> {
        match self.get(key) {
            None => Ok(None),
            Some(Value::String(s)) if !s.is_empty() => Ok(Some(s.clone())),
            Some(other) => Err(self.err(key, format!("must be a non-empty string, got {other}"))),
        }
    }

    fn required_text(&mut self, key: &'static str) -> Result<String, CliError> {
        self.text(key)?.ok_or_else(|| self.err(key, "is missing"))
    }

    fn texts(&mut self, key: &'static str) -> Result<Option<Vec<String>>, CliError> {
        match self.get(key) {
            None => Ok(None),
            Some(Value::Array(a)) if !a.is_empty() => a
                .iter()
                .map(|v| match v {
                    Value::String(s) if !s.is_empty() => Ok(s.clone()),
                    other => Err(self.err(key, format!("must list non-empty strings, got {other}"))),
                })
                .collect::<Result<Vec<_>, _>>()
                .map(Some),
            Some(other) => Err(self.err(key, format!("must be a non-empty list of strings, got {other}"))),
        }
    }

    fn numbers(&mut self, key: &'static str) -> Result<Option<Vec<f64>>, CliError> {
        match self.get(key) {
            None => Ok(None),
            Some(Value::Array(a)) if !a.is_empty() => a
                .iter()
                .map(|v| match v {
                    Value::Float(f) if f.is_finite() && *f > 0.0 => Ok(*f),
                    Value::Integer(i) if *i > 0 => Ok(*i as f64),
                    other => Err(self.err(key, format!("must list positive numbers, got {other}"))),
                })
                .collect::<Result<Vec<_>, _>>()
                .map(Some),
            Some(other) => Err(self.err(key, format!("must be a non-empty list of numbers, got {other}"))),
        }
    }

    fn faults(&mut self) -> Result<Option<Faults>, CliError> {
        Ok(match self.text("faults")?.as_deref() {
            None => None,
            Some("none") => Some(Faults::None),
            Some("looseness") => Some(Faults::Looseness),
            Some("rub") => Some(Faults::Rub),
            Some("both") => Some(Faults::Both),
            Some(other) => {
                return Err(self.err("faults", format!("must be none, looseness, rub or both, got \"{other}\"")))
            }
        })
    }

    /// Refuses a key the entry has not asked for.
    fn finish(self) -> Result<(), CliError> {
        match self.table.keys().find(|k| !self.used.contains(&k.as_str())) {
            Some(k) => Err(format!("observations: {}: unknown field `{k}` (known: {})", self.at, self.used.join(", "))),
            None => Ok(()),
        }
    }
}

/// The entries of the array of tables `key` of the file.
fn entries<'a>(root: &'a Table, key: &str) -> Result<Vec<(usize, &'a Table)>, CliError> {
    match root.get(key) {
        None => Ok(Vec::new()),
        Some(Value::Array(a)) => a
            .iter()
            .enumerate()
            .map(|(i, v)| match v {
                Value::Table(t) => Ok((i, t)),
                _ => Err(format!("observations: [[{key}]] entry {} must be a table", i + 1)),
            })
            .collect(),
        Some(_) => Err(format!("observations: `{key}` must be an array of tables, [[{key}]]")),
    }
}

/// Default settling before a steady record, s.
pub const DEFAULT_SETTLE_S: f64 = 2.0;
/// Default length of a steady record, s.
pub const DEFAULT_RECORD_S: f64 = 1.0;

impl Observations {
    /// Reads the observations file at `path` (a record's file is relative to
    /// the observations file's folder).
    pub fn from_file(path: &Path) -> Result<Self, CliError> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        Self::from_toml(&text, path.parent().unwrap_or(Path::new(".")))
    }

    /// Reads an observations file's text; record files are relative to `dir`.
    pub fn from_toml(text: &str, dir: &Path) -> Result<Self, CliError> {
        let root: Table = text
            .parse()
            .map_err(|e: toml::de::Error| format!("observations: {}", e.message().trim().replace('\n', "; ")))?;
        if let Some(k) = root.keys().find(|k| !["free", "feature", "record", "search"].contains(&k.as_str())) {
            return Err(format!(
                "observations: unknown table `{k}` (known: [[free]], [[feature]], [[record]], [search])"
            ));
        }
        let mut free = Vec::new();
        for (i, t) in entries(&root, "free")? {
            let mut e = Entry::new(t, format!("[[free]] {}", i + 1));
            let name = e.required_text("name")?;
            e.at = format!("[[free]] `{name}`");
            if free.iter().any(|f: &Free| f.name == name) {
                return Err(format!("observations: [[free]] `{name}` is listed twice"));
            }
            let (lower, upper) = (e.required("lower")?, e.required("upper")?);
            if lower >= upper {
                return Err(e.err("upper", format!("must be above lower ({lower}), got {upper}")));
            }
            let scale = match e.text("scale")?.as_deref() {
                None | Some("linear") => Scale::Linear,
                Some("log") if lower > 0.0 => Scale::Log,
                Some("log") => return Err(e.err("scale", "\"log\" needs a positive lower bound")),
                Some(other) => return Err(e.err("scale", format!("must be linear or log, got \"{other}\""))),
            };
            e.finish()?;
            free.push(Free { name, lower, upper, scale });
        }
        if free.is_empty() {
            return Err(
                "observations: no [[free]] parameter: name at least one, with its lower and upper bounds".into()
            );
        }
        let mut features = Vec::new();
        for (i, t) in entries(&root, "feature")? {
            features.push(feature(Entry::new(t, format!("[[feature]] {}", i + 1)))?);
        }
        let mut records = Vec::new();
        for (i, t) in entries(&root, "record")? {
            records.push(record(Entry::new(t, format!("[[record]] {}", i + 1)), dir)?);
        }
        if features.is_empty() && records.is_empty() {
            return Err("observations: nothing observed: give at least one [[feature]] or [[record]]".into());
        }
        let search = match root.get("search") {
            None => Search::default_for(free.len()),
            Some(Value::Table(t)) => {
                let d = Search::default_for(free.len());
                let mut e = Entry::new(t, "[search]".into());
                let particles = e.count("particles", d.particles as u64)? as usize;
                if particles < 2 {
                    return Err(e.err("particles", format!("must be at least 2, got {particles}")));
                }
                let s = Search {
                    particles,
                    iterations: e.count("iterations", d.iterations)?,
                    local_iterations: e.count("local_iterations", d.local_iterations)?,
                    seed: e.count("seed", d.seed)?,
                    jacobian_step: e.positive("jacobian_step", Some(d.jacobian_step))?,
                };
                if s.jacobian_step > 0.5 {
                    return Err(format!(
                        "observations: [search]: `jacobian_step` must be at most 0.5, got {}",
                        s.jacobian_step
                    ));
                }
                e.finish()?;
                s
            }
            Some(_) => return Err("observations: `search` must be a table, [search]".into()),
        };
        Ok(Self { free, features, records, search })
    }
}

impl Search {
    /// The defaults for `n` free parameters: 8 + 4n particles over 12
    /// iterations, then 60 n local iterations; a Jacobian step of 0.001.
    pub fn default_for(n: usize) -> Self {
        Self { particles: 8 + 4 * n, iterations: 12, local_iterations: 60 * n as u64, seed: 1, jacobian_step: 1e-3 }
    }
}

/// A steady run's settings of an entry, at `speed_rpm`.
fn steady(e: &mut Entry, speed_rpm: f64) -> Result<Steady, CliError> {
    Ok(Steady {
        speed_rpm,
        settle_s: e.non_negative("settle", DEFAULT_SETTLE_S)?,
        record_s: e.positive("record", Some(DEFAULT_RECORD_S))?,
        faults: e.faults()?,
    })
}

fn feature(mut e: Entry) -> Result<Feature, CliError> {
    let kind_name = e.required_text("kind")?;
    e.at = format!("{} ({kind_name})", e.at);
    let grid_top = |e: &mut Entry, value: f64| -> Result<(f64, f64), CliError> {
        let max_rpm = e.positive("max_rpm", Some(2.0 * value.abs().max(1.0)))?;
        let step_rpm = e.positive("step_rpm", Some(max_rpm / 40.0))?;
        Ok((max_rpm, step_rpm))
    };
    let value = e.required("value")?;
    let (kind, label) = match kind_name.as_str() {
        "natural_frequency" => {
            let speed_rpm = e.required("speed_rpm")?;
            let mode = e.count("mode", 0)? as usize;
            let whirl = match e.text("whirl")?.as_deref() {
                None | Some("forward") => WhirlChoice::Forward,
                Some("backward") => WhirlChoice::Backward,
                Some("any") => WhirlChoice::Any,
                Some(other) => return Err(e.err("whirl", format!("must be forward, backward or any, got \"{other}\""))),
            };
            (FeatureKind::NaturalFrequency { speed_rpm, mode, whirl }, format!("mode {mode} at {speed_rpm} rpm"))
        }
        "critical_speed" => {
            let mode = e.count("mode", 0)? as usize;
            let (max_rpm, step_rpm) = grid_top(&mut e, value)?;
            (FeatureKind::CriticalSpeed { mode, max_rpm, step_rpm }, format!("critical speed of mode {mode}"))
        }
        "stability_onset" => {
            let (max_rpm, step_rpm) = grid_top(&mut e, value)?;
            (FeatureKind::StabilityOnset { max_rpm, step_rpm }, "onset of instability".into())
        }
        "onset_frequency" => {
            let max_rpm = e.positive("max_rpm", None)?;
            let step_rpm = e.positive("step_rpm", Some(max_rpm / 40.0))?;
            (FeatureKind::OnsetFrequency { max_rpm, step_rpm }, "frequency at the onset".into())
        }
        "amplitude" => {
            let speed_rpm = e.positive("speed_rpm", None)?;
            let channel = e.required_text("channel")?;
            let order = e.positive("order", Some(1.0))?;
            let run = steady(&mut e, speed_rpm)?;
            let label = format!("{order}X of {channel} at {speed_rpm} rpm");
            (FeatureKind::Amplitude { run, channel, order }, label)
        }
        "period" => {
            let speed_rpm = e.positive("speed_rpm", None)?;
            let place = e.required_text("place")?;
            let run = steady(&mut e, speed_rpm)?;
            let label = format!("period of {place} at {speed_rpm} rpm");
            (FeatureKind::Period { run, place }, label)
        }
        "natural_peak" => {
            let speed_rpm = e.positive("speed_rpm", None)?;
            let channel = e.required_text("channel")?;
            let run = steady(&mut e, speed_rpm)?;
            let label = format!("fn1 of {channel} at {speed_rpm} rpm");
            (FeatureKind::NaturalPeak { run, channel }, label)
        }
        "appears" | "vanishes" => {
            let component = match e.required_text("component")?.as_str() {
                "half_x" => Component::HalfX,
                "fn1" => Component::Natural,
                other => return Err(e.err("component", format!("must be half_x or fn1, got \"{other}\""))),
            };
            let channel = e.required_text("channel")?;
            let from = e.positive("from_rpm", None)?;
            let to = e.positive("to_rpm", None)?;
            let step = e.positive("step_rpm", None)?;
            if to <= from {
                return Err(e.err("to_rpm", format!("must be above from_rpm ({from}), got {to}")));
            }
            let grid = super::super::sweep::grid(from, to, step).map_err(|m| e.err("step_rpm", m))?;
            let run = steady(&mut e, from)?;
            let name = if component == Component::HalfX { "½X" } else { "fn1" };
            let label = format!("{name} {kind_name} ({channel})");
            (FeatureKind::ComponentSpeed { component, appears: kind_name == "appears", channel, grid, run }, label)
        }
        other => {
            return Err(format!(
                "observations: {}: `kind` \"{other}\" is not one of natural_frequency, critical_speed, \
                 stability_onset, onset_frequency, amplitude, period, natural_peak, appears, vanishes",
                e.at
            ))
        }
    };
    let default_tolerance = match &kind {
        FeatureKind::Period { .. } => 0.5,
        _ => 0.01 * value.abs(),
    };
    let tolerance = match e.number("tolerance")? {
        Some(t) if t > 0.0 => t,
        Some(t) => return Err(e.err("tolerance", format!("must be positive, got {t}"))),
        None if default_tolerance > 0.0 => default_tolerance,
        None => return Err(e.err("tolerance", "is needed when the value is 0")),
    };
    let weight = e.positive("weight", Some(1.0))?;
    let label = e.text("name")?.unwrap_or(label);
    if let FeatureKind::Period { .. } = kind {
        if value < 1.0 || value.fract() != 0.0 {
            return Err(e.err("value", format!("a period is a whole number of revolutions, at least 1; got {value}")));
        }
    }
    e.finish()?;
    Ok(Feature { label, kind, value, tolerance, weight })
}

fn record(mut e: Entry, dir: &Path) -> Result<Record, CliError> {
    let file = e.required_text("file")?;
    e.at = format!("{} ({file})", e.at);
    let channels = e.texts("channels")?.ok_or_else(|| e.err("channels", "is missing"))?;
    let columns = e.texts("columns")?.unwrap_or_else(|| channels.clone());
    if columns.len() != channels.len() {
        return Err(e.err("columns", format!("must name one column for each of the {} channels", channels.len())));
    }
    let window_revolutions = e.count("window_revolutions", 8)?;
    if window_revolutions < 2 || window_revolutions % 2 != 0 {
        return Err(e.err("window_revolutions", format!("must be even and at least 2, got {window_revolutions}")));
    }
    let quantity = match e.text("quantity")?.as_deref() {
        None | Some("vector") => Quantity::Vector,
        Some("amplitude") => Quantity::Amplitude,
        Some("spectrum") => Quantity::Spectrum,
        Some(other) => return Err(e.err("quantity", format!("must be vector, amplitude or spectrum, got \"{other}\""))),
    };
    let tolerance = match e.number("tolerance")? {
        Some(t) if t > 0.0 => Some(t),
        Some(t) => return Err(e.err("tolerance", format!("must be positive, got {t}"))),
        None => None,
    };
    let r = Record {
        label: e.text("name")?.unwrap_or_else(|| file.clone()),
        file: dir.join(&file),
        channels,
        columns,
        time_column: e.text("time_column")?.unwrap_or_else(|| "time_s".into()),
        speed_column: e.text("speed_column")?.unwrap_or_else(|| "speed_rpm".into()),
        angle_column: e.text("angle_column")?,
        orders: e.numbers("orders")?.unwrap_or_else(|| vec![1.0]),
        quantity,
        max_hz: match e.number("max_hz")? {
            Some(f) if f > 0.0 => Some(f),
            Some(f) => return Err(e.err("max_hz", format!("must be positive, got {f}"))),
            None => None,
        },
        window_revolutions: window_revolutions as u32,
        start_s: e.non_negative("start_s", 0.0)?,
        settle_s: e.non_negative("settle", 0.0)?,
        faults: e.faults()?,
        tolerance,
        weight: e.positive("weight", Some(1.0))?,
    };
    e.finish()?;
    Ok(r)
}
