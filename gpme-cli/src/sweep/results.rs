//! A sweep's results as written: `results.csv` (one row per case, by id) and `summary.json`
//! (the spec, the layout of the columns, counts). Both are functions of the rows, the spec and
//! the shard alone, so shards merged give the unsharded run's files (wall times aside).

use std::collections::BTreeMap;
use std::path::Path;

use serde_json::{json, Value};

use crate::sweep::run::Layout;
use crate::sweep::spec::Values;
use crate::{fail, ToolError};

/// The rows of a sweep (or of one shard of it) and what they belong to.
#[derive(Clone, Debug, PartialEq)]
pub struct Results {
    pub spec: Value,
    pub digest: String,
    pub layout: Layout,
    /// Cases in the whole spec.
    pub total: usize,
    /// `--shard K/N`, when these are one shard's rows.
    pub shard: Option<(usize, usize)>,
    /// Sorted by id.
    pub rows: Vec<Vec<String>>,
    /// Seconds the runs took in all, and the threads they ran on (`summary.json`'s `wall`).
    pub wall_s: f64,
    pub jobs: usize,
}

/// The case ids of a shard: `id mod n = k`.
pub fn shard_ids(total: usize, shard: Option<(usize, usize)>) -> Vec<usize> {
    match shard {
        None => (0..total).collect(),
        Some((k, n)) => (k..total).step_by(n).collect(),
    }
}

impl Results {
    fn column(&self, name: &str) -> Option<usize> {
        self.layout.columns.iter().position(|c| c.name == name)
    }

    /// Cell `name` of every row.
    pub fn cells(&self, name: &str) -> Vec<&str> {
        match self.column(name) {
            Some(k) => self.rows.iter().map(|r| r[k].as_str()).collect(),
            None => vec![],
        }
    }

    /// results.csv.
    pub fn csv(&self) -> Result<String, ToolError> {
        let mut w = csv::Writer::from_writer(Vec::new());
        let io = |e: csv::Error| ToolError(format!("cannot write results.csv: {e}"));
        w.write_record(self.layout.columns.iter().map(|c| c.name.as_str())).map_err(io)?;
        for r in &self.rows {
            w.write_record(r).map_err(io)?;
        }
        let bytes = w.into_inner().map_err(|e| ToolError(format!("cannot write results.csv: {e}")))?;
        String::from_utf8(bytes).map_err(|e| ToolError(format!("cannot write results.csv: {e}")))
    }

    /// summary.json.
    pub fn summary(&self, figures: &[String]) -> Value {
        let feasible: Vec<bool> = self.cells("feasible").iter().map(|c| *c == "true").collect();
        let outcome = self.cells("outcome");
        let count = |what: &str| outcome.iter().filter(|o| **o == what).count();
        let mut first: BTreeMap<&str, usize> = BTreeMap::new();
        for w in self.cells("first_exceeded").into_iter().filter(|w| !w.is_empty()) {
            *first.entry(w).or_default() += 1;
        }
        let mut tightest: BTreeMap<&str, usize> = BTreeMap::new();
        for (w, f) in self.cells("tightest_limit").into_iter().zip(&feasible) {
            if *f && !w.is_empty() {
                *tightest.entry(w).or_default() += 1;
            }
        }
        // For each numeric axis, the smallest and largest value of a feasible case.
        let mut ranges = serde_json::Map::new();
        for a in &self.layout.axes {
            if let Values::Numbers(_) = a.values {
                let values: Vec<f64> = self
                    .cells(&a.name)
                    .iter()
                    .zip(&feasible)
                    .filter(|(_, f)| **f)
                    .filter_map(|(v, _)| v.parse().ok())
                    .collect();
                let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
                let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                ranges.insert(a.name.clone(), if values.is_empty() { Value::Null } else { json!([lo, hi]) });
            }
        }
        let n = feasible.len();
        let feasible_count = feasible.iter().filter(|f| **f).count();
        json!({
            "gpme": env!("CARGO_PKG_VERSION"),
            "spec_digest": self.digest,
            "spec": self.spec,
            "cases": self.total,
            "shard": self.shard.map(|(k, n)| json!({ "k": k, "n": n })),
            "ran": n,
            "feasible": feasible_count,
            "infeasible": count("completed").saturating_sub(feasible_count),
            "stopped": count("stopped"),
            "failed": count("failed"),
            "first_exceeded": first,
            "tightest_limit_of_feasible_cases": tightest,
            "feasible_range": ranges,
            "figures": figures,
            "layout": self.layout,
            "wall": {
                "total_s": self.wall_s,
                "jobs": self.jobs,
                "cases_per_s": if self.wall_s > 0.0 { n as f64 / self.wall_s } else { 0.0 },
            },
        })
    }

