//! A sweep's figures, drawn from its rows alone (so a merged sweep draws the same ones): over two
//! numeric axes a feasibility map (one per friction value), over one each limited quantity's peak
//! against the axis with its limit drawn.

use std::path::Path;

use plotters::prelude::*;

use crate::plots::{err, grid, legend, COLOURS};
use crate::sweep::results::Results;
use crate::sweep::spec::{Axis, Values};

type Result<T> = std::result::Result<T, String>;

const FEASIBLE: RGBColor = RGBColor(196, 232, 196);
const INFEASIBLE: RGBColor = RGBColor(246, 214, 214);
const NOT_RUN: RGBColor = RGBColor(200, 200, 200);
/// Markers of the binding limits, one colour per limit.
const MARKS: [RGBColor; 6] = [
    RGBColor(200, 30, 30),
    RGBColor(20, 90, 200),
    RGBColor(30, 140, 60),
    RGBColor(150, 60, 170),
    RGBColor(220, 130, 0),
    RGBColor(90, 90, 90),
];

/// The friction values a figure is split by: `[(file suffix, title part, value)]`.
fn friction_panels(axes: &[Axis]) -> Vec<(String, String, Option<&'static str>)> {
    match axes.iter().find(|a| a.name == "friction").map(|a| &a.values) {
        Some(Values::Friction(v)) if v.len() > 1 => v
            .iter()
            .map(|on| {
                let s = if *on { "on" } else { "off" };
                (format!("_friction_{s}"), format!(", friction {s}"), Some(s))
            })
            .collect(),
        _ => vec![(String::new(), String::new(), None)],
    }
}

fn numeric(axes: &[Axis]) -> Vec<(&str, &[f64])> {
    axes.iter()
        .filter_map(|a| match &a.values {
            Values::Numbers(v) => Some((a.name.as_str(), v.as_slice())),
            Values::Friction(_) => None,
        })
        .collect()
}

/// Draws the figures a sweep's axes allow into `dir`; returns their file names.
pub fn draw(r: &Results, dir: &Path) -> Result<Vec<String>> {
    let axes = numeric(&r.layout.axes);
    let mut names = Vec::new();
    match axes.as_slice() {
        [x, y] => {
            for (suffix, title, friction) in friction_panels(&r.layout.axes) {
                let name = format!("feasibility_map{suffix}.svg");
                map(r, *x, *y, friction, &format!("{}: feasible cases{title}", r.layout.model), &dir.join(&name))?;
                names.push(name);
            }
        }
        [x] => {
            let name = "peaks.svg".to_string();
            peaks(r, *x, &dir.join(&name))?;
            names.push(name);
        }
        _ => {}
    }
    Ok(names)
}

/// The rows of a friction value (all rows when `None`).
fn selected<'a>(r: &'a Results, friction: Option<&str>) -> Vec<&'a Vec<String>> {
    let col = r.layout.columns.iter().position(|c| c.name == "friction");
    r.rows.iter().filter(|row| friction.is_none_or(|f| col.is_none_or(|k| row[k] == f))).collect()
}

