//! Packaging an FMU: the archive's bytes from its entries, and the
//! reference results (fmi-ls-ref) of a model run on its reference
//! experiment. Used by `cargo xtask fmu` and `rotorbed fmu` (feature
//! `package`: the shared libraries do not link the archive writer).

use std::io::Write;

use crate::description::{escape, real_text};
use crate::model::{Kind, Model};

/// The archive of `entries` (name, bytes), with a fixed time stamp and
/// mode: its bytes are its contents'.
pub fn zip(entries: &[(String, Vec<u8>)]) -> Result<Vec<u8>, String> {
    let mut zip = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default())
        .unix_permissions(0o644);
    for (name, data) in entries {
        zip.start_file(name.as_str(), options).map_err(|e| format!("zip: {e}"))?;
        zip.write_all(data).map_err(|e| format!("zip: {e}"))?;
    }
    Ok(zip.finish().map_err(|e| format!("zip: {e}"))?.into_inner())
}

/// Reference results of the FMI layered standard fmi-ls-ref.
pub struct Reference {
    /// `fmi-ls-manifest.xml`.
    pub manifest: String,
    /// `<id>_in.csv`.
    pub input: String,
    /// `<id>_ref.csv`.
    pub output: String,
    /// `documentation/fmi-ls-ref.html`.
    pub documentation: String,
}

impl Reference {
    /// Its archive entries.
    pub fn entries(self, identifier: &str) -> Vec<(String, Vec<u8>)> {
        let ls = "extra/org.fmi-standard.fmi-ls-ref";
        vec![
            ("documentation/fmi-ls-ref.html".into(), self.documentation.into_bytes()),
            (format!("{ls}/fmi-ls-manifest.xml"), self.manifest.into_bytes()),
            (format!("{ls}/{identifier}_in.csv"), self.input.into_bytes()),
            (format!("{ls}/{identifier}_ref.csv"), self.output.into_bytes()),
        ]
    }
}

/// The model run on its reference experiment (`ModelInfo::reference`):
/// built at its start values, the inputs held, stepped from communication
/// point to communication point of the grid `k·step`; the outputs at every
/// point, written so that they read back to the same bits.
pub fn reference<M: Model>(def: &'static M::Definition) -> Result<Reference, String> {
    let r = &M::INFO.reference;
    let vars = M::variables(def);
    let mut inputs = M::default_inputs();
    let mut rates = inputs;
    for v in vars {
        if let Kind::RealInput { set, .. } = &v.kind {
            set(&mut rates, 0.0);
        }
    }
    for (name, value) in r.inputs {
        let v = vars.iter().find(|v| v.name == *name).ok_or_else(|| format!("no input `{name}`"))?;
        let Kind::RealInput { set, .. } = &v.kind else { return Err(format!("`{name}` is not a Real input")) };
        set(&mut inputs, *value);
    }
    let mut model = M::new(def, &M::default_parameters(def))?;
    let outputs: Vec<_> =
        vars.iter().filter(|v| matches!(v.kind, Kind::RealOutput { .. } | Kind::BooleanOutput { .. })).collect();
    let header: Vec<&str> = std::iter::once("time").chain(outputs.iter().map(|v| v.name)).collect();
    let mut out = header.join(",") + "\n";
    // Communication points on the grid t_k = k·step, each step from one to
    // the next (as an importer on that grid steps).
    let n = (r.stop / r.step).round() as usize;
    let grid = |k: usize| k as f64 * r.step;
    for k in 0..=n {
        if k > 0 {
            let h = grid(k) - grid(k - 1);
            model.step(h, &inputs, &rates).map_err(|e| format!("reference run: {e:?}"))?;
        }
        let mut row = vec![real_text(grid(k))];
        for v in &outputs {
            row.push(match &v.kind {
                Kind::RealOutput { get, .. } => real_text(get(&model)),
                Kind::BooleanOutput { get } => (get(&model) as u8).to_string(),
                _ => unreachable!(),
            });
        }
        out += &(row.join(",") + "\n");
    }
    let names: Vec<&str> = std::iter::once("time").chain(r.inputs.iter().map(|(n, _)| *n)).collect();
    let mut input = names.join(",") + "\n";
    for t in [0.0, r.stop] {
        let row: Vec<String> =
            std::iter::once(real_text(t)).chain(r.inputs.iter().map(|(_, v)| real_text(*v))).collect();
        input += &(row.join(",") + "\n");
    }
    let id = M::INFO.identifier;
    let manifest = format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiReferences
    xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
    xmlns:fmi-ls="http://fmi-standard.org/fmi-ls-manifest"
    fmi-ls:fmi-ls-name="org.fmi-standard.fmi-ls-ref"
    fmi-ls:fmi-ls-version="1.0.0-rc.1"
    fmi-ls:fmi-ls-description="Layered Standard providing reference stimuli and results for an FMU.">
    <Experiment name="reference" description="{}" startTime="0.0" stopTime="{}" stepSize="{}">
        <Stimuli source="{id}_in.csv"/>
        <References source="{id}_ref.csv"/>
    </Experiment>
</fmiReferences>
"#,
        escape(r.description),
        real_text(r.stop),
        real_text(r.step)
    );
    let documentation = format!(
        r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{id}: reference results</title></head><body>
<h1>Reference results (fmi-ls-ref)</h1>
<p>{}</p>
<p><code>extra/org.fmi-standard.fmi-ls-ref/{id}_in.csv</code> holds the inputs (constant: any importer, holding or
interpolating, sets the same values), <code>{id}_ref.csv</code> the outputs at every communication point of
{} s from 0 to {} s with all parameters at their start values, computed by the model itself when the FMU was built.
Numbers are written so that they read back to the same doubles: an importer that sets the inputs at each
communication point t<sub>k</sub> = k&#183;{} s and steps from t<sub>k</sub> to t<sub>k+1</sub> (step size
t<sub>k+1</sub> &#8722; t<sub>k</sub>, as fmpy does) reproduces them bit for bit; one that adds a constant step
size to its time differs in the last digits.</p>
</body></html>
"#,
        escape(r.description),
        real_text(r.step),
        real_text(r.stop),
        real_text(r.step)
    );
    Ok(Reference { manifest, input, output: out, documentation })
}
