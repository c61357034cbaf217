//! The fit's evaluations on a Dask cluster (`--scheduler ADDR`): a bundle of
//! this binary and the fit's files, and the helper `dask_fit.py` that ships
//! it to every worker and runs each point of a batch as a task there
//! (`rotorbed fit-residuals`). The residuals cross as text, every bit kept,
//! so a fit on a cluster is the fit on threads, evaluation for evaluation.

use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, ChildStdout, Command, Stdio};
use std::sync::Mutex;

use super::super::CliError;

/// The helper's source, written into the bundle.
const HELPER: &str = include_str!("dask_fit.py");

/// Where the fit runs its evaluations.
pub struct Cluster {
    bundle: PathBuf,
    process: Mutex<Helper>,
    /// Workers the cluster had when the fit started.
    pub workers: usize,
}

struct Helper {
    child: Child,
    stdin: Option<ChildStdin>,
    stdout: BufReader<ChildStdout>,
}

/// The files a fit needs on a worker.
pub struct Files<'a> {
    /// The observations file.
    pub observations: &'a Path,
    /// Its records' files, in order.
    pub records: Vec<PathBuf>,
    /// The rotor file's text (a ROSS file imported), if any.
    pub rotor: Option<String>,
    /// The parameter file, if any.
    pub params: Option<&'a Path>,
}

fn io(what: &str) -> impl Fn(std::io::Error) -> CliError + '_ {
    move |e| format!("--scheduler: {what}: {e}")
}

impl Cluster {
    /// Bundles the binary and `files`, starts the helper with `python` on
    /// the scheduler `address` (`local`: a LocalCluster of two workers), and
    /// waits until the workers have the bundle.
    pub fn start(address: &str, python: &Path, files: &Files) -> Result<Self, CliError> {
        let bundle = std::env::temp_dir().join(format!("rotorbed-fit-bundle-{}", std::process::id()));
        std::fs::create_dir_all(&bundle).map_err(io("cannot create the bundle"))?;
        let exe = std::env::current_exe().map_err(io("cannot find this binary"))?;
        std::fs::copy(&exe, bundle.join("rotorbed")).map_err(io("cannot copy this binary"))?;
        let mut obs: toml_edit::DocumentMut = std::fs::read_to_string(files.observations)
            .map_err(io("cannot read the observations"))?
            .parse()
            .map_err(|e| format!("observations: {e}"))?;
        if let Some(records) = obs.get_mut("record").and_then(|r| r.as_array_of_tables_mut()) {
            for (i, (table, path)) in records.iter_mut().zip(&files.records).enumerate() {
                let name = format!("record{i}.csv");
                std::fs::copy(path, bundle.join(&name)).map_err(io("cannot copy a record"))?;
                table["file"] = toml_edit::value(name);
            }
        }
        std::fs::write(bundle.join("obs.toml"), obs.to_string()).map_err(io("cannot write the bundle"))?;
        let mut arguments = vec!["--observations".to_string(), "obs.toml".into(), "--threads".into(), "1".into()];
        if let Some(text) = &files.rotor {
            std::fs::write(bundle.join("rotor.toml"), text).map_err(io("cannot write the bundle"))?;
            arguments.extend(["--rotor".into(), "rotor.toml".into()]);
        }
        if let Some(p) = files.params {
            std::fs::copy(p, bundle.join("params.toml")).map_err(io("cannot copy the parameter file"))?;
            arguments.extend(["--params".into(), "params.toml".into()]);
        }
        let helper = bundle.join("dask_fit.py");
        std::fs::write(&helper, HELPER).map_err(io("cannot write the helper"))?;
        let arguments = serde_json::to_string(&arguments).map_err(|e| e.to_string())?;
        let mut child = Command::new(python)
            .arg(&helper)
            .args(["--scheduler", address, "--bundle"])
            .arg(&bundle)
            .args(["--arguments", &arguments])
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .map_err(|e| format!("--scheduler: cannot start {} (--python): {e}", python.display()))?;
        let stdin = child.stdin.take();
        let stdout = BufReader::new(child.stdout.take().expect("piped"));
        let mut helper = Helper { child, stdin, stdout };
        let ready = helper.answer()?;
        let workers = ready
            .get("ready")
            .and_then(serde_json::Value::as_u64)
            .ok_or_else(|| format!("--scheduler: the helper did not start: {ready}"))? as usize;
        if workers == 0 {
            return Err(format!("--scheduler {address}: the cluster has no workers"));
        }
        Ok(Self { bundle, process: Mutex::new(helper), workers })
    }

    /// The residuals at each of `points` (values), from the workers.
    pub fn residuals(&self, points: &[Vec<f64>]) -> Result<Vec<Vec<f64>>, CliError> {
        let text: Vec<Vec<String>> = points.iter().map(|p| p.iter().map(|v| format!("{v:e}")).collect()).collect();
        let request = serde_json::json!({ "points": text }).to_string();
        let mut helper = self.process.lock().unwrap_or_else(|e| e.into_inner());
        let stdin = helper.stdin.as_mut().ok_or("--scheduler: the helper is closed")?;
        writeln!(stdin, "{request}").and_then(|_| stdin.flush()).map_err(io("cannot reach the helper"))?;
        let answer = helper.answer()?;
        if let Some(e) = answer.get("error") {
            return Err(format!("--scheduler: a worker failed: {}", e.as_str().unwrap_or_default()));
        }
        let rows = answer
            .get("residuals")
            .and_then(serde_json::Value::as_array)
            .ok_or_else(|| format!("--scheduler: the helper answered {answer}"))?;
        rows.iter()
            .map(|row| {
                let row = row.as_str().ok_or("--scheduler: residuals are not text")?;
                parse_residuals(row)
            })
            .collect()
    }
}

/// Residuals as `fit-residuals` prints them: comma separated, `{:e}`.
pub fn format_residuals(r: &[f64]) -> String {
    r.iter().map(|x| format!("{x:e}")).collect::<Vec<_>>().join(",")
}

/// The inverse of [`format_residuals`], bit for bit.
pub fn parse_residuals(text: &str) -> Result<Vec<f64>, CliError> {
    text.split(',')
        .map(|v| v.trim().parse::<f64>().map_err(|_| format!("--scheduler: `{v}` is not a residual")))
        .collect()
}

impl Helper {
    fn answer(&mut self) -> Result<serde_json::Value, CliError> {
        let mut line = String::new();
        let n = self.stdout.read_line(&mut line).map_err(io("cannot read the helper"))?;
        if n == 0 {
            let status = self.child.wait().map(|s| s.to_string()).unwrap_or_default();
            return Err(format!("--scheduler: the helper stopped ({status}); its messages are above"));
        }
        serde_json::from_str(&line).map_err(|e| format!("--scheduler: the helper wrote `{}`: {e}", line.trim()))
    }
}

impl Drop for Cluster {
    fn drop(&mut self) {
        let helper = self.process.get_mut().unwrap_or_else(|e| e.into_inner());
        helper.stdin.take();
        let _ = helper.child.wait();
        let _ = std::fs::remove_dir_all(&self.bundle);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn residuals_cross_as_text_bit_for_bit() {
        let r = [0.1 + 0.2, -1.0 / 3.0, 6.02214076e23, f64::MIN_POSITIVE, -0.0, 1e-310];
        let back = parse_residuals(&format_residuals(&r)).unwrap();
        assert!(r.iter().zip(&back).all(|(a, b)| a.to_bits() == b.to_bits()), "{back:?}");
    }
}
