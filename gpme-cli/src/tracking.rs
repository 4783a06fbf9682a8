//! A tracking run (`gpme track`) with its sizes erased: per controller tick the reference and the
//! plant's state, the torque, and the tip of both; its figures of merit, its CSV, figure and
//! report.

use std::path::{Path, PathBuf};

use gpme::runtime::control::ReferencePoint;
use gpme::runtime::{JointKind, Model, ModelInfo, PointKinematics, State};
use plotters::prelude::*;
use serde_json::{json, Value};

use crate::commands::track::TrackOptions;
use crate::output::place;
use crate::plots::{err, legend, COLOURS};
use crate::ToolError;

/// One controller tick.
#[derive(Clone, Copy, Debug)]
pub struct Tick<const N: usize> {
    pub t: f64,
    pub q_r: [f64; N],
    pub q: [f64; N],
    pub tau: [f64; N],
    pub tip_r: [f64; 3],
    pub tip: [f64; 3],
}

impl<const N: usize> Tick<N> {
    /// The tick at `t`: both tips from the nominal model's geometry (the plant differs in its
    /// inertia, not its geometry).
    pub fn new<const M: usize>(
        model: &impl Model<N, M>,
        t: f64,
        r: &ReferencePoint<N>,
        s: &State<N>,
        tau: [f64; N],
    ) -> Self {
        let mut k = PointKinematics::<N>::default();
        model.tip(&r.q, &r.qd, &mut k);
        let tip_r = k.position;
        model.tip(&s.q, &s.qd, &mut k);
        Tick { t, q_r: r.q, q: s.q, tau, tip_r, tip: k.position }
    }
}

/// A whole tracking run.
#[derive(Clone, Debug)]
pub struct Tracking {
    pub model: String,
    /// What was run: the law, the plant, the rate, noise, gains and limits.
    pub options: TrackOptions,
    pub coordinates: Vec<String>,
    pub revolute: Vec<bool>,
    pub t: Vec<f64>,
    /// `q_r[j][i]`: coordinate `j` at tick `i`; likewise `q` and `tau`.
    pub q_r: Vec<Vec<f64>>,
    pub q: Vec<Vec<f64>>,
    pub tau: Vec<Vec<f64>>,
    pub tip_r: Vec<[f64; 3]>,
    pub tip: Vec<[f64; 3]>,
}

impl Tracking {
    pub fn new<const N: usize>(o: &TrackOptions, info: &ModelInfo, ticks: Vec<Tick<N>>) -> Tracking {
        let col = |f: &dyn Fn(&Tick<N>, usize) -> f64| -> Vec<Vec<f64>> {
            (0..N).map(|j| ticks.iter().map(|x| f(x, j)).collect()).collect()
        };
        Tracking {
            model: info.name.to_string(),
            options: o.clone(),
            coordinates: info.coordinates.iter().map(|c| c.to_string()).collect(),
            revolute: info.joints.iter().map(|j| *j == JointKind::Revolute).collect(),
            t: ticks.iter().map(|x| x.t).collect(),
            q_r: col(&|x, j| x.q_r[j]),
            q: col(&|x, j| x.q[j]),
            tau: col(&|x, j| x.tau[j]),
            tip_r: ticks.iter().map(|x| x.tip_r).collect(),
            tip: ticks.iter().map(|x| x.tip).collect(),
        }
    }

    /// `|tip - tip_r|` at every tick (m).
    pub fn tip_error(&self) -> Vec<f64> {
        self.tip
            .iter()
            .zip(&self.tip_r)
            .map(|(a, b)| (0..3).map(|i| (a[i] - b[i]).powi(2)).sum::<f64>().sqrt())
            .collect()
    }

    pub fn max_tip_error(&self) -> f64 {
        self.tip_error().iter().fold(0.0, |m, e| m.max(*e))
    }

    pub fn rms_tip_error(&self) -> f64 {
        let e = self.tip_error();
        (e.iter().map(|x| x * x).sum::<f64>() / e.len().max(1) as f64).sqrt()
    }

