//! What the observations tell of each free parameter at the optimum: the
//! Jacobian of the residuals by central differences in the unit cube (the
//! observations file's step), the
//! linearised covariance `(JᵀJ)⁻¹` (the residuals are already divided by
//! their standard uncertainties), the standard errors and correlations it
//! gives, and the directions of parameter space the residuals do not see
//! (small singular values of J), which name the parameters the fit cannot
//! tell apart.

use nalgebra::{DMatrix, DVector};

use super::super::CliError;
use super::observations::Scale;
use super::problem::{Problem, Stage};

/// A singular value of J below this fraction of the largest marks a
/// direction the observations do not determine.
pub const UNDETERMINED: f64 = 1e-3;

/// Parameters whose estimates correlate beyond this cannot be told apart.
pub const CORRELATED: f64 = 0.999;

/// The sensitivity at the optimum.
#[derive(Clone, Debug)]
pub struct Sensitivity {
    /// The free parameters' names.
    pub names: Vec<String>,
    /// The Jacobian `∂r_i/∂u_j`, residuals by parameters (u: the position in
    /// each parameter's search interval).
    pub jacobian: DMatrix<f64>,
    /// Each parameter's standard error, in its unit (`None` where the
    /// observations do not determine it).
    pub standard_errors: Vec<Option<f64>>,
    /// The correlations of the estimates.
    pub correlations: DMatrix<f64>,
    /// The singular values of J, descending.
    pub singular_values: Vec<f64>,
    /// The directions the observations do not determine: each with its
    /// singular value and the parameters in it, with their weights.
    pub undetermined: Vec<(f64, Vec<(String, f64)>)>,
    /// The pairs that cannot be told apart: names and correlation.
    pub confounded: Vec<(String, String, f64)>,
}

/// The sensitivity of `problem` at `best` (values).
pub fn at(problem: &Problem, best: &[f64]) -> Result<Sensitivity, CliError> {
    problem.set_stage(Stage::Sensitivity);
    let free = &problem.observations.free;
    let n = free.len();
    let u0: Vec<f64> = free.iter().zip(best).map(|(f, v)| f.unit(*v)).collect();
    let step = problem.observations.search.jacobian_step;
    // Each column from two points inside the cube (one-sided at a bound),
    // all 2n evaluated at once.
    let brackets: Vec<(f64, f64)> = (0..n).map(|j| ((u0[j] - step).max(0.0), (u0[j] + step).min(1.0))).collect();
    let points: Vec<Vec<f64>> = (0..n)
        .flat_map(|j| {
            let at = |x: f64| {
                let mut u = u0.clone();
                u[j] = x;
                problem.values(&u)
            };
            [at(brackets[j].0), at(brackets[j].1)]
        })
        .collect();
    let r = problem.logged_residuals(&points)?;
    let columns: Vec<Vec<f64>> = (0..n)
        .map(|j| {
            let (lo, hi) = brackets[j];
            r[2 * j].iter().zip(&r[2 * j + 1]).map(|(a, b)| (b - a) / (hi - lo)).collect()
        })
        .collect();
    let m = columns.first().map_or(0, Vec::len);
    let jacobian = DMatrix::from_fn(m, n, |i, j| columns[j][i]);
    let svd = jacobian.clone().svd(true, true);
    let mut order: Vec<usize> = (0..svd.singular_values.len()).collect();
    order.sort_by(|&a, &b| svd.singular_values[b].total_cmp(&svd.singular_values[a]));
    let singular_values: Vec<f64> = order.iter().map(|&k| svd.singular_values[k]).collect();
    let largest = singular_values.first().copied().unwrap_or(0.0);
    let v_t = svd.v_t.as_ref().expect("asked for V");
    let names: Vec<String> = free.iter().map(|f| f.name.clone()).collect();
    let mut undetermined = Vec::new();
    for &k in &order {
        let s = svd.singular_values[k];
        if largest == 0.0 || s < UNDETERMINED * largest {
            let row = v_t.row(k);
            let mut members: Vec<(String, f64)> =
                (0..n).filter(|&j| row[j].abs() > 0.1).map(|j| (names[j].clone(), row[j])).collect();
            members.sort_by(|a, b| b.1.abs().total_cmp(&a.1.abs()));
            undetermined.push((s, members));
        }
    }
    // (JᵀJ)⁺ from the SVD: V Σ⁻² Vᵀ over the determined directions.
    let mut cov = DMatrix::zeros(n, n);
    for &k in &order {
        let s = svd.singular_values[k];
        if largest > 0.0 && s >= UNDETERMINED * largest {
            let v = DVector::from_iterator(n, v_t.row(k).iter().copied());
            cov += &v * v.transpose() / (s * s);
        }
    }
    // The correlations of the full (JᵀJ)⁻¹ where it exists, so that two
    // parameters the observations see only together show it.
    let full = (jacobian.transpose() * &jacobian).try_inverse().filter(|c| c.iter().all(|x| x.is_finite()));
    let c = full.as_ref().unwrap_or(&cov);
    let correlations = DMatrix::from_fn(n, n, |i, j| {
        let d = (c[(i, i)] * c[(j, j)]).sqrt();
        if i == j {
            1.0
        } else if d > 0.0 {
            (c[(i, j)] / d).clamp(-1.0, 1.0)
        } else {
            0.0
        }
    });
    let in_undetermined = |j: usize| undetermined.iter().any(|(_, m)| m.iter().any(|(name, _)| *name == names[j]));
    let standard_errors = (0..n)
        .map(|j| {
            if in_undetermined(j) {
                return None;
            }
            let su = cov[(j, j)].sqrt();
            let f = &free[j];
            Some(match f.scale {
                Scale::Linear => su * (f.upper - f.lower),
                Scale::Log => su * best[j] * (f.upper / f.lower).ln(),
            })
        })
        .collect();
    let mut confounded = Vec::new();
    for i in 0..n {
        for j in i + 1..n {
            if correlations[(i, j)].abs() > CORRELATED {
                confounded.push((names[i].clone(), names[j].clone(), correlations[(i, j)]));
            }
        }
    }
    Ok(Sensitivity { names, jacobian, standard_errors, correlations, singular_values, undetermined, confounded })
}
