//! SVG figures of a study, in the manner of the paper's Figs. 3 and 4: axes with units, one
//! colour per case, a legend in every panel.

use std::path::Path;

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::analysis::{oscillation, spectrum};
use crate::report::CaseResult;
use crate::trajectory::Trajectory;

/// The cases of a study as `(label, trajectory)`; colours follow the order.
pub type Cases<'a> = [(&'a str, &'a Trajectory)];

pub(crate) const COLOURS: [RGBColor; 3] = [RGBColor(200, 30, 30), RGBColor(20, 90, 200), RGBColor(30, 150, 60)];
/// Lines are drawn from at most this many points (evenly strided), enough for the figures and
/// keeping each SVG small; the CSV files hold every step.
const MAX_POINTS: usize = 2500;

type Result<T> = std::result::Result<T, String>;

pub(crate) fn err<E: std::fmt::Display>(e: E) -> String {
    format!("drawing a figure failed: {e}")
}

fn range(series: &[&[f64]]) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for s in series {
        for &v in s.iter().filter(|v| v.is_finite()) {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    // Data constant to round-off (a coordinate held by a constraint) is drawn as constant, not
    // zoomed in until its last bits fill the panel.
    let constant = hi - lo <= 1e-9 * lo.abs().max(hi.abs());
    let pad = if !constant { 0.05 * (hi - lo) } else { lo.abs().max(1.0) * 0.05 };
    (lo - pad, hi + pad)
}

fn strided<'a>(x: &'a [f64], y: &'a [f64]) -> impl Iterator<Item = (f64, f64)> + 'a {
    let step = (x.len() / MAX_POINTS).max(1);
    x.iter().zip(y).step_by(step).map(|(a, b)| (*a, *b))
}

/// One panel: several `(label, x, y)` lines on shared axes.
fn panel(
    area: &DrawingArea<SVGBackend, Shift>,
    title: &str,
    x_desc: &str,
    y_desc: &str,
    lines: &[(String, &[f64], &[f64])],
) -> Result<()> {
    let (x0, x1) = range(&lines.iter().map(|l| l.1).collect::<Vec<_>>());
    let (y0, y1) = range(&lines.iter().map(|l| l.2).collect::<Vec<_>>());
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 16))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(err)?;
    let span = (y1 - y0).abs();
    let decimals = if span > 0.0 { (-(span.log10().floor()) + 1.0).clamp(0.0, 12.0) as usize } else { 3 };
    let scientific = span < 1e-3 || y0.abs().max(y1.abs()) >= 1e5;
    let fmt = move |v: &f64| if scientific { format!("{v:.2e}") } else { format!("{v:.decimals$}") };
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .y_label_formatter(&fmt)
        .light_line_style(WHITE.mix(0.0))
        .draw()
        .map_err(err)?;
    labelled_lines(&mut chart, lines.iter().map(|(label, x, y)| (label.as_str(), strided(x, y))))
}

/// Draws `(label, points)` lines in the case colours, with a legend at the upper right.
fn labelled_lines<'a, 'l, X, Y, P>(
    chart: &mut ChartContext<'a, SVGBackend<'a>, Cartesian2d<X, Y>>,
    lines: impl Iterator<Item = (&'l str, P)>,
) -> Result<()>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
    P: Iterator<Item = (f64, f64)>,
{
    for (i, (label, points)) in lines.enumerate() {
        let c = COLOURS[i % COLOURS.len()];
        chart
            .draw_series(LineSeries::new(points, c.stroke_width(1)))
            .map_err(err)?
            .label(label)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2)));
    }
    legend(chart, SeriesLabelPosition::UpperRight, None)
}

/// A panel over `[0, t_end]` s with its caption, axis names and mesh.
fn time_axes<'a>(
    area: &DrawingArea<SVGBackend<'a>, Shift>,
    title: &str,
    y_desc: &str,
    t_end: f64,
    (y0, y1): (f64, f64),
) -> Result<ChartContext<'a, SVGBackend<'a>, Cartesian2d<RangedCoordf64, RangedCoordf64>>> {
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 15))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..t_end.max(1e-9), y0..y1)
        .map_err(err)?;
    chart.configure_mesh().x_desc("t (s)").y_desc(y_desc).light_line_style(WHITE.mix(0.0)).draw().map_err(err)?;
    Ok(chart)
}