    /// Per joint, the largest `|q - q_r|`.
    pub fn max_joint_error(&self) -> Vec<f64> {
        self.q
            .iter()
            .zip(&self.q_r)
            .map(|(q, r)| q.iter().zip(r).fold(0.0f64, |m, (a, b)| m.max((a - b).abs())))
            .collect()
    }

    pub fn peak_torque(&self) -> Vec<f64> {
        self.tau.iter().map(|t| t.iter().fold(0.0f64, |m, x| m.max(x.abs()))).collect()
    }

    /// Per joint with a torque limit: `(name, limit, ticks above it, largest excess)`.
    pub fn saturation(&self) -> Vec<(String, f64, usize, f64)> {
        let Some(l) = &self.options.limits else { return vec![] };
        let mut out = Vec::new();
        for (j, name) in self.coordinates.iter().enumerate() {
            let Some(limit) = l.joints.get(name).and_then(|x| x.torque) else { continue };
            let over: Vec<f64> = self.tau[j].iter().map(|x| x.abs() - limit).filter(|x| *x > 0.0).collect();
            out.push((name.clone(), limit, over.len(), over.iter().fold(0.0f64, |m, x| m.max(*x))));
        }
        out
    }

    pub fn report(&self) -> Value {
        let joints: Vec<Value> = self
            .coordinates
            .iter()
            .zip(self.max_joint_error().iter().zip(self.peak_torque()))
            .map(|(n, (e, p))| json!({ "coordinate": n, "max_error": e, "peak_torque": p }))
            .collect();
        let saturation: Vec<Value> = self
            .saturation()
            .into_iter()
            .map(|(n, l, k, x)| json!({ "coordinate": n, "limit": l, "ticks_over": k, "max_excess": x }))
            .collect();
        json!({
            "model": self.model,
            "controller": self.options.law,
            "plant": self.options.plant.iter().map(|(n, v)| (n.clone(), json!(v))).collect::<serde_json::Map<_, _>>(),
            "rate_hz": self.options.rate,
            "noise": self.options.noise,
            "natural_frequency_hz": self.options.hz,
            "damping_ratio": self.options.zeta,
            "ticks": self.t.len(),
            "rms_tip_error_m": self.rms_tip_error(),
            "max_tip_error_m": self.max_tip_error(),
            "joints": joints,
            "saturation": saturation,
        })
    }

    /// What `gpme track` prints.
    pub fn summary(&self) -> String {
        let mut s = format!(
            "{} tracked by {} {} ({} Hz, zeta {}): tip error rms {:.3e} m, max {:.3e} m\n",
            self.model,
            self.options.law,
            if self.options.rate > 0.0 { format!("at {} Hz", self.options.rate) } else { "continuously".into() },
            self.options.hz,
            self.options.zeta,
            self.rms_tip_error(),
            self.max_tip_error()
        );
        for (j, name) in self.coordinates.iter().enumerate() {
            let unit = if self.revolute[j] { ("rad", "N m") } else { ("m", "N") };
            s += &format!(
                "  {name}: max error {:.3e} {}, peak torque {:.3} {}\n",
                self.max_joint_error()[j],
                unit.0,
                self.peak_torque()[j],
                unit.1
            );
        }
        for (name, limit, k, x) in self.saturation() {
            s += &format!("  {name}: above its torque limit {limit} at {k} ticks (by up to {x:.3})\n");
        }
        s
    }

    fn csv(&self) -> String {
        let mut head = vec!["t".to_string()];
        for n in &self.coordinates {
            head.extend([format!("{n}_ref"), n.clone(), format!("{n}_error"), format!("torque_{n}")]);
        }
        head.extend(["tip_ref_x", "tip_ref_y", "tip_ref_z", "tip_x", "tip_y", "tip_z", "tip_error"].map(String::from));
        let mut s = head.join(",") + "\n";
        let e = self.tip_error();
        for i in 0..self.t.len() {
            let mut row = vec![format!("{:e}", self.t[i])];
            for j in 0..self.coordinates.len() {
                let (r, q) = (self.q_r[j][i], self.q[j][i]);
                row.extend([r, q, q - r, self.tau[j][i]].map(|x| format!("{x:e}")));
            }
            row.extend(self.tip_r[i].iter().chain(&self.tip[i]).chain([&e[i]]).map(|x| format!("{x:e}")));
            s += &(row.join(",") + "\n");
        }
        s
    }

