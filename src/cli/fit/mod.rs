//! `rotorbed fit`: the values of a rotor's unknowns that reproduce what was
//! observed (docs/fit.md). The observations file names the free parameters
//! with their bounds, the scalar features observed and the measured
//! records; the search is argmin's particle swarm over the bounds then its
//! Nelder–Mead simplex, each swarm iteration's simulations in parallel;
//! the result is the best values, every observation's residual, the
//! sensitivity at the optimum and the fitted file for every other command.

pub mod dask;
pub mod features;
pub mod observations;
pub mod problem;
pub mod record;
pub mod sensitivity;
pub mod subject;

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use observations::Observations;
use problem::{Evaluation, Part, Problem, Stage};
use sensitivity::Sensitivity;
use subject::Subject;

use super::CliError;
use crate::plot::{line_chart, Chart, Series, Style};

/// Options of `rotorbed fit`.
#[derive(Debug, Clone, clap::Args)]
pub struct Args {
    /// The observations file (TOML, docs/fit.md): `[[free]]` parameters with
    /// bounds, `[[feature]]` and `[[record]]` observations, `[search]`.
    #[arg(long, value_name = "OBS.toml")]
    pub observations: PathBuf,
    /// Rotor file (TOML or a ROSS file); without it the paper's rotor.
    #[arg(long, value_name = "FILE.toml")]
    pub rotor: Option<PathBuf>,
    /// Parameter file over the defaults (with `--rotor`, the run's: gravity,
    /// solver).
    #[arg(long, value_name = "FILE.toml")]
    pub params: Option<PathBuf>,
    /// Worker threads for the simulations (default: one per core).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Run the evaluations on the Dask cluster of this scheduler
    /// (`tcp://host:8786`; `local`: a LocalCluster of two workers) rather
    /// than on threads. Every worker gets this binary and the fit's files.
    #[arg(long, value_name = "ADDR")]
    pub scheduler: Option<String>,
    /// The Python with `distributed` that talks to the scheduler.
    #[arg(long, value_name = "PYTHON", default_value = ".venv/bin/python")]
    pub python: PathBuf,
    /// Output folder: `report.md`, the fitted `params.toml` (paper) or
    /// `rotor.toml` (rotor file), `residuals.csv`, `sensitivity.csv`,
    /// `evaluations.csv`, `convergence.png`.
    #[arg(long)]
    pub out: PathBuf,
}

/// What a fit found.
pub struct Fitted {
    /// The problem, with its log of evaluations.
    pub problem: Problem,
    /// The best values, in the order of the free parameters.
    pub best: Vec<f64>,
    /// Each observation's part at the best values.
    pub parts: Vec<Part>,
    /// The sensitivity there.
    pub sensitivity: Sensitivity,
    /// Wall time, s.
    pub wall_s: f64,
}

/// Fits `subject` to `observations` on `threads` worker threads.
pub fn fit(subject: Subject, observations: Observations, threads: Option<usize>) -> Result<Fitted, CliError> {
    solve(Problem::new(subject, observations)?, threads)
}

/// A pool of `threads` (default: one per core) with stacks big enough for
/// the simulators.
fn pool(threads: Option<usize>) -> Result<rayon::ThreadPool, CliError> {
    if threads == Some(0) {
        return Err("--threads must be at least 1".into());
    }
    let mut pool = rayon::ThreadPoolBuilder::new().stack_size(256 << 20);
    if let Some(n) = threads {
        pool = pool.num_threads(n);
    }
    pool.build().map_err(|e| format!("cannot start the worker threads: {e}"))
}

/// Searches `problem`, then reads its parts and sensitivity at the best point.
pub fn solve(problem: Problem, threads: Option<usize>) -> Result<Fitted, CliError> {
    let started = std::time::Instant::now();
    let (best, parts, sensitivity) = pool(threads)?.install(|| -> Result<_, CliError> {
        let best = problem.search()?;
        let parts = problem.parts(&best);
        let sensitivity = sensitivity::at(&problem, &best)?;
        Ok((best, parts, sensitivity))
    })?;
    Ok(Fitted { problem, best, parts, sensitivity, wall_s: started.elapsed().as_secs_f64() })
}