fn map(
    r: &Results,
    (xn, xv): (&str, &[f64]),
    (yn, yv): (&str, &[f64]),
    friction: Option<&str>,
    title: &str,
    path: &Path,
) -> Result<()> {
    let col = |n: &str| r.layout.columns.iter().position(|c| c.name == n).ok_or(format!("no column {n}"));
    let (cx, cy, feasible, outcome) = (col(xn)?, col(yn)?, col("feasible")?, col("outcome")?);
    let (first, tightest) = (col("first_exceeded")?, col("tightest_limit")?);
    let rows = selected(r, friction);
    // The binding limit of each case: the first exceeded, or for a feasible case the tightest.
    let mut limits: Vec<String> = Vec::new();
    let mut cells = Vec::new();
    for row in &rows {
        let (Some(i), Some(j)) = (index(xv, &row[cx]), index(yv, &row[cy])) else { continue };
        let ok = row[feasible] == "true";
        let binding = if ok { &row[tightest] } else { &row[first] };
        let mark = (!binding.is_empty()).then(|| {
            limits.iter().position(|l| l == binding).unwrap_or_else(|| {
                limits.push(binding.clone());
                limits.len() - 1
            })
        });
        let fill = match (row[outcome].as_str(), ok) {
            ("failed", _) => NOT_RUN,
            (_, true) => FEASIBLE,
            _ => INFEASIBLE,
        };
        cells.push((i, j, fill, mark, ok));
    }
    let root = SVGBackend::new(path, (1040, 720)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let (area, side) = root.split_horizontally(800);
    let (nx, ny) = (xv.len() as f64, yv.len() as f64);
    let mut chart = ChartBuilder::on(&area)
        .caption(title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(-0.5..nx - 0.5, -0.5..ny - 0.5)
        .map_err(err)?;
    let label = |v: &[f64], x: f64| -> String {
        let k = x.round();
        if (x - k).abs() > 1e-6 || k < 0.0 || k as usize >= v.len() {
            return String::new();
        }
        format!("{:.4}", v[k as usize]).trim_end_matches('0').trim_end_matches('.').to_string()
    };
    chart
        .configure_mesh()
        .disable_mesh()
        .x_labels(xv.len().min(12))
        .y_labels(yv.len().min(12))
        .x_label_formatter(&|x| label(xv, *x))
        .y_label_formatter(&|y| label(yv, *y))
        .x_desc(xn)
        .y_desc(yn)
        .draw()
        .map_err(err)?;
    chart
        .draw_series(cells.iter().map(|&(i, j, fill, ..)| {
            let (x, y) = (i as f64, j as f64);
            Rectangle::new([(x - 0.5, y - 0.5), (x + 0.5, y + 0.5)], fill.filled())
        }))
        .map_err(err)?;
    let text = |s: &str, x: i32, y: i32| side.draw(&Text::new(s.to_string(), (x, y), ("sans-serif", 13)));
    let mut y = 60;
    for (k, name) in limits.iter().enumerate() {
        let c = MARKS[k % MARKS.len()];
        let mine: Vec<(f64, f64, bool)> =
            cells.iter().filter(|cell| cell.3 == Some(k)).map(|cell| (cell.0 as f64, cell.1 as f64, cell.4)).collect();
        chart
            .draw_series(mine.iter().map(|&(x, y, ok)| {
                // Filled: the limit this case exceeds first; open: the tightest of a feasible case.
                let style = if ok { c.stroke_width(2) } else { c.filled() };
                Circle::new((x, y), 5, style)
            }))
            .map_err(err)?;
        side.draw(&Circle::new((12, y + 6), 5, c.filled())).map_err(err)?;
        text(name, 24, y).map_err(err)?;
        y += 22;
    }
    y += 16;
    let key = [
        (FEASIBLE, "feasible; open mark: its"),
        (FEASIBLE, "  tightest limit"),
        (INFEASIBLE, "infeasible; filled mark: the"),
        (INFEASIBLE, "  limit exceeded first"),
        (NOT_RUN, "failed to run"),
    ];
    for (fill, line) in key {
        if !line.starts_with(' ') {
            side.draw(&Rectangle::new([(6, y), (18, y + 12)], fill.filled())).map_err(err)?;
        }
        text(line, 24, y).map_err(err)?;
        y += 18;
    }
    root.present().map_err(err)
}

/// The grid index of a cell's value (as results.csv writes it).
fn index(values: &[f64], cell: &str) -> Option<usize> {
    let v: f64 = cell.parse().ok()?;
    values.iter().position(|x| *x == v)
}

fn peaks(r: &Results, (xn, xv): (&str, &[f64]), path: &Path) -> Result<()> {
    // Each limited quantity; without limits, each joint's peak torque.
    let mut quantities: Vec<(String, String, String, Option<f64>)> =
        r.layout.limits.iter().map(|l| (l.column.clone(), l.what.clone(), l.unit.clone(), Some(l.limit))).collect();
    if quantities.is_empty() {
        for c in r.layout.columns.iter().filter(|c| c.name.starts_with("joint_") && c.name.ends_with("_torque_peak")) {
            let name = c.name.trim_start_matches("joint_").trim_end_matches("_torque_peak");
            quantities.push((c.name.clone(), format!("joint {name} peak torque"), c.unit.clone(), None));
        }
    }
    let (rows, cols) = grid(quantities.len());
    let root = SVGBackend::new(path, (560 * cols as u32, 320 * rows as u32 + 30)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let (top, body) = root.split_vertically(30);
    top.draw(&Text::new(format!("{}: peaks against {xn}", r.layout.model), (12, 6), ("sans-serif", 18)))
        .map_err(err)?;
    let panels = body.split_evenly((rows, cols));
    let cx = r.layout.columns.iter().position(|c| c.name == xn).ok_or("no axis column")?;
    for ((column, what, unit, limit), area) in quantities.iter().zip(&panels) {
        let Some(cy) = r.layout.columns.iter().position(|c| &c.name == column) else { continue };
        let mut series = Vec::new();
        for (_, label, friction) in friction_panels(&r.layout.axes) {
            let pts: Vec<(f64, f64)> = selected(r, friction)
                .iter()
                .filter_map(|row| Some((row[cx].parse::<f64>().ok()?, row[cy].parse::<f64>().ok()?)))
                .filter(|(_, y)| y.is_finite())
                .collect();
            series.push((label.trim_start_matches(", ").to_string(), pts));
        }
        let ys = series.iter().flat_map(|s| s.1.iter().map(|p| p.1)).chain(*limit);
        let (lo, hi) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| (a.min(y), b.max(y)));
        let (lo, hi) = if lo.is_finite() { (lo.min(0.0), hi.max(lo + 1e-12) * 1.08) } else { (0.0, 1.0) };
        let (x0, x1) =
            (xv.iter().copied().fold(f64::INFINITY, f64::min), xv.iter().copied().fold(f64::NEG_INFINITY, f64::max));
        let pad = if x1 > x0 { 0.03 * (x1 - x0) } else { 0.5 };
        let mut chart = ChartBuilder::on(area)
            .caption(what.as_str(), ("sans-serif", 15))
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(x0 - pad..x1 + pad, lo..hi)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc(xn)
            .y_desc(format!("peak ({unit})"))
            .light_line_style(WHITE.mix(0.0))
            .draw()
            .map_err(err)?;
        for (i, (label, pts)) in series.iter().enumerate() {
            let c = COLOURS[i % COLOURS.len()];
            let label = if label.is_empty() { "peak".to_string() } else { label.clone() };
            chart
                .draw_series(LineSeries::new(pts.iter().copied(), c.stroke_width(1)).point_size(3))
                .map_err(err)?
                .label(label)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2)));
        }
        if let Some(l) = limit {
            chart
                .draw_series(DashedLineSeries::new([(x0 - pad, *l), (x1 + pad, *l)], 6, 4, BLACK.stroke_width(1)))
                .map_err(err)?
                .label(format!("limit {l}"))
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], BLACK.stroke_width(1)));
        }
        legend(&mut chart, SeriesLabelPosition::UpperRight, Some(12))?;
    }
    root.present().map_err(err)
}
