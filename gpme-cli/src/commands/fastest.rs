//! `gpme fastest`: the shortest duration `T` of a timed model's time law at which every limit
//! holds. A coarse geometric scan of `T`, then bisection between the shortest feasible scan point
//! and the next shorter (infeasible) one, then one verifying run. Every trial is the run and
//! check of `gpme check` ([`simulate::simulate`] and [`simulate::check_report`]), with
//! `t_end = T` plus the data file's margin (its `t_end` past its declared `T`, if any).

use crate::commands::simulate::{self, Options};
use crate::limits::{Limits, Measured, Violation};
use crate::report::Study;
use crate::{fail, ToolError};

/// Points of the coarse scan.
pub const SCAN_POINTS: usize = 16;

/// What `gpme fastest` takes besides the study's options (which must hold the limits).
#[derive(Clone, Debug)]
pub struct Search {
    /// `[lo, hi]` in s; `None`: the reference `T` / 8 to 4x it.
    pub range: Option<(f64, f64)>,
    /// Bisection stops when the bracket is this narrow (s).
    pub tolerance: f64,
}

/// One full run at a duration, judged as `gpme check` judges it.
#[derive(Clone, Debug)]
pub struct Trial {
    pub t: f64,
    pub feasible: bool,
    /// `(case, violation)` of every exceeded limit; a stopped run as `(case, why)` in `stopped`.
    pub violations: Vec<(&'static str, Violation)>,
    pub stopped: Vec<(&'static str, String)>,
    /// Per joint, `T * max|qd|` and `T^2 * max|qdd|` over every case: constant in `T` when the
    /// path `q(s)` does not depend on `T`.
    pub scaled: Vec<(f64, f64)>,
}

/// The search's outcome.
#[derive(Clone, Debug)]
pub struct Answer {
    pub model: String,
    pub reference_t: f64,
    pub margin: f64,
    pub range: (f64, f64),
    pub tolerance: f64,
    pub scan: Vec<Trial>,
    /// Every bisection trial, in order.
    pub bisection: Vec<Trial>,
    /// `None`: no scan point is feasible.
    pub t_star: Option<f64>,
    /// The verifying run at `t_star`, with the margin of every limit per case.
    pub verified: Option<(Trial, Vec<(&'static str, Measured)>)>,
    /// A feasible scan point below an infeasible one.
    pub non_monotone: bool,
    /// The kinematic lower bound, or why it was skipped.
    pub bound: Result<(f64, String), String>,
}

fn check_search(s: &Search) -> Result<(), ToolError> {
    if !(s.tolerance.is_finite() && s.tolerance > 0.0) {
        return fail(format!("--tolerance must be a positive finite time in s, not {}", s.tolerance));
    }
    if let Some((lo, hi)) = s.range {
        if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && lo < hi) {
            return fail(format!("--range {lo},{hi}: write LO,HI in s with 0 < LO < HI"));
        }
    }
    Ok(())
}

/// Parses `--range LO,HI`.
pub fn parse_range(text: &str) -> Result<(f64, f64), ToolError> {
    let bad = || ToolError(format!("--range `{text}`: write LO,HI in s, e.g. --range 0.2,2"));
    let (lo, hi) = text.split_once(',').ok_or_else(bad)?;
    Ok((lo.trim().parse().map_err(|_| bad())?, hi.trim().parse().map_err(|_| bad())?))
}

fn with_duration(opts: &Options, t: f64, margin: f64) -> Options {
    let mut o = opts.clone();
    o.params.retain(|(n, _)| n != "T");
    o.params.push(("T".into(), t));
    o.t_end = Some(t + margin);
    o.progress = false;
    o
}

/// One run at `T = t` (plus the margin), checked as `gpme check` checks it.
fn trial(opts: &Options, t: f64, margin: f64) -> Result<(Trial, Study), ToolError> {
    let study = simulate::simulate(&with_duration(opts, t, margin))?;
    let (_, exceeded) = simulate::check_report(&study);
    let mut violations = Vec::new();
    let mut stopped = Vec::new();
    let n = study.cases.first().map_or(0, |c| c.trajectory.coordinates.len());
    let mut scaled = vec![(0.0f64, 0.0f64); n];
    for c in &study.cases {
        violations.extend(c.violations.iter().map(|v| (c.label, v.clone())));
        stopped.extend(c.trajectory.stopped.iter().map(|w| (c.label, w.clone())));
        for (j, s) in scaled.iter_mut().enumerate() {
            let peak = |x: &[f64]| x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            s.0 = s.0.max(t * peak(&c.trajectory.qd[j]));
            s.1 = s.1.max(t * t * peak(&c.trajectory.qdd[j]));
        }
    }
    Ok((Trial { t, feasible: !exceeded, violations, stopped, scaled }, study))
}

/// Runs the search. `opts` must hold the limits; its `t_end` must be unset.
pub fn fastest(opts: &Options, search: &Search) -> Result<Answer, ToolError> {
    check_search(search)?;
    if opts.t_end.is_some() {
        return fail("--t-end: fastest ends each run at its T (plus the data file's margin); drop the flag");
    }
    let Some(limits) = opts.limits.clone() else { return fail("--limits is required") };
    // The reference run: the model's T (or --param T) and the data file's t_end.
    let mut reference_opts = opts.clone();
    reference_opts.progress = false;
    let reference = simulate::simulate(&reference_opts)?;
    let Some(law) = reference.time_law else {
        return fail(format!("{} has no timed pattern, so it has no duration T to search", reference.model));
    };
    let reference_t = law.duration();
    let margin = (reference.settings.t_end - reference_t).max(0.0);
    let coordinates = reference.cases.first().map(|c| c.trajectory.coordinates.clone()).unwrap_or_default();
    drop(reference);
    let (lo, hi) = search.range.unwrap_or((reference_t / 8.0, reference_t * 4.0));
    let ratio = (hi / lo).powf(1.0 / (SCAN_POINTS - 1) as f64);
    let mut scan = Vec::with_capacity(SCAN_POINTS);
    for k in 0..SCAN_POINTS {
        let t = if k + 1 == SCAN_POINTS { hi } else { lo * ratio.powi(k as i32) };
        scan.push(trial(opts, t, margin)?.0);
    }
    let first = scan.iter().position(|s| s.feasible);
    let non_monotone = non_monotone(&scan.iter().map(|s| s.feasible).collect::<Vec<_>>());
    let bound = kinematic_bound(&limits, &coordinates, &scan);
    let mut answer = Answer {
        model: opts.model.clone(),
        reference_t,
        margin,
        range: (lo, hi),
        tolerance: search.tolerance,
        scan,
        bisection: vec![],
        t_star: None,
        verified: None,
        non_monotone,
        bound,
    };
    let Some(first) = first else { return Ok(answer) };
    let mut feasible = answer.scan[first].t;
    if first > 0 {
        let mut infeasible = answer.scan[first - 1].t;
        while feasible - infeasible > search.tolerance {
            let mid = 0.5 * (infeasible + feasible);
            let (tr, _) = trial(opts, mid, margin)?;
            if tr.feasible {
                feasible = mid;
            } else {
                infeasible = mid;
            }
            answer.bisection.push(tr);
        }
    }
    let (tr, study) = trial(opts, feasible, margin)?;
    let measured = study.cases.iter().flat_map(|c| limits.measure(&c.trajectory).into_iter().map(|m| (c.label, m)));
    answer.verified = Some((tr, measured.collect()));
    answer.t_star = Some(feasible);
    Ok(answer)
}

/// Whether a feasible point (in increasing `T`) lies below an infeasible one.
fn non_monotone(feasible: &[bool]) -> bool {
    feasible.iter().position(|f| *f).is_some_and(|first| feasible[first..].iter().any(|f| !f))
}

/// The time law's kinematic lower bound on `T` from the joints' velocity and acceleration limits
/// alone. Scaling time by `T` scales the law's `s'` by `1/T` and `s''` by `1/T^2`, so when the
/// path `q(s)` does not depend on `T`, `T max|qd_j|` and `T^2 max|qdd_j|` are constants of the
/// path and the law's shape, and `T >= T max|qd_j| / v_j`, `T >= sqrt(T^2 max|qdd_j| / a_j)`.
/// The assumption is checked over the scan's completed runs: a joint whose scaled peaks vary by
/// over 1e-3 (relative) moves with the dynamics, not with the path, and the bound is skipped.
fn kinematic_bound(limits: &Limits, coordinates: &[String], scan: &[Trial]) -> Result<(f64, String), String> {
    let done: Vec<&Trial> = scan.iter().filter(|t| t.stopped.is_empty() && !t.scaled.is_empty()).collect();
    let Some(one) = done.first() else { return Err("no run of the scan completed".into()) };
    let mut best: Option<(f64, String)> = None;
    for (name, l) in &limits.joints {
        let Some(j) = coordinates.iter().position(|c| c == name) else { continue };
        let pairs = [(l.velocity, 0usize, "velocity"), (l.acceleration, 1, "acceleration")];
        for (limit, k, what) in pairs {
            let Some(limit) = limit else { continue };
            let get = |t: &Trial| if k == 0 { t.scaled[j].0 } else { t.scaled[j].1 };
            let c = get(one);
            if done.iter().any(|t| (get(t) - c).abs() > 1e-3 * c.abs().max(1e-12)) {
                return Err(format!(
                    "joint {name}'s {what} does not scale with 1/T{} over the scan: its path q(s) depends on T \
                     (an independent coordinate moved by the dynamics?)",
                    if k == 0 { "" } else { "^2" }
                ));
            }
            let t = if k == 0 { c / limit } else { (c / limit).sqrt() };
            if best.as_ref().is_none_or(|(b, _)| t > *b) {
                best = Some((t, format!("joint {name} {what}")));
            }
        }
    }
    best.ok_or_else(|| "the limits file has no joint velocity or acceleration limit".into())
}

/// The report, and whether a feasible `T` was found.
pub fn report(a: &Answer) -> (String, bool) {
    let mut s = format!(
        "{}: T searched over [{:.4}, {:.4}] s ({} scan points, geometric; reference T = {} s), each run to T + {} s\n",
        a.model,
        a.range.0,
        a.range.1,
        a.scan.len(),
        a.reference_t,
        a.margin
    );
    let marks: Vec<String> =
        a.scan.iter().map(|t| format!("{:.4}{}", t.t, if t.feasible { " ok" } else { " x" })).collect();
    s += &format!("scan: {}\n", marks.join(", "));
    match &a.bound {
        Ok((t, why)) => {
            s += &format!("kinematic lower bound (velocity and acceleration limits alone): T >= {t:.4} s ({why})\n")
        }
        Err(why) => s += &format!("kinematic lower bound: skipped: {why}\n"),
    }
    if a.non_monotone {
        s += "feasibility is not monotone in T over the scan: a feasible T lies below an infeasible one\n";
    } else {
        s += "feasibility is monotone in T over the scan\n";
    }
    let Some(t_star) = a.t_star else {
        s += "no T in the range is feasible; at the longest T:\n";
        if let Some(last) = a.scan.last() {
            s += &describe(last);
        }
        return (s, false);
    };
    s += &format!(
        "T* = {t_star} s ({} bisection runs to a bracket of {:.3e} s, verified by one more run)\n",
        a.bisection.len(),
        a.tolerance
    );
    let below = a
        .bisection
        .iter()
        .rev()
        .find(|t| !t.feasible)
        .or_else(|| a.scan.iter().rev().find(|t| !t.feasible && t.t < t_star));
    match below {
        Some(b) => s += &format!("binding at T = {:.6} s (the last infeasible point):\n{}", b.t, describe(b)),
        None => s += "the range's lower end is feasible: nothing shorter was tried (widen --range)\n",
    }
    if let Some((_, measured)) = &a.verified {
        s += &format!("margins at T* = {t_star:.6} s:\n");
        for (case, m) in measured {
            s += &format!(
                "  {case}: {} peak {:.6} at t = {:.4} s, limit {}, margin {:.6} ({:.1}%)\n",
                m.what,
                m.peak,
                m.at,
                m.limit,
                m.margin,
                100.0 * m.margin / m.limit.abs().max(f64::MIN_POSITIVE)
            );
        }
    }
    (s, true)
}

fn describe(t: &Trial) -> String {
    let mut s = String::new();
    for (case, v) in &t.violations {
        s += &format!(
            "  {case}: {} exceeds {} by {:.6} (peak {:.6}), first at t = {:.4} s\n",
            v.what, v.limit, v.excess, v.peak, v.first_at
        );
    }
    for (case, why) in &t.stopped {
        s += &format!("  {case}: the run stopped early: {why}\n");
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn trial(t: f64, feasible: bool) -> Trial {
        Trial { t, feasible, violations: vec![], stopped: vec![], scaled: vec![] }
    }

    #[test]
    fn a_feasible_duration_below_an_infeasible_one_is_reported() {
        assert!(!non_monotone(&[false, false, true, true]));
        assert!(!non_monotone(&[false, false]));
        assert!(non_monotone(&[false, true, false, true]));
        let scan = vec![trial(0.1, false), trial(0.2, true), trial(0.4, false), trial(0.8, true)];
        let a = Answer {
            model: "m".into(),
            reference_t: 1.0,
            margin: 0.0,
            range: (0.1, 0.8),
            tolerance: 1e-3,
            scan,
            bisection: vec![trial(0.15, false), trial(0.175, true)],
            t_star: Some(0.175),
            verified: None,
            non_monotone: true,
            bound: Err("none".into()),
        };
        let (text, found) = report(&a);
        assert!(found && text.contains("not monotone") && text.contains("binding at T = 0.150000"), "{text}");
    }
}