/// Options of `rotorbed fit-residuals`, which a Dask worker runs.
#[derive(Debug, Clone, clap::Args)]
pub struct ResidualsArgs {
    /// The observations file.
    #[arg(long)]
    pub observations: PathBuf,
    /// Rotor file.
    #[arg(long)]
    pub rotor: Option<PathBuf>,
    /// Parameter file.
    #[arg(long)]
    pub params: Option<PathBuf>,
    /// Worker threads.
    #[arg(long)]
    pub threads: Option<usize>,
    /// The free parameters' values, comma separated.
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    pub values: Vec<f64>,
}

/// `rotorbed fit-residuals`: the residuals at the values, on one line.
pub fn run_residuals(args: &ResidualsArgs) -> Result<(), CliError> {
    let observations = Observations::from_file(&args.observations)?;
    if args.values.len() != observations.free.len() {
        return Err(format!("--values: {} values for {} free parameters", args.values.len(), observations.free.len()));
    }
    let subject = match &args.rotor {
        Some(path) => Subject::rotor(path, args.params.as_deref())?,
        None => Subject::paper(args.params.as_deref())?,
    };
    let problem = Problem::new(subject, observations)?;
    let r = pool(args.threads)?.install(|| problem.residuals(&args.values));
    say!("{}", dask::format_residuals(&r));
    Ok(())
}

/// `rotorbed fit`.
pub fn run(args: &Args) -> Result<(), CliError> {
    let observations = Observations::from_file(&args.observations)?;
    let subject = match &args.rotor {
        Some(path) => Subject::rotor(path, args.params.as_deref())?,
        None => Subject::paper(args.params.as_deref())?,
    };
    let mut problem = Problem::new(subject, observations)?;
    if let Some(address) = &args.scheduler {
        let rotor = match &problem.subject {
            Subject::Rotor(r) => Some(r.document.to_string()),
            Subject::Paper(_) => None,
        };
        let files = dask::Files {
            observations: &args.observations,
            records: problem.observations.records.iter().map(|r| r.file.clone()).collect(),
            rotor,
            params: args.params.as_deref(),
        };
        let cluster = dask::Cluster::start(address, &args.python, &files)?;
        eprintln!("fit: evaluations on {} Dask workers ({address})", cluster.workers);
        problem = problem.on(cluster);
    }
    let bar = indicatif::ProgressBar::new_spinner();
    bar.set_style(
        indicatif::ProgressStyle::with_template("{spinner} fit: {msg}, {elapsed_precise} elapsed")
            .map_err(|e| e.to_string())?,
    );
    let fitted = solve(problem.showing(bar.clone()), args.threads)?;
    bar.finish_and_clear();
    std::fs::create_dir_all(&args.out).map_err(|e| format!("cannot create {}: {e}", args.out.display()))?;
    let written = write(&args.out, &fitted, &args.observations)?;
    say!("{}", report(&fitted, &written));
    Ok(())
}