/// The legend of a panel, on a light box.
pub(crate) fn legend<'a, X, Y>(
    chart: &mut ChartContext<'a, SVGBackend<'a>, Cartesian2d<X, Y>>,
    position: SeriesLabelPosition,
    font_size: Option<u32>,
) -> Result<()>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let mut labels = chart.configure_series_labels();
    labels.position(position).background_style(WHITE.mix(0.85)).border_style(BLACK);
    if let Some(size) = font_size {
        labels.label_font(("sans-serif", size));
    }
    labels.draw().map_err(err)
}

pub(crate) fn grid(n: usize) -> (usize, usize) {
    let cols = if n <= 2 { n.max(1) } else { 2 };
    (n.div_ceil(cols), cols)
}

fn unit(revolute: bool, rad: &'static str, m: &'static str) -> &'static str {
    if revolute {
        rad
    } else {
        m
    }
}

/// The joint coordinates over time, every case on the same axes (the paper's Fig. 3).
pub fn joint_coordinates(path: &Path, cases: &Cases, revolute: &[bool]) -> Result<()> {
    let tr = cases[0].1;
    let n = tr.coordinates.len();
    let (rows, cols) = grid(n);
    let root = SVGBackend::new(path, (560 * cols as u32, 330 * rows as u32)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    for (j, area) in root.split_evenly((rows, cols)).iter().enumerate().take(n) {
        let name = &tr.coordinates[j];
        let lines: Vec<_> = cases.iter().map(|(l, c)| (l.to_string(), c.t.as_slice(), c.q[j].as_slice())).collect();
        panel(
            area,
            &format!("Joint coordinate {name}"),
            "t (s)",
            &format!("{name} ({})", unit(revolute[j], "rad", "m")),
            &lines,
        )?;
    }
    root.present().map_err(err)
}

/// The tip's path in the x-y plane with the programmed ellipse, and its z over time (Fig. 4).
pub fn tip_path(
    path: &Path,
    cases: &Cases,
    point: usize,
    ellipse: Option<(f64, f64)>,
    z_programmed: Option<f64>,
) -> Result<()> {
    let root = SVGBackend::new(path, (1120, 480)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let halves = root.split_evenly((1, 2));
    let name = &cases[0].1.points[point];
    let ell: Option<(Vec<f64>, Vec<f64>)> = ellipse.map(|(a, b)| {
        let s: Vec<f64> = (0..=360).map(|i| (i as f64).to_radians()).collect();
        (s.iter().map(|s| a * s.cos()).collect(), s.iter().map(|s| b * s.sin()).collect())
    });
    let mut lines: Vec<(String, &[f64], &[f64])> = cases
        .iter()
        .map(|(l, c)| (l.to_string(), c.point_position[point][0].as_slice(), c.point_position[point][1].as_slice()))
        .collect();
    if let Some((x, y)) = &ell {
        lines.push(("programmed ellipse".into(), x.as_slice(), y.as_slice()));
    }
    panel(
        &halves[0],
        &format!("Path of {name} in the x-y plane"),
        &format!("x_{name} (m)"),
        &format!("y_{name} (m)"),
        &lines,
    )?;
    match z_programmed {
        Some(z) => {
            let dev: Vec<Vec<f64>> =
                cases.iter().map(|(_, c)| c.point_position[point][2].iter().map(|v| v - z).collect()).collect();
            let lines: Vec<(String, &[f64], &[f64])> =
                cases.iter().zip(&dev).map(|((l, c), d)| (l.to_string(), c.t.as_slice(), d.as_slice())).collect();
            panel(
                &halves[1],
                &format!("Height of {name}: z_{name} - z_a (z_a = {z} m)"),
                "t (s)",
                &format!("z_{name} - z_a (m)"),
                &lines,
            )?;
        }
        None => {
            let lines: Vec<(String, &[f64], &[f64])> = cases
                .iter()
                .map(|(l, c)| (l.to_string(), c.t.as_slice(), c.point_position[point][2].as_slice()))
                .collect();
            panel(&halves[1], &format!("Height z_{name}"), "t (s)", &format!("z_{name} (m)"), &lines)?;
        }
    }
    root.present().map_err(err)
}

/// The oscillation of one coordinate after `from` (s), its trend removed as the analysis does,
/// and its amplitude spectrum on a logarithmic axis.
pub fn vibration(path: &Path, cases: &Cases, j: usize, from: f64, min_frequency: f64, revolute: bool) -> Result<()> {
    let root = SVGBackend::new(path, (1120, 480)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let halves = root.split_evenly((1, 2));
    let name = &cases[0].1.coordinates[j];
    let u = unit(revolute, "rad", "m");
    let osc: Vec<(String, Vec<f64>, Vec<f64>)> = cases
        .iter()
        .filter_map(|(l, c)| oscillation(c, j, from, min_frequency).map(|(t, d)| (l.to_string(), t, d)))
        .collect();
    let lines: Vec<_> = osc.iter().map(|(l, t, d)| (l.clone(), t.as_slice(), d.as_slice())).collect();
    panel(
        &halves[0],
        &format!("Vibration of {name} (above {min_frequency} Hz)"),
        "t (s)",
        &format!("{name} - local trend ({u})"),
        &lines,
    )?;
    let spectra: Vec<(String, Vec<f64>, Vec<f64>)> = osc
        .iter()
        .map(|(l, t, d)| {
            let dt = if t.len() > 1 { t[1] - t[0] } else { 1.0 };
            let (f, a) = spectrum(d, dt);
            let keep = f.iter().take_while(|&&v| v <= 500.0).count();
            (l.clone(), f[..keep].to_vec(), a[..keep].iter().map(|v| v.max(1e-12)).collect())
        })
        .collect();
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    for (_, _, a) in &spectra {
        for &v in a {
            hi = hi.max(v);
        }
    }
    lo = lo.min(hi * 1e-6).max(1e-12);
    let mut chart = ChartBuilder::on(&halves[1])
        .caption(format!("Spectrum of the vibration of {name}"), ("sans-serif", 16))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..500.0f64, (lo..hi.max(lo * 10.0) * 2.0).log_scale())
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("frequency (Hz)")
        .y_desc(format!("amplitude ({u})"))
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .light_line_style(WHITE.mix(0.0))
        .draw()
        .map_err(err)?;
    labelled_lines(
        &mut chart,
        spectra.iter().map(|(label, f, a)| (label.as_str(), f.iter().zip(a).map(move |(x, y)| (*x, y.max(lo))))),
    )?;
    root.present().map_err(err)
}

/// The torque (force) each joint must receive and the power it takes, every case.
pub fn torque_and_power(path: &Path, cases: &Cases, revolute: &[bool]) -> Result<()> {
    let tr = cases[0].1;
    let n = tr.coordinates.len();
    let root = SVGBackend::new(path, (1120, 300 * n as u32)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let areas = root.split_evenly((n, 2));
    for j in 0..n {
        let name = &tr.coordinates[j];
        let lines: Vec<_> =
            cases.iter().map(|(l, c)| (l.to_string(), c.t.as_slice(), c.required[j].as_slice())).collect();
        let what = unit(revolute[j], "torque", "force");
        panel(
            &areas[2 * j],
            &format!("Required {what} at {name}"),
            "t (s)",
            &format!("{what} ({})", unit(revolute[j], "N m", "N")),
            &lines,
        )?;
        let lines: Vec<_> = cases.iter().map(|(l, c)| (l.to_string(), c.t.as_slice(), c.power[j].as_slice())).collect();
        panel(&areas[2 * j + 1], &format!("Power at {name}"), "t (s)", "power (W)", &lines)?;
    }
    root.present().map_err(err)
}

/// Vibration as modes along the path, for coordinate `j`: per case the linearised natural
/// frequency of each mode against t (line), the peak of the short-time spectrum of the run's
/// oscillation (dots) and the FFT peak over the vibration window (dashed, from `from`); and the
/// modes' damping ratios with the one measured from the decay (dashed).
pub fn modes(path: &Path, cases: &[CaseResult], j: usize, from: f64) -> Result<()> {
    let root = SVGBackend::new(path, (1120, 480)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let halves = root.split_evenly((1, 2));
    let name = &cases[0].trajectory.coordinates[j];
    let t_end = cases.iter().filter_map(|c| c.trajectory.t.last()).fold(0.0f64, |a, b| a.max(*b));
    let vib = |c: &CaseResult| c.vibration.iter().find(|v| &v.coordinate == name).cloned();
    fn stft<'c>(c: &'c CaseResult, name: &str) -> Option<&'c crate::modes::ShortTimePeaks> {
        c.modes.as_ref().and_then(|m| m.short_time.iter().find(|s| s.coordinate == name))
    }
    let mut f_series: Vec<&[f64]> = vec![];
    for c in cases {
        f_series.extend(c.modes.iter().flat_map(|m| m.modes.iter().map(|m| m.frequency_hz.as_slice())));
        f_series.extend(stft(c, name).map(|s| s.frequency_hz.as_slice()));
    }
    let peaks: Vec<f64> = cases.iter().filter_map(|c| vib(c).map(|v| v.frequency)).collect();
    f_series.push(&peaks);
    let (f0, f1) = range(&f_series);
    let title = format!("Modal frequency along the path and the run's vibration of {name}");
    let mut chart = time_axes(&halves[0], &title, "frequency (Hz)", t_end, (f0, f1))?;
    for (i, c) in cases.iter().enumerate() {
        let col = COLOURS[i % COLOURS.len()];
        for (t, m) in c.modes.iter().flat_map(|m| m.modes.iter().map(move |mode| (&m.t, mode))) {
            chart
                .draw_series(LineSeries::new(strided(t, &m.frequency_hz), col.stroke_width(2)))
                .map_err(err)?
                .label(format!("{}: linearised mode ({} drive)", c.label, m.spring))
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], col.stroke_width(2)));
        }
        if let Some(s) = stft(c, name) {
            chart
                .draw_series(s.t.iter().zip(&s.frequency_hz).map(|(t, f)| Circle::new((*t, *f), 2, col.filled())))
                .map_err(err)?
                .label(format!("{}: short-time spectrum peak ({} s windows)", c.label, s.window_s))
                .legend(move |(x, y)| Circle::new((x + 9, y), 3, col.filled()));
        }
        if let Some(v) = vib(c) {
            let dashes =
                DashedLineSeries::new(vec![(from, v.frequency), (t_end, v.frequency)], 6, 4, col.stroke_width(1));
            chart
                .draw_series(dashes)
                .map_err(err)?
                .label(format!("{}: FFT peak, t >= {from} s ({:.1} Hz)", c.label, v.frequency))
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], col.stroke_width(1)));
        }
    }
    legend(&mut chart, SeriesLabelPosition::LowerRight, Some(11))?;
    let mut z_series: Vec<&[f64]> = vec![];
    for c in cases {
        z_series.extend(c.modes.iter().flat_map(|m| m.modes.iter().map(|m| m.damping_ratio.as_slice())));
    }
    let decay: Vec<f64> = cases.iter().filter_map(|c| vib(c).and_then(|v| v.damping_ratio)).collect();
    z_series.push(&decay);
    let (z0, z1) = range(&z_series);
    let title = format!("Damping ratio of the modes ({name})");
    let mut chart = time_axes(&halves[1], &title, "damping ratio", t_end, (z0, z1))?;
    for (i, c) in cases.iter().enumerate() {
        let col = COLOURS[i % COLOURS.len()];
        if let Some(m) = &c.modes {
            for mode in &m.modes {
                chart
                    .draw_series(LineSeries::new(strided(&m.t, &mode.damping_ratio), col.stroke_width(1)))
                    .map_err(err)?
                    .label(format!(
                        "{}: linearised LuGre ({} drive), weighted mean {:.4}",
                        c.label, mode.spring, mode.window_effective_damping_ratio
                    ))
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], col.stroke_width(2)));
            }
        }
        if let Some(z) = vib(c).and_then(|v| v.damping_ratio) {
            chart
                .draw_series(DashedLineSeries::new(vec![(from, z), (t_end, z)], 6, 4, col.stroke_width(2)))
                .map_err(err)?
                .label(format!("{}: from the decay, t >= {from} s ({z:.4})", c.label))
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], col.stroke_width(1)));
        }
    }
    legend(&mut chart, SeriesLabelPosition::UpperLeft, Some(11))?;
    root.present().map_err(err)
}

#[cfg(test)]
mod tests {
    /// A coordinate held constant by a constraint, up to round-off, gets a readable axis; a
    /// small quantity that varies (a residual of 1e-11) keeps its own scale.
    #[test]
    fn axis_ranges() {
        let held = [0.5, 0.5 + 1e-16, 0.5 - 2e-16];
        let (lo, hi) = super::range(&[&held]);
        assert!(lo <= 0.475 && hi >= 0.525, "{lo} {hi}");
        let residual = [1e-11, -3e-11, 2e-11];
        let (lo, hi) = super::range(&[&residual]);
        assert!(lo < -3e-11 && hi > 2e-11 && hi - lo < 1e-10, "{lo} {hi}");
    }
}
