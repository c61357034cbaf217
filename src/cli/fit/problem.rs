//! The fit as an optimisation problem: the free parameters mapped to the
//! unit cube, every observation's residual at a point, the objective
//! `Σ r²`, and the search — argmin's particle swarm over the whole box,
//! then its Nelder–Mead simplex from the best point — with every
//! evaluation logged.

use std::sync::Mutex;

use argmin::core::{CostFunction, Error as ArgminError, Executor, SendAlias, SyncAlias};
use argmin::solver::neldermead::NelderMead;
use argmin::solver::particleswarm::ParticleSwarm;
use rand::SeedableRng;
use rayon::prelude::*;

use super::super::CliError;
use super::dask::Cluster;
use super::features::{self, Shared};
use super::observations::{FeatureKind, Observations, Quantity};
use super::record::{self, Measured};
use super::subject::{Model, Subject};

/// The residual given to an observation the model cannot produce at a point
/// (no such mode, a run that fails, a component absent): a hundred
/// tolerances, far above any fit's and finite, so the search moves away.
pub const PENALTY: f64 = 100.0;

/// Which part of the search an evaluation belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// The particle swarm.
    Global,
    /// The Nelder–Mead simplex.
    Local,
    /// The Jacobian's finite differences.
    Sensitivity,
}

impl Stage {
    /// Its name in the files.
    pub fn name(self) -> &'static str {
        match self {
            Stage::Global => "global",
            Stage::Local => "local",
            Stage::Sensitivity => "sensitivity",
        }
    }
}

/// One evaluation of the objective.
#[derive(Clone, Debug)]
pub struct Evaluation {
    /// The stage that asked for it.
    pub stage: Stage,
    /// The free parameters' values.
    pub values: Vec<f64>,
    /// The objective there.
    pub cost: f64,
    /// Each observation's RMS residual there, in the order of
    /// [`Problem::parts`].
    pub parts: Vec<f64>,
}

/// One observation's part of the objective at a point.
#[derive(Clone, Debug)]
pub struct Part {
    /// The observation's name.
    pub label: String,
    /// The model's value (a feature), if it has one.
    pub model: Option<f64>,
    /// The observed value (a feature).
    pub observed: Option<f64>,
    /// The feature's tolerance.
    pub tolerance: Option<f64>,
    /// Its residuals (one for a feature, the track points' for a record).
    pub residuals: Vec<f64>,
    /// Why the model could not produce it, when it could not.
    pub failure: Option<String>,
}

/// The fit's problem.
pub struct Problem {
    /// What is fitted.
    pub subject: Subject,
    /// What was observed.
    pub observations: Observations,
    /// The measured records, read.
    pub measured: Vec<Measured>,
    stage: Mutex<Stage>,
    log: Mutex<Vec<Evaluation>>,
    cluster: Option<Cluster>,
    progress: Option<indicatif::ProgressBar>,
}

impl Problem {
    /// The problem of fitting `subject` to `observations`: each free
    /// parameter checked against the subject, each record read.
    pub fn new(subject: Subject, observations: Observations) -> Result<Self, CliError> {
        for f in &observations.free {
            subject.current(&f.name)?;
        }
        let channels = subject.channels()?;
        let known = |name: &str, what: &str| -> Result<(), CliError> {
            if channels.iter().any(|c| c == name) {
                Ok(())
            } else {
                Err(format!("observations: {what}: the model has no channel `{name}` (it has {})", channels.join(", ")))
            }
        };
        for f in &observations.features {
            match &f.kind {
                FeatureKind::Amplitude { channel, .. }
                | FeatureKind::NaturalPeak { channel, .. }
                | FeatureKind::ComponentSpeed { channel, .. } => known(channel, &f.label)?,
                FeatureKind::Period { place, .. } => {
                    known(&format!("{place}_x_m"), &f.label)?;
                    known(&format!("{place}_y_m"), &f.label)?;
                }
                _ => {}
            }
        }
        for r in &observations.records {
            for c in &r.channels {
                known(c, &r.label)?;
            }
        }
        let measured = observations.records.iter().map(record::read).collect::<Result<Vec<_>, _>>()?;
        Ok(Self {
            subject,
            observations,
            measured,
            stage: Mutex::new(Stage::Global),
            log: Mutex::new(Vec::new()),
            cluster: None,
            progress: None,
        })
    }

    /// The problem with its evaluations on `cluster` rather than on threads.
    pub fn on(mut self, cluster: Cluster) -> Self {
        self.cluster = Some(cluster);
        self
    }

    /// The problem showing its evaluations on `bar` (on a terminal).
    pub fn showing(mut self, bar: indicatif::ProgressBar) -> Self {
        self.progress = Some(bar);
        self
    }

    /// The free parameters' names.
    pub fn names(&self) -> Vec<String> {
        self.observations.free.iter().map(|f| f.name.clone()).collect()
    }