    /// `track.csv`, `tracking.svg` and `report.json` into `out`, all or none.
    pub fn write(&self, out: &Path) -> Result<Vec<PathBuf>, ToolError> {
        place(out, |dir| {
            let io = |p: &Path, e: std::io::Error| ToolError(format!("cannot write `{}`: {e}", p.display()));
            let csv = dir.join("track.csv");
            std::fs::write(&csv, self.csv()).map_err(|e| io(&csv, e))?;
            let fig = dir.join("tracking.svg");
            self.figure(&fig).map_err(ToolError)?;
            let report = dir.join("report.json");
            let text = serde_json::to_string_pretty(&self.report()).map_err(|e| ToolError(e.to_string()))?;
            std::fs::write(&report, text + "\n").map_err(|e| io(&report, e))?;
            Ok(vec![csv, fig, report])
        })
    }

    /// The tip's path (reference and actual) in the plane of the reference's two widest axes,
    /// and its error over time.
    fn figure(&self, path: &Path) -> Result<(), String> {
        let root = SVGBackend::new(path, (1100, 480)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let (left, right) = root.split_horizontally(520);
        let spread = |a: usize| {
            let v = self.tip_r.iter().map(|p| p[a]);
            v.clone().fold(f64::NEG_INFINITY, f64::max) - v.fold(f64::INFINITY, f64::min)
        };
        let mut axes = [0usize, 1, 2];
        axes.sort_by(|a, b| spread(*b).total_cmp(&spread(*a)));
        let (u, w) = (axes[0].min(axes[1]), axes[0].max(axes[1]));
        let xy = |p: &[[f64; 3]]| -> Vec<(f64, f64)> { p.iter().map(|x| (x[u], x[w])).collect() };
        let (r, a) = (xy(&self.tip_r), xy(&self.tip));
        let all = r.iter().chain(&a);
        let (x0, x1, y0, y1) = all
            .fold((f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY), |b, p| {
                (b.0.min(p.0), b.1.max(p.0), b.2.min(p.1), b.3.max(p.1))
            });
        let pad = 0.05 * (x1 - x0).max(y1 - y0).max(1e-6);
        let mut chart = ChartBuilder::on(&left)
            .caption(format!("{}: tip path ({})", self.model, self.options.law), ("sans-serif", 16))
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(x0 - pad..x1 + pad, y0 - pad..y1 + pad)
            .map_err(err)?;
        let name = ["x (m)", "y (m)", "z (m)"];
        chart.configure_mesh().x_desc(name[u]).y_desc(name[w]).light_line_style(WHITE.mix(0.0)).draw().map_err(err)?;
        for (i, (label, pts)) in [("reference", &r), ("plant", &a)].into_iter().enumerate() {
            let c = COLOURS[i];
            chart
                .draw_series(LineSeries::new(pts.iter().copied(), c.stroke_width(1)))
                .map_err(err)?
                .label(label)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2)));
        }
        legend(&mut chart, SeriesLabelPosition::UpperRight, None)?;
        let e = self.tip_error();
        let top = e.iter().fold(0.0f64, |m, x| m.max(*x)).max(1e-12) * 1.08;
        let t_end = self.t.last().copied().unwrap_or(1.0).max(1e-9);
        let mut chart = ChartBuilder::on(&right)
            .caption("tip tracking error", ("sans-serif", 16))
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(80)
            .build_cartesian_2d(0.0..t_end, 0.0..top)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("t (s)")
            .y_desc("|tip - tip_ref| (m)")
            .y_label_formatter(&|v| format!("{v:.2e}"))
            .light_line_style(WHITE.mix(0.0))
            .draw()
            .map_err(err)?;
        chart
            .draw_series(LineSeries::new(self.t.iter().copied().zip(e.iter().copied()), COLOURS[1].stroke_width(1)))
            .map_err(err)?;
        root.present().map_err(err)
    }
}
