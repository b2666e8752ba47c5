//! `airbag dakota` and `airbag eval`: the workbench as the simulation code of other study
//! tools (Dakota's fork/system and batch interfaces; SALib's command line and OpenMDAO's
//! `ExternalCodeComp`, which exchange whitespace matrices).
//!
//! Inputs are parameter paths (`payload.mass_kg`, `bags[*].vents[lid].open_pressure_pa`, ...;
//! every selected field is set to the value); responses are keys of the output table
//! (`peak_g`, `work_j`, `dri`, `bags[main].peak_pressure_pa`, `checks[max_g].value`, ...;
//! `airbag outputs` lists them), read from each run through the table's getters.

use crate::failure::Failure;
use crate::input::read_design;
use airbag_core::document::io;
use airbag_core::document::param::{ParamPath, Split, set};
use airbag_core::run::outputs;
use airbag_core::{Design, Run};
use rayon::prelude::*;
use std::path::PathBuf;

/// Arguments of `airbag dakota`.
#[derive(clap::Args)]
pub struct DakotaArgs {
    /// The base design.
    pub design: String,
    /// Dakota's parameters file (standard or APREPRO format; several evaluations for
    /// `interface batch`).
    pub params: PathBuf,
    /// The results file to write.
    pub results: PathBuf,
}

/// Arguments of `airbag eval`.
#[derive(clap::Args)]
pub struct EvalArgs {
    /// The base design.
    pub design: String,
    /// Whitespace matrix, one row per evaluation, one column per parameter (`#` comments).
    #[arg(long, value_name = "X.txt")]
    pub input: PathBuf,
    /// Where to write the responses, one row per input row (`nan` for a failed row, and for
    /// a response the run has no value of).
    #[arg(long, value_name = "Y.txt")]
    pub output: PathBuf,
    /// The input columns' parameter paths, comma separated.
    #[arg(long, value_delimiter = ',', required = true)]
    pub parameters: Vec<String>,
    /// The output columns: keys of the output table (`airbag outputs`), comma separated.
    #[arg(long, value_delimiter = ',', required = true)]
    pub responses: Vec<String>,
}

/// One evaluation of a Dakota parameters file.
#[derive(Clone, Debug, PartialEq)]
pub struct DakotaEval {
    /// `(descriptor, value)` of every variable.
    pub variables: Vec<(String, f64)>,
    /// `(descriptor, active-set value)` of every response (bit 1: value wanted).
    pub responses: Vec<(String, u32)>,
}

fn bad(path: &str, line: usize, what: impl std::fmt::Display) -> Failure {
    Failure::usage(format!("{path}:{line}: {what}"))
}