    /// The values at `u` of the unit cube.
    pub fn values(&self, u: &[f64]) -> Vec<f64> {
        self.observations.free.iter().zip(u).map(|(f, &u)| f.value(u)).collect()
    }

    /// The model at `values`.
    pub fn model(&self, values: &[f64]) -> Result<Model, CliError> {
        self.subject.model(&self.names(), values)
    }

    /// Each observation's part of the objective at `values`.
    pub fn parts(&self, values: &[f64]) -> Vec<Part> {
        let model = self.model(values);
        let shared = model.as_ref().map_err(Clone::clone).map(|m| (m, Shared::of(m, &self.observations.features)));
        let mut parts = Vec::new();
        for f in &self.observations.features {
            let mut part = Part {
                label: f.label.clone(),
                model: None,
                observed: Some(f.value),
                tolerance: Some(f.tolerance),
                residuals: vec![PENALTY * f.weight.sqrt()],
                failure: None,
            };
            let value = shared.as_ref().map_err(Clone::clone).and_then(|(m, shared)| features::value(m, f, shared));
            match value.and_then(|v| if v.is_finite() { Ok(v) } else { Err(format!("the model's value is {v}")) }) {
                Ok(v) => {
                    part.model = Some(v);
                    part.residuals = vec![f.weight.sqrt() * (v - f.value) / f.tolerance];
                }
                Err(e) => part.failure = Some(e),
            }
            parts.push(part);
        }
        let records: Vec<Part> = self
            .measured
            .par_iter()
            .map(|m| {
                let count = expected_residuals(m);
                let failed = |e: String| Part {
                    label: m.record.label.clone(),
                    model: None,
                    observed: None,
                    tolerance: None,
                    residuals: vec![PENALTY * m.record.weight.sqrt(); count],
                    failure: Some(e),
                };
                let run = model.as_ref().map_err(Clone::clone).and_then(|model| record::simulate(model, m));
                match run.and_then(|trace| record::residuals(m, &trace)) {
                    Ok(r) if r.iter().any(|x| !x.is_finite()) => failed("the model's run is not finite".into()),
                    Ok(r) if r.len() == count => Part {
                        label: m.record.label.clone(),
                        model: None,
                        observed: None,
                        tolerance: None,
                        residuals: r,
                        failure: None,
                    },
                    Ok(r) => failed(format!("the model's tracks have {} points, the record's {count}", r.len())),
                    Err(e) => failed(e),
                }
            })
            .collect();
        parts.extend(records);
        parts
    }

    /// All residuals at `values`, in the order of [`Problem::parts`].
    pub fn residuals(&self, values: &[f64]) -> Vec<f64> {
        self.parts(values).into_iter().flat_map(|p| p.residuals).collect()
    }

    /// The residuals at each of `points` (values), on the cluster if the
    /// problem has one, on threads otherwise; each logged, in the order of
    /// the points, under the present stage.
    pub fn logged_residuals(&self, points: &[Vec<f64>]) -> Result<Vec<Vec<f64>>, CliError> {
        let residuals = match &self.cluster {
            Some(c) => c.residuals(points)?,
            None => points.par_iter().map(|v| self.residuals(v)).collect(),
        };
        let stage = *self.stage.lock().unwrap_or_else(|e| e.into_inner());
        let mut log = self.log.lock().unwrap_or_else(|e| e.into_inner());
        for (values, r) in points.iter().zip(&residuals) {
            let mut rest = r.as_slice();
            let parts = self
                .part_sizes()
                .into_iter()
                .map(|n| {
                    let (mine, others) = rest.split_at(n.min(rest.len()));
                    rest = others;
                    (mine.iter().map(|x| x * x).sum::<f64>() / n.max(1) as f64).sqrt()
                })
                .collect();
            log.push(Evaluation { stage, values: values.clone(), cost: r.iter().map(|x| x * x).sum(), parts });
        }
        if let Some(bar) = &self.progress {
            let best = log.iter().map(|e| e.cost).fold(f64::INFINITY, f64::min);
            bar.set_message(format!("{} evaluations ({}), best objective {best:.4e}", log.len(), stage.name()));
            bar.tick();
        }
        Ok(residuals)
    }

    /// How many residuals each observation gives, in the order of
    /// [`Problem::parts`]: one a feature, a record's all of its points.
    pub fn part_sizes(&self) -> Vec<usize> {
        let features = self.observations.features.iter().map(|_| 1);
        features.chain(self.measured.iter().map(expected_residuals)).collect()
    }

    /// Sets the stage the next evaluations are logged under.
    pub fn set_stage(&self, stage: Stage) {
        *self.stage.lock().unwrap_or_else(|e| e.into_inner()) = stage;
    }