    /// Reads a sweep's (or a shard's) folder back.
    pub fn read(dir: &Path) -> Result<Results, ToolError> {
        let path = dir.join("summary.json");
        let text =
            std::fs::read_to_string(&path).map_err(|e| ToolError(format!("cannot read `{}`: {e}", path.display())))?;
        let bad = |what: &str| ToolError(format!("`{}`: {what} (is this a `gpme sweep` output?)", path.display()));
        let s: Value = serde_json::from_str(&text).map_err(|e| bad(&format!("not valid JSON: {e}")))?;
        let layout: Layout = serde_json::from_value(s["layout"].clone())
            .map_err(|e| bad(&format!("its `layout` is unreadable: {e}")))?;
        let digest = s["spec_digest"].as_str().ok_or_else(|| bad("no `spec_digest`"))?.to_string();
        let total = s["cases"].as_u64().ok_or_else(|| bad("no `cases`"))? as usize;
        if total == 0 || total > crate::sweep::spec::MAX_CASES {
            return Err(bad(&format!("`cases` = {total} is not a spec's number of cases")));
        }
        let shard = match &s["shard"] {
            Value::Null => None,
            v => Some((
                v["k"].as_u64().ok_or_else(|| bad("a bad `shard`"))? as usize,
                v["n"].as_u64().ok_or_else(|| bad("a bad `shard`"))? as usize,
            )),
        };
        let wall_s = s["wall"]["total_s"].as_f64().unwrap_or(0.0);
        let jobs = s["wall"]["jobs"].as_u64().unwrap_or(0) as usize;
        let csv_path = dir.join("results.csv");
        let mut r = csv::Reader::from_path(&csv_path)
            .map_err(|e| ToolError(format!("cannot read `{}`: {e}", csv_path.display())))?;
        let header: Vec<String> = r
            .headers()
            .map_err(|e| ToolError(format!("`{}`: {e}", csv_path.display())))?
            .iter()
            .map(str::to_string)
            .collect();
        let names: Vec<&str> = layout.columns.iter().map(|c| c.name.as_str()).collect();
        if header != names {
            return fail(format!("`{}`: its columns are not those its summary.json lays out", csv_path.display()));
        }
        let mut rows = Vec::new();
        for rec in r.records() {
            let rec = rec.map_err(|e| ToolError(format!("`{}`: {e}", csv_path.display())))?;
            rows.push(rec.iter().map(str::to_string).collect::<Vec<_>>());
        }
        let mut out = Results { spec: s["spec"].clone(), digest, layout, total, shard, rows, wall_s, jobs };
        let ids = out.ids().map_err(|e| ToolError(format!("`{}`: {e}", csv_path.display())))?;
        if let Some(id) = ids.iter().find(|id| **id >= total) {
            return fail(format!("`{}`: case {id} is past the spec's {total} cases", csv_path.display()));
        }
        out.sort();
        Ok(out)
    }

    fn ids(&self) -> Result<Vec<usize>, String> {
        self.rows.iter().map(|r| r[0].parse::<usize>().map_err(|_| format!("`{}` is not a case id", r[0]))).collect()
    }

    fn sort(&mut self) {
        self.rows.sort_by_key(|r| r[0].parse::<usize>().unwrap_or(usize::MAX));
    }
}

/// Joins shard outputs into the result of the whole spec. Refuses outputs of different specs,
/// a case present twice, and a case missing, naming them.
pub fn merge(parts: Vec<(String, Results)>) -> Result<Results, ToolError> {
    let Some((first_dir, first)) = parts.first() else { return fail("gpme sweep merge: name at least one folder") };
    for (dir, p) in &parts[1..] {
        if p.digest != first.digest || p.total != first.total || p.layout != first.layout {
            return fail(format!(
                "`{dir}` is the output of another spec than `{first_dir}` (spec digest {} against {}): merge shards of one spec",
                p.digest, first.digest
            ));
        }
    }
    let mut seen: Vec<Option<&str>> = vec![None; first.total];
    let mut rows = Vec::new();
    let (mut wall_s, mut jobs) = (0.0, 0);
    for (dir, p) in &parts {
        for (row, id) in p.rows.iter().zip(p.ids().map_err(ToolError)?) {
            if let Some(other) = seen[id] {
                return fail(format!("case {id} is in both `{other}` and `{dir}`: merge each shard once"));
            }
            seen[id] = Some(dir.as_str());
            rows.push(row.clone());
        }
        wall_s += p.wall_s;
        jobs = jobs.max(p.jobs);
    }
    let missing: Vec<usize> = (0..first.total).filter(|&id| seen[id].is_none()).collect();
    if !missing.is_empty() {
        let shown: Vec<String> = missing.iter().take(10).map(|id| id.to_string()).collect();
        let more = if missing.len() > 10 { format!(" and {} more", missing.len() - 10) } else { String::new() };
        return fail(format!(
            "{} of {} cases are missing: {}{more} (a shard not run or not named?)",
            missing.len(),
            first.total,
            shown.join(", ")
        ));
    }
    let mut out = Results { rows, shard: None, wall_s, jobs, ..first.clone() };
    out.sort();
    Ok(out)
}
