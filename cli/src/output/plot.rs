//! SVG plots with `plotters`: trajectories in the plane and forces over time.

use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// One named line of a plot.
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
}

/// A magnified window drawn inside a path plot, over its empty middle: the
/// same series' points that fall in `window`, each line's last point marked.
pub struct Inset {
    pub title: String,
    /// `(x0, x1, y0, y1)` in data units, drawn with equal axes.
    pub window: (f64, f64, f64, f64),
    /// The lines, in the order (and so the colours) of the main plot's.
    pub series: Vec<Series>,
}

const COLORS: [RGBColor; 4] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
];

/// Plots `series` into an SVG file at `path`. `equal_axes` gives both axes
/// the same scale (for paths in the plane).
pub fn line_plot(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    equal_axes: bool,
) -> Result<(), String> {
    let legend = SeriesLabelPosition::MiddleRight;
    plot_with(
        path,
        title,
        (x_label, y_label),
        series,
        equal_axes,
        legend,
        None,
    )
}

/// [`line_plot`] with the legend at `legend`, for data that leaves the
/// middle right of the plot no room.
pub fn line_plot_with_legend(
    path: &Path,
    title: &str,
    (x_label, y_label): (&str, &str),
    series: &[Series],
    equal_axes: bool,
    legend: SeriesLabelPosition,
) -> Result<(), String> {
    plot_with(
        path,
        title,
        (x_label, y_label),
        series,
        equal_axes,
        legend,
        None,
    )
}

/// [`line_plot`] of paths in the plane (equal axes) with `inset` drawn in
/// the middle of the canvas, where a closed path leaves room.
pub fn path_plot_with_inset(
    path: &Path,
    title: &str,
    series: &[Series],
    inset: &Inset,
) -> Result<(), String> {
    let legend = SeriesLabelPosition::MiddleRight;
    plot_with(
        path,
        title,
        ("x [m]", "y [m]"),
        series,
        true,
        legend,
        Some(inset),
    )
}

fn plot_with(
    path: &Path,
    title: &str,
    (x_label, y_label): (&str, &str),
    series: &[Series],
    equal_axes: bool,
    legend: SeriesLabelPosition,
    inset: Option<&Inset>,
) -> Result<(), String> {
    let fail = |e: &dyn std::fmt::Display| format!("error: cannot plot `{}`: {e}", path.display());
    let (mut x0, mut x1, mut y0, mut y1) = bounds(series);
    if equal_axes {
        let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
        let half = ((x1 - x0).max(y1 - y0)) / 2.0;
        (x0, x1, y0, y1) = (cx - half, cx + half, cy - half, cy + half);
    }
    let size = if equal_axes { (640, 640) } else { (800, 480) };
    let root = SVGBackend::new(path, size).into_drawing_area();
    root.fill(&WHITE).map_err(|e| fail(&e))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| fail(&e))?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .draw()
        .map_err(|e| fail(&e))?;
    for (i, s) in series.iter().enumerate() {
        let color = COLORS[i % COLORS.len()];
        chart
            .draw_series(LineSeries::new(
                s.points.iter().copied(),
                color.stroke_width(2),
            ))
            .map_err(|e| fail(&e))?
            .label(s.label.clone())
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
            });
    }
    chart
        .configure_series_labels()
        .position(legend)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(|e| fail(&e))?;
    if let Some(inset) = inset {
        // 42 % of the canvas a side, left of the legend and inside the unit
        // circle of Fig. 9.
        let (w, h) = (size.0 as f64, size.1 as f64);
        let area = root.clone().shrink(
            ((0.26 * w) as u32, (0.26 * h) as u32),
            ((0.42 * w) as u32, (0.42 * h) as u32),
        );
        draw_inset(&area, inset).map_err(|e| fail(&e))?;
    }
    root.present().map_err(|e| fail(&e))
}

/// The inset's framed chart on `area`: the lines within its window, and a
/// dot where each ends.
fn draw_inset<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    inset: &Inset,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    area.fill(&WHITE)?;
    let (x0, x1, y0, y1) = inset.window;
    let mut chart = ChartBuilder::on(area)
        .caption(&inset.title, ("sans-serif", 13))
        .margin(6)
        .x_label_area_size(24)
        .y_label_area_size(48)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    chart
        .configure_mesh()
        .x_labels(5)
        .y_labels(5)
        .label_style(("sans-serif", 10))
        .draw()?;
    let inside = |&(x, y): &(f64, f64)| x >= x0 && x <= x1 && y >= y0 && y <= y1;
    for (i, s) in inset.series.iter().enumerate() {
        let color = COLORS[i % COLORS.len()];
        chart.draw_series(LineSeries::new(
            s.points.iter().copied().filter(inside),
            color.stroke_width(2),
        ))?;
        if let Some(&end) = s.points.last().filter(|p| inside(p)) {
            chart.draw_series([Circle::new(end, 4, color.filled())])?;
        }
    }
    area.draw(&Rectangle::new(
        [
            (0, 0),
            (
                area.dim_in_pixel().0 as i32 - 1,
                area.dim_in_pixel().1 as i32 - 1,
            ),
        ],
        BLACK.stroke_width(1),
    ))?;
    Ok(())
}

/// The data's range with a 5 % margin (and a unit range for flat data).
fn bounds(series: &[Series]) -> (f64, f64, f64, f64) {
    let pts = || series.iter().flat_map(|s| s.points.iter());
    let fold = |f: fn(&(f64, f64)) -> f64| {
        pts()
            .map(f)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(v), hi.max(v))
            })
    };
    let pad = |(lo, hi): (f64, f64)| {
        if !lo.is_finite() {
            return (0.0, 1.0);
        }
        let span = if hi - lo > 1e-12 { hi - lo } else { 1.0 };
        (lo - 0.05 * span, hi + 0.05 * span)
    };
    let (x0, x1) = pad(fold(|p| p.0));
    let (y0, y1) = pad(fold(|p| p.1));
    (x0, x1, y0, y1)
}