fn write_file(path: &Path, text: &str) -> Result<(), CliError> {
    std::fs::write(path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// Writes the result's files into `dir`; returns the fitted file's name.
pub fn write(dir: &Path, f: &Fitted, observations: &Path) -> Result<String, CliError> {
    let p = &f.problem;
    let names = p.names();
    let model = p.model(&f.best)?;
    let (file, kind) = match p.subject {
        Subject::Paper(_) => ("params.toml", "parameter file (--params)"),
        Subject::Rotor(_) => ("rotor.toml", "rotor file (--rotor)"),
    };
    let mut header = format!("# The {kind} fitted by `rotorbed fit` to {}:\n", observations.display());
    for (n, v) in names.iter().zip(&f.best) {
        let _ = writeln!(header, "#   {n} = {v:e}");
    }
    header.push_str(&format!("# objective {:.6e} (report.md beside this file)\n", cost(&f.parts)));
    write_file(&dir.join(file), &model.file_text(&header))?;

    let mut csv = String::from("observation,model,observed,tolerance,residuals,rms_residual,failure\n");
    for part in &f.parts {
        let opt = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v:e}"));
        let _ = writeln!(
            csv,
            "{},{},{},{},{},{:e},{}",
            quote(&part.label),
            opt(part.model),
            opt(part.observed),
            opt(part.tolerance),
            part.residuals.len(),
            rms(&part.residuals),
            quote(part.failure.as_deref().unwrap_or(""))
        );
    }
    write_file(&dir.join("residuals.csv"), &csv)?;

    let s = &f.sensitivity;
    let mut csv = String::from("parameter,value,standard_error,jacobian_norm");
    for n in &names {
        csv.push_str(&format!(",correlation_{n}"));
    }
    csv.push('\n');
    for (j, n) in names.iter().enumerate() {
        let se = s.standard_errors[j].map_or(String::new(), |e| format!("{e:e}"));
        let _ = write!(csv, "{n},{:e},{se},{:e}", f.best[j], s.jacobian.column(j).norm());
        for k in 0..names.len() {
            let _ = write!(csv, ",{:.6}", s.correlations[(j, k)]);
        }
        csv.push('\n');
    }
    write_file(&dir.join("sensitivity.csv"), &csv)?;

    let log = p.log();
    let mut csv = String::from("evaluation,stage,objective");
    for n in &names {
        csv.push_str(&format!(",{n}"));
    }
    for part in &f.parts {
        csv.push_str(&format!(",{}", quote(&format!("residual: {}", part.label))));
    }
    csv.push('\n');
    for (i, e) in log.iter().enumerate() {
        let _ = write!(csv, "{},{},{:e}", i + 1, e.stage.name(), e.cost);
        for v in e.values.iter().chain(&e.parts) {
            let _ = write!(csv, ",{v:e}");
        }
        csv.push('\n');
    }
    write_file(&dir.join("evaluations.csv"), &csv)?;
    convergence(&dir.join("convergence.png"), &log)?;
    let text = report(f, file);
    write_file(&dir.join("report.md"), &text)?;
    Ok(file.to_string())
}

/// The objective of the parts.
pub fn cost(parts: &[Part]) -> f64 {
    parts.iter().flat_map(|p| &p.residuals).map(|r| r * r).sum()
}

fn rms(r: &[f64]) -> f64 {
    (r.iter().map(|x| x * x).sum::<f64>() / r.len().max(1) as f64).sqrt()
}

fn quote(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// The best objective against the evaluations, each stage its own series.
fn convergence(path: &Path, log: &[Evaluation]) -> Result<(), CliError> {
    let mut best = f64::INFINITY;
    let (mut global, mut local) = (Vec::new(), Vec::new());
    for (i, e) in log.iter().enumerate().filter(|(_, e)| e.stage != Stage::Sensitivity) {
        best = best.min(e.cost);
        let point = ((i + 1) as f64, best.max(1e-300).log10());
        if e.stage == Stage::Global {
            global.push(point);
        } else {
            local.push(point);
        }
    }
    let mut series = vec![
        Series::new("best so far: particle swarm", global, Style::Line),
        Series::new("best so far: Nelder–Mead", local, Style::Line),
    ];
    let all: Vec<(f64, f64)> = log
        .iter()
        .enumerate()
        .filter(|(_, e)| e.stage != Stage::Sensitivity)
        .map(|(i, e)| ((i + 1) as f64, e.cost.max(1e-300).log10()))
        .collect();
    series.push(Series::new("each evaluation", all, Style::Dots));
    line_chart(
        path,
        &Chart {
            title: "rotorbed fit: convergence",
            x_label: "evaluation",
            y_label: "log10 objective (sum of squared residuals)",
            series,
            x_range: None,
            y_range: None,
            equal_aspect: false,
        },
    )
}

/// The report: the values, the residuals, the sensitivity, the search.
pub fn report(f: &Fitted, file: &str) -> String {
    let p = &f.problem;
    let s = &f.sensitivity;
    let names = p.names();
    let mut out = String::new();
    let _ = writeln!(out, "# rotorbed fit\n");
    let _ = writeln!(out, "Objective at the best values: {:.6e}; fitted {file} beside this report.\n", cost(&f.parts));
    let _ = writeln!(out, "| parameter | lower | upper | from the file | fitted | standard error |");
    let _ = writeln!(out, "|---|---|---|---|---|---|");
    for (j, free) in p.observations.free.iter().enumerate() {
        let start = p.subject.current(&free.name).map_or(String::new(), |v| format!("{v:.6e}"));
        let se = s.standard_errors[j].map_or("not determined".to_string(), |e| format!("{e:.3e}"));
        let _ = writeln!(
            out,
            "| `{}` | {:e} | {:e} | {start} | {:.6e} | {se} |",
            free.name, free.lower, free.upper, f.best[j]
        );
    }
    let _ = writeln!(out, "\n| observation | observed | model | tolerance | residual (RMS) | note |");
    let _ = writeln!(out, "|---|---|---|---|---|---|");
    for part in &f.parts {
        let opt = |v: Option<f64>| v.map_or("—".to_string(), |v| format!("{v:.6}"));
        let note = match (&part.failure, part.residuals.len()) {
            (Some(e), _) => e.clone(),
            (None, 1) => String::new(),
            (None, n) => format!("{n} track residuals"),
        };
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {:.3} | {note} |",
            part.label,
            opt(part.observed),
            opt(part.model),
            opt(part.tolerance),
            rms(&part.residuals)
        );
    }
    let _ = writeln!(
        out,
        "\nThe closest any evaluation came to each observation alone (RMS residual, and the evaluation: evaluations.csv):\n"
    );
    let _ = writeln!(out, "| observation | at the best values | closest | at evaluation |");
    let _ = writeln!(out, "|---|---|---|---|");
    let log = p.log();
    for (k, part) in f.parts.iter().enumerate() {
        let closest = log
            .iter()
            .enumerate()
            .filter_map(|(i, e)| e.parts.get(k).map(|r| (i, *r)))
            .min_by(|a, b| a.1.total_cmp(&b.1));
        let (at, r) = closest.map_or(("—".to_string(), f64::NAN), |(i, r)| ((i + 1).to_string(), r));
        let _ = writeln!(out, "| {} | {:.3} | {r:.3} | {at} |", part.label, rms(&part.residuals));
    }
    let _ = writeln!(out, "\n## Sensitivity at the optimum\n");
    let _ = writeln!(out, "Jacobian column norms (residuals per whole search interval):");
    for (j, n) in names.iter().enumerate() {
        let _ = writeln!(out, "- `{n}`: {:.4e}", s.jacobian.column(j).norm());
    }
    let _ = writeln!(out, "\nCorrelations of the estimates:\n");
    let _ = writeln!(out, "| | {} |", names.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(" | "));
    let _ = writeln!(out, "|---|{}", "---|".repeat(names.len()));
    for (i, n) in names.iter().enumerate() {
        let row: Vec<String> = (0..names.len()).map(|j| format!("{:.3}", s.correlations[(i, j)])).collect();
        let _ = writeln!(out, "| `{n}` | {} |", row.join(" | "));
    }
    let sv: Vec<String> = s.singular_values.iter().map(|v| format!("{v:.3e}")).collect();
    let _ = writeln!(out, "\nSingular values of the Jacobian: {}", sv.join(", "));
    if s.undetermined.is_empty() && s.confounded.is_empty() {
        let _ = writeln!(out, "\nEvery parameter is determined by the observations.");
    }
    for (value, members) in &s.undetermined {
        let combo: Vec<String> = members.iter().map(|(n, w)| format!("{w:+.3} `{n}`")).collect();
        let _ = writeln!(
            out,
            "\nNot determined: the observations do not see the direction {} (singular value {value:.2e}, below {} of the largest).",
            combo.join(" "),
            sensitivity::UNDETERMINED
        );
    }
    for (a, b, c) in &s.confounded {
        let _ = writeln!(out, "\nCannot be told apart: `{a}` and `{b}` (correlation {c:+.4}).");
    }
    let count = |st: Stage| log.iter().filter(|e| e.stage == st).count();
    let _ = writeln!(
        out,
        "\n## Search\n\n{} evaluations of the particle swarm ({} particles, {} iterations), {} of Nelder–Mead, {} for the Jacobian; {:.1} s of wall time.",
        count(Stage::Global),
        p.observations.search.particles,
        p.observations.search.iterations,
        count(Stage::Local),
        count(Stage::Sensitivity),
        f.wall_s
    );
    out
}