/// Parses a Dakota parameters file: standard format (`N variables`, `value descriptor`
/// lines, `M functions`, `asv ASV_i:descriptor` lines, then derivative variables, analysis
/// components and the evaluation id) or APREPRO (`{ DAKOTA_VARS = N }`, `{ descriptor = value }`,
/// `{ DAKOTA_FNS = M }`, `{ ASV_i:descriptor = asv }`, ...); several evaluations one after
/// another for `interface batch`.
pub fn parse_params(text: &str, path: &str) -> Result<Vec<DakotaEval>, Failure> {
    // Each line as (value, tag): standard `VALUE TAG`, APREPRO `{ TAG = VALUE }`.
    let mut lines = Vec::new();
    for (n, raw) in text.lines().enumerate() {
        let l = raw.trim();
        if l.is_empty() {
            continue;
        }
        let (value, tag) = if let Some(inner) = l.strip_prefix('{') {
            let inner = inner
                .strip_suffix('}')
                .ok_or_else(|| bad(path, n + 1, "unclosed {"))?;
            let (tag, value) = inner
                .split_once('=')
                .ok_or_else(|| bad(path, n + 1, "expected { TAG = VALUE }"))?;
            (value.trim().to_owned(), tag.trim().to_owned())
        } else {
            let mut it = l.split_whitespace();
            let value = it.next().unwrap_or_default().to_owned();
            let tag = it.collect::<Vec<_>>().join(" ");
            (value, tag)
        };
        lines.push((n + 1, value, tag));
    }
    let mut evals = Vec::new();
    let mut i = 0;
    let count = |i: usize, want: &[&str]| -> Result<usize, Failure> {
        let (n, v, t) = &lines[i];
        if !want.contains(&t.as_str()) {
            return Err(bad(
                path,
                *n,
                format!("expected `{}`, found `{t}`", want[0]),
            ));
        }
        v.parse::<usize>()
            .map_err(|_| bad(path, *n, format!("`{v}` is not a count")))
    };
    while i < lines.len() {
        let nv = count(i, &["variables", "DAKOTA_VARS"])?;
        i += 1;
        let mut variables = Vec::new();
        for _ in 0..nv {
            let (n, v, t) = lines
                .get(i)
                .ok_or_else(|| bad(path, 0, "file ends in the variables"))?;
            let x: f64 = v
                .parse()
                .map_err(|_| bad(path, *n, format!("`{v}` is not a number (variable {t})")))?;
            variables.push((t.clone(), x));
            i += 1;
        }
        let nf = count(i, &["functions", "DAKOTA_FNS"])?;
        i += 1;
        let mut responses = Vec::new();
        for _ in 0..nf {
            let (n, v, t) = lines
                .get(i)
                .ok_or_else(|| bad(path, 0, "file ends in the functions"))?;
            let asv: u32 = v
                .parse()
                .map_err(|_| bad(path, *n, format!("`{v}` is not an active-set value")))?;
            let name = t.split_once(':').map_or(t.as_str(), |(_, d)| d).to_owned();
            responses.push((name, asv));
            i += 1;
        }
        // Derivative variables and analysis components: counted blocks, skipped; then the
        // evaluation id (and, in newer Dakota, metadata), up to the next `variables`.
        while i < lines.len() && !matches!(lines[i].2.as_str(), "variables" | "DAKOTA_VARS") {
            i += 1;
        }
        evals.push(DakotaEval {
            variables,
            responses,
        });
    }
    if evals.is_empty() {
        return Err(Failure::usage(format!("{path}: no evaluations")));
    }
    Ok(evals)
}

/// Runs `base` with `values` at `paths` (with the DRI check when the design sets its
/// criterion), or `None` for an invalid design or a failed run.
fn evaluate(base: &Design, paths: &[ParamPath], values: &[f64]) -> Option<Run> {
    let mut d = base.clone();
    for (p, v) in paths.iter().zip(values) {
        set(&mut d, p, *v, Split::Each);
    }
    d.validate().ok()?;
    let mut run = airbag_core::simulate(&d).ok()?;
    airbag_core::sizing::crew::append_dri_check(&d, &mut run);
    Some(run)
}

fn parse_paths(names: &[String]) -> Result<Vec<ParamPath>, Failure> {
    names
        .iter()
        .map(|n| ParamPath::parse(n).map_err(|e| Failure::usage(e.to_string())))
        .collect()
}

/// The responses' outputs, or a usage error for a key that names none, or one of the
/// rigid-body landing model asked of a design without a `landing` section.
fn parse_responses<'a>(
    base: &Design,
    keys: impl IntoIterator<Item = &'a String>,
) -> Result<Vec<outputs::Query>, Failure> {
    keys.into_iter()
        .map(|k| {
            let q = outputs::parse(k).map_err(|e| {
                let known: Vec<String> = outputs::TABLE.iter().map(|o| o.generic_key()).collect();
                Failure::usage(format!("response {e}; known: {}", known.join(", ")))
            })?;
            if q.output.landing_only() && base.landing.is_none() {
                return Err(Failure::usage(format!(
                    "response `{k}` is an output of the rigid-body landing model and this \
                     design has no `landing` section"
                )));
            }
            Ok(q)
        })
        .collect()
}

