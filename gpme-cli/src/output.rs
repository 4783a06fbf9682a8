//! Writing a study: every file first into a staging folder inside the output folder, then
//! renamed into place, so that a failure leaves no partial file behind.

use std::path::{Path, PathBuf};

use rayon::prelude::*;

use crate::report::Study;
use crate::trajectory::Trajectory;
use crate::{fail, ToolError};

/// Writes an output folder all or none: `write` puts every file (or folder) into a staging folder
/// inside `out` and returns their paths; they are then renamed into place, and on any failure
/// what was placed is taken back, so no partial output is left behind.
pub fn place(
    out: &Path,
    write: impl FnOnce(&Path) -> Result<Vec<PathBuf>, ToolError>,
) -> Result<Vec<PathBuf>, ToolError> {
    std::fs::create_dir_all(out)
        .map_err(|e| ToolError(format!("cannot create output folder `{}`: {e}", out.display())))?;
    let staging = out.join(format!(".gpme-staging-{}", std::process::id()));
    std::fs::create_dir_all(&staging)
        .map_err(|e| ToolError(format!("cannot write into output folder `{}`: {e}", out.display())))?;
    let files = match write(&staging) {
        Ok(files) => files,
        Err(e) => {
            let _ = std::fs::remove_dir_all(&staging);
            return Err(e);
        }
    };
    let names: Vec<_> = files.iter().map(|f| f.file_name().unwrap_or_default()).collect();
    if let Some(k) = (1..names.len()).find(|&k| names[..k].contains(&names[k])) {
        let _ = std::fs::remove_dir_all(&staging);
        return fail(format!("two outputs are named `{}`: nothing was written", names[k].to_string_lossy()));
    }
    let mut placed: Vec<PathBuf> = Vec::new();
    for (f, name) in files.iter().zip(&names) {
        let dest = out.join(name);
        // A folder of outputs (a sweep's `runs/`) replaces the one an earlier run left.
        if f.is_dir() && dest.is_dir() {
            let _ = std::fs::remove_dir_all(&dest);
        }
        if let Err(e) = std::fs::rename(f, &dest) {
            // Take back what this run already placed, so that no partial output is left.
            for p in &placed {
                let _ = if p.is_dir() { std::fs::remove_dir_all(p) } else { std::fs::remove_file(p) };
            }
            let _ = std::fs::remove_dir_all(&staging);
            return fail(format!("cannot move `{}` into place: {e}", dest.display()));
        }
        placed.push(dest);
    }
    let _ = std::fs::remove_dir_all(&staging);
    Ok(placed)
}

impl Study {
    /// Writes the CSVs, figures and `report.json` into `out`, all or none ([`place`]).
    pub fn write(&self, out: &Path) -> Result<Vec<PathBuf>, ToolError> {
        place(out, |staging| self.write_files(staging))
    }

