//! `gpme sweep SPEC.toml` and `gpme sweep merge DIR...`: the cases of a spec (or of one shard of
//! it) in parallel on rayon's threads, a progress bar on a terminal, and the outputs written all
//! or none; shard outputs joined into the result of the whole spec.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;

use crate::output::place;
use crate::sweep::figures;
use crate::sweep::results::{merge, shard_ids, Results};
use crate::sweep::run::Plan;
use crate::sweep::spec::Spec;
use crate::{fail, ToolError};

/// What `gpme sweep` takes.
#[derive(Clone, Debug)]
pub struct SweepArgs {
    pub spec: String,
    pub out: String,
    /// Threads; `None`: every core.
    pub jobs: Option<usize>,
    /// `(k, n)`: the cases with `id mod n = k`.
    pub shard: Option<(usize, usize)>,
    /// Keep each case's CSV in `OUT/runs/case_ID.csv`.
    pub save_runs: bool,
    /// Draw a progress bar (on a terminal only).
    pub progress: bool,
}

fn bar(n: usize, enabled: bool) -> ProgressBar {
    if !enabled {
        return ProgressBar::hidden();
    }
    let style = ProgressStyle::with_template("  [{bar:30}] {pos}/{len} cases, {msg}, ETA {eta}")
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("#> ");
    ProgressBar::new(n as u64).with_style(style)
}

/// Runs the sweep and writes its folder; returns its results and the files written.
pub fn sweep(args: &SweepArgs) -> Result<(Results, Vec<PathBuf>), ToolError> {
    if args.jobs == Some(0) {
        return fail("--jobs 0: give at least one thread");
    }
    let spec = Spec::read(&args.spec)?;
    let mut plan = Plan::new(spec)?;
    let total = plan.spec.cases();
    let ids = shard_ids(total, args.shard);
    let jobs = args.jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|e| ToolError(format!("cannot start {jobs} threads: {e}")))?;
    let out = Path::new(&args.out);
    let mut results = None;
    let files = place(out, |staging| {
        let mut files = Vec::new();
        if args.save_runs {
            let runs = staging.join("runs");
            std::fs::create_dir_all(&runs)
                .map_err(|e| ToolError(format!("cannot create `{}`: {e}", runs.display())))?;
            plan.save_runs = Some(runs.clone());
            files.push(runs);
        }
        let progress = bar(ids.len(), args.progress && std::io::stderr().is_terminal());
        let (infeasible, failed) = (AtomicUsize::new(0), AtomicUsize::new(0));
        let start = Instant::now();
        let column = |name: &str| plan.layout.columns.iter().position(|c| c.name == name).unwrap_or(0);
        let (feasible, outcome) = (column("feasible"), column("outcome"));
        let rows = pool.install(|| {
            ids.par_iter()
                .map(|&id| {
                    let row = plan.run_case(id)?;
                    if row[feasible] != "true" {
                        infeasible.fetch_add(1, Ordering::Relaxed);
                    }
                    if row[outcome] == "failed" {
                        failed.fetch_add(1, Ordering::Relaxed);
                    }
                    progress.set_message(format!(
                        "{} not feasible ({} failed to run)",
                        infeasible.load(Ordering::Relaxed),
                        failed.load(Ordering::Relaxed)
                    ));
                    progress.inc(1);
                    Ok(row)
                })
                .collect::<Result<Vec<_>, ToolError>>()
        });
        progress.finish_and_clear();
        let r = Results {
            spec: serde_json::to_value(&plan.spec).map_err(|e| ToolError(e.to_string()))?,
            digest: plan.spec.digest(),
            layout: plan.layout.clone(),
            total,
            shard: args.shard,
            rows: rows?,
            wall_s: start.elapsed().as_secs_f64(),
            jobs,
        };
        files.extend(write(&r, staging)?);
        results = Some(r);
        Ok(files)
    })?;
    let results = results.ok_or_else(|| ToolError("the sweep produced no results".into()))?;
    Ok((results, files))
}

/// results.csv, the figures and summary.json into `dir`.
fn write(r: &Results, dir: &Path) -> Result<Vec<PathBuf>, ToolError> {
    let io = |p: &Path, e: std::io::Error| ToolError(format!("cannot write `{}`: {e}", p.display()));
    let csv = dir.join("results.csv");
    std::fs::write(&csv, r.csv()?).map_err(|e| io(&csv, e))?;
    // A shard draws no figure: its grid has holes; the merged result draws them.
    let figures = if r.shard.is_none() { figures::draw(r, dir).map_err(ToolError)? } else { vec![] };
    let summary = dir.join("summary.json");
    let text = serde_json::to_string_pretty(&r.summary(&figures)).map_err(|e| ToolError(e.to_string()))?;
    std::fs::write(&summary, text + "\n").map_err(|e| io(&summary, e))?;
    let mut files = vec![csv, summary];
    files.extend(figures.iter().map(|f| dir.join(f)));
    Ok(files)
}

/// `gpme sweep merge DIR... --out DIR`.
pub fn merge_dirs(dirs: &[String], out: &str) -> Result<(Results, Vec<PathBuf>), ToolError> {
    let parts =
        dirs.iter().map(|d| Ok((d.clone(), Results::read(Path::new(d))?))).collect::<Result<Vec<_>, ToolError>>()?;
    let merged = merge(parts)?;
    let files = place(Path::new(out), |staging| write(&merged, staging))?;
    Ok((merged, files))
}

/// The lines printed after a sweep or a merge.
pub fn report(r: &Results, out: &str, files: usize) -> String {
    let s = r.summary(&[]);
    let mut text = format!(
        "{}: {} of {} cases{}: {} feasible, {} infeasible, {} stopped early, {} failed to run\n",
        r.layout.model,
        r.rows.len(),
        r.total,
        r.shard.map_or(String::new(), |(k, n)| format!(" (shard {k}/{n})")),
        s["feasible"],
        s["infeasible"],
        s["stopped"],
        s["failed"]
    );
    if let Some(first) = s["first_exceeded"].as_object().filter(|m| !m.is_empty()) {
        let mut counts: Vec<(&String, u64)> = first.iter().map(|(k, v)| (k, v.as_u64().unwrap_or(0))).collect();
        counts.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(b.0)));
        let parts: Vec<String> = counts.iter().map(|(k, n)| format!("{k} ({n})")).collect();
        text += &format!("limit exceeded first: {}\n", parts.join(", "));
    }
    if let Some(ranges) = s["feasible_range"].as_object() {
        for (axis, range) in ranges {
            match range.as_array() {
                Some(lh) => text += &format!("feasible {axis}: {} to {}\n", lh[0], lh[1]),
                None => text += &format!("feasible {axis}: none\n"),
            }
        }
    }
    let rate = if r.wall_s > 0.0 { r.rows.len() as f64 / r.wall_s } else { 0.0 };
    text += &format!("wrote {files} files to {out}; {:.2} s on {} thread(s), {rate:.1} cases/s\n", r.wall_s, r.jobs);
    text
}