/// The results file of one evaluation: `value descriptor` per response whose active-set value
/// asks for the value (bit 1), or `fail` when the design is invalid, the run fails or a
/// response has no value in the run (a vent that never opened has no burst time).
fn results_block(base: &Design, e: &DakotaEval) -> Result<String, Failure> {
    let paths = parse_paths(&e.variables.iter().map(|v| v.0.clone()).collect::<Vec<_>>())?;
    let queries = parse_responses(base, e.responses.iter().map(|r| &r.0))?;
    if let Some((name, _)) = e.responses.iter().find(|(_, asv)| asv & 6 != 0) {
        return Err(Failure::usage(format!(
            "response {name}: gradients and Hessians are not provided (use numerical_gradients)"
        )));
    }
    let values: Vec<f64> = e.variables.iter().map(|v| v.1).collect();
    let Some(run) = evaluate(base, &paths, &values) else {
        return Ok("fail\n".into());
    };
    let mut out = String::new();
    for ((name, asv), q) in e.responses.iter().zip(&queries) {
        if asv & 1 != 0 {
            let Some(v) = q.value_of(&run) else {
                return Ok("fail\n".into());
            };
            out.push_str(&format!("{v:.17e} {name}\n"));
        }
    }
    Ok(out)
}

/// `airbag dakota DESIGN PARAMS RESULTS`.
pub fn run_dakota(args: DakotaArgs) -> Result<(), Failure> {
    let base = read_design(&args.design)?;
    let text = std::fs::read_to_string(&args.params)
        .map_err(|e| Failure::usage(format!("cannot read {}: {e}", args.params.display())))?;
    let evals = parse_params(&text, &args.params.display().to_string())?;
    let blocks: Vec<Result<String, Failure>> =
        evals.par_iter().map(|e| results_block(&base, e)).collect();
    let mut out = String::new();
    for (k, b) in blocks.into_iter().enumerate() {
        if k > 0 {
            // Batch results: evaluations separated by a line starting with `#`.
            out.push_str("#\n");
        }
        out.push_str(&b?);
    }
    io::write_atomic(&args.results, out.as_bytes())
        .map_err(|e| Failure::invalid(vec![e.to_string()]))
}

/// `airbag eval DESIGN --input X --output Y --parameters ... --responses ...`.
pub fn run_eval(args: EvalArgs) -> Result<(), Failure> {
    let base = read_design(&args.design)?;
    let paths = parse_paths(&args.parameters)?;
    let name = args.input.display().to_string();
    let text = std::fs::read_to_string(&args.input)
        .map_err(|e| Failure::usage(format!("cannot read {name}: {e}")))?;
    let mut rows = Vec::new();
    for (n, l) in text.lines().enumerate() {
        let l = l.trim();
        if l.is_empty() || l.starts_with('#') {
            continue;
        }
        let row: Vec<f64> = l
            .split_whitespace()
            .map(|x| {
                x.parse()
                    .map_err(|_| bad(&name, n + 1, format!("`{x}` is not a number")))
            })
            .collect::<Result<_, _>>()?;
        if row.len() != paths.len() {
            return Err(bad(
                &name,
                n + 1,
                format!("{} columns, {} parameters", row.len(), paths.len()),
            ));
        }
        rows.push(row);
    }
    let queries = parse_responses(&base, &args.responses)?;
    let results: Vec<Vec<Option<f64>>> = rows
        .par_iter()
        .map(|r| match evaluate(&base, &paths, r) {
            Some(run) => queries.iter().map(|q| q.value_of(&run)).collect(),
            None => vec![None; queries.len()],
        })
        .collect();
    let mut out = String::new();
    for r in &results {
        let line: Vec<String> = r
            .iter()
            .map(|v| v.map_or("nan".to_owned(), |v| format!("{v:.17e}")))
            .collect();
        out.push_str(&line.join(" "));
        out.push('\n');
    }
    io::write_atomic(&args.output, out.as_bytes())
        .map_err(|e| Failure::invalid(vec![e.to_string()]))
}