    fn write_files(&self, dir: &Path) -> Result<Vec<PathBuf>, ToolError> {
        // Each file is written by a task of its own, the tasks on every core: the CSVs' number
        // formatting and the figures are a third of a study's instructions. The files are listed
        // in the order of the tasks, not of their finishing.
        let io = |p: &Path, e: std::io::Error| ToolError(format!("cannot write `{}`: {e}", p.display()));
        let cases: Vec<(&str, &Trajectory)> = self.cases.iter().map(|c| (c.label, &c.trajectory)).collect();
        let cases = &cases;
        let mut tasks: Vec<Task> = Vec::new();
        for c in &self.cases {
            tasks.push(Box::new(move || {
                let path = dir.join(format!("{}.csv", c.key));
                std::fs::write(&path, csv(&c.trajectory, &self.revolute)).map_err(|e| io(&path, e))?;
                Ok(path)
            }));
        }
        tasks.push(figure(dir, "fig3_joint_coordinates.svg".into(), |p| {
            crate::plots::joint_coordinates(p, cases, &self.revolute)
        }));
        if let Some(k) = self.tip {
            tasks.push(figure(dir, "fig4_tip_path.svg".into(), move |p| {
                crate::plots::tip_path(p, cases, k, self.ellipse, self.height)
            }));
        }
        for &j in &self.vibration_coordinates {
            let name = &self.cases[0].trajectory.coordinates[j];
            let (from, min_f, revolute) = (self.vibration_from, self.vibration_min_frequency, self.revolute[j]);
            tasks.push(figure(dir, format!("vibration_{name}.svg"), move |p| {
                crate::plots::vibration(p, cases, j, from, min_f, revolute)
            }));
            if self.cases.iter().any(|c| c.modes.is_some()) {
                tasks.push(figure(dir, format!("modes_{name}.svg"), move |p| {
                    crate::plots::modes(p, &self.cases, j, from)
                }));
            }
        }
        tasks
            .push(figure(dir, "torque_power.svg".into(), |p| crate::plots::torque_and_power(p, cases, &self.revolute)));
        tasks.push(Box::new(move || {
            let p = dir.join("report.json");
            let text = serde_json::to_string_pretty(&self.report()).map_err(|e| ToolError(e.to_string()))?;
            std::fs::write(&p, text + "\n").map_err(|e| io(&p, e))?;
            Ok(p)
        }));
        // In order first, so that of two failing tasks the first listed is reported.
        let written: Vec<_> = tasks.par_iter().map(|task| task()).collect();
        written.into_iter().collect()
    }
}

/// Writes one file of a study.
type Task<'a> = Box<dyn Fn() -> Result<PathBuf, ToolError> + Send + Sync + 'a>;

/// The task that draws the figure `name` into `dir`.
fn figure<'a>(dir: &'a Path, name: String, draw: impl Fn(&Path) -> Result<(), String> + Send + Sync + 'a) -> Task<'a> {
    Box::new(move || {
        let p = dir.join(&name);
        draw(&p).map_err(ToolError)?;
        Ok(p)
    })
}

/// Every recorded quantity at every step, one header row of plain names; blocks of rows are
/// formatted on every core (one file was the longest task of a study's output).
pub fn csv(tr: &Trajectory, revolute: &[bool]) -> String {
    csv_with(tr, revolute, true)
}

/// [`csv`] on the calling thread alone: for a sweep's case, whose wall time is measured and which
/// runs in a pool where waiting for blocks would let the thread take up another case meanwhile.
pub fn csv_on_this_thread(tr: &Trajectory, revolute: &[bool]) -> String {
    csv_with(tr, revolute, false)
}

fn csv_with(tr: &Trajectory, revolute: &[bool], parallel: bool) -> String {
    let cols = tr.columns(revolute);
    let mut s = String::with_capacity(tr.len() * cols.len() * 14);
    s.push_str(&cols.iter().map(|c| c.0.as_str()).collect::<Vec<_>>().join(","));
    s.push('\n');
    // Shortest round-trip digits by Zmij (Ryu's output, but `e+` before a positive exponent,
    // in about 0.6 of Ryu's time): a whole study writes two million numbers, and `{:e}`
    // through `format!` was about 40 % of its instructions.
    const ROWS: usize = 1024;
    let block = |b: usize| {
        let rows = b * ROWS..tr.len().min((b + 1) * ROWS);
        let mut s = String::with_capacity(rows.len() * cols.len() * 14);
        let mut digits = zmij::Buffer::new();
        for i in rows {
            for (k, c) in cols.iter().enumerate() {
                if k > 0 {
                    s.push(',');
                }
                s.push_str(digits.format(c.2[i]));
            }
            s.push('\n');
        }
        s
    };
    let blocks = 0..tr.len().div_ceil(ROWS);
    let blocks: Vec<String> =
        if parallel { blocks.into_par_iter().map(block).collect() } else { blocks.map(block).collect() };
    for b in blocks {
        s.push_str(&b);
    }
    s
}