    /// Every evaluation so far, in order.
    pub fn log(&self) -> Vec<Evaluation> {
        self.log.lock().unwrap_or_else(|e| e.into_inner()).clone()
    }

    /// The best evaluation so far.
    pub fn best(&self) -> Option<Evaluation> {
        self.log().into_iter().min_by(|a, b| a.cost.total_cmp(&b.cost))
    }

    /// The search: the particle swarm over the unit cube, then Nelder–Mead
    /// from its best point; returns the best values found.
    pub fn search(&self) -> Result<Vec<f64>, CliError> {
        let s = self.observations.search;
        let n = self.observations.free.len();
        let argmin = |e: ArgminError| format!("the search failed: {e}");
        if s.iterations > 0 {
            self.set_stage(Stage::Global);
            let rng = rand::rngs::StdRng::seed_from_u64(s.seed);
            let swarm = ParticleSwarm::new((vec![0.0; n], vec![1.0; n]), s.particles).with_rng_generator(rng);
            Executor::new(Objective(self), swarm).configure(|st| st.max_iters(s.iterations)).run().map_err(argmin)?;
        }
        let start = match self.best() {
            Some(b) => b.values.iter().zip(&self.observations.free).map(|(v, f)| f.unit(*v)).collect(),
            None => vec![0.5; n],
        };
        if s.local_iterations > 0 {
            self.set_stage(Stage::Local);
            let simplex = simplex(&start, LOCAL_STEP);
            let local = NelderMead::new(simplex).with_sd_tolerance(LOCAL_TOLERANCE).map_err(argmin)?;
            Executor::new(Objective(self), local)
                .configure(|st| st.max_iters(s.local_iterations))
                .run()
                .map_err(argmin)?;
        }
        let best = self.best().map(|b| b.values).unwrap_or_else(|| self.values(&start));
        Ok(best)
    }
}

/// The count of residuals a record gives: each track point's (two for a
/// vector), or each spectrum bin's.
fn expected_residuals(m: &Measured) -> usize {
    let per = match m.record.quantity {
        Quantity::Vector => 2,
        Quantity::Amplitude => 1,
        Quantity::Spectrum => return m.spectra.iter().map(Vec::len).sum::<usize>().max(1),
    };
    m.tracks.iter().flatten().map(|t| t.vectors.len() * per).sum::<usize>().max(1)
}

/// Size of the local search's first simplex, in the unit cube.
const LOCAL_STEP: f64 = 0.05;

/// The local search stops when the simplex's costs differ by less than this
/// (their sample standard deviation).
const LOCAL_TOLERANCE: f64 = 1e-6;

/// The first simplex: `start` and a step along each axis, inward where the
/// step would leave the cube.
fn simplex(start: &[f64], step: f64) -> Vec<Vec<f64>> {
    let mut out = vec![start.to_vec()];
    for i in 0..start.len() {
        let mut v = start.to_vec();
        v[i] = if v[i] + step <= 1.0 { v[i] + step } else { v[i] - step };
        out.push(v);
    }
    out
}

/// Weight of the penalty on leaving the unit cube, per squared excess.
const OUTSIDE: f64 = 1e6;

/// The objective of the unit cube for argmin: a point outside is evaluated
/// at the nearest point of the cube, with a penalty growing as its squared
/// distance (the simplex search knows no bounds).
struct Objective<'a>(&'a Problem);

impl Objective<'_> {
    /// The objectives at the points `u` of the unit cube (or beyond it).
    fn costs(&self, u: &[&Vec<f64>]) -> Result<Vec<f64>, ArgminError> {
        let inside: Vec<Vec<f64>> = u.iter().map(|u| u.iter().map(|x| x.clamp(0.0, 1.0)).collect()).collect();
        let values: Vec<Vec<f64>> = inside.iter().map(|i| self.0.values(i)).collect();
        let residuals = self.0.logged_residuals(&values).map_err(ArgminError::msg)?;
        Ok(u.iter()
            .zip(&inside)
            .zip(&residuals)
            .map(|((u, i), r)| {
                let excess: f64 = u.iter().zip(i).map(|(a, b)| (a - b).powi(2)).sum();
                r.iter().map(|x| x * x).sum::<f64>() + OUTSIDE * excess
            })
            .collect())
    }
}

impl CostFunction for Objective<'_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, u: &Vec<f64>) -> Result<f64, ArgminError> {
        Ok(self.costs(&[u])?[0])
    }

    /// A swarm iteration's particles at once: on threads or on the cluster.
    fn bulk_cost<P>(&self, params: &[P]) -> Result<Vec<f64>, ArgminError>
    where
        P: std::borrow::Borrow<Vec<f64>> + SyncAlias,
        f64: SendAlias,
        Self: SyncAlias,
    {
        let points: Vec<&Vec<f64>> = params.iter().map(|p| p.borrow()).collect();
        self.costs(&points)
    }
}
