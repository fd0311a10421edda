//! SVG plots with labelled axes (plotters' SVG backend; text is written as SVG `<text>`, so no
//! system font is needed). A figure is a stack of panels sharing nothing but the width.

use plotters::prelude::*;

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    /// Small dots (section points, bifurcation diagrams).
    Dots,
    /// Visible markers (sparse points).
    Markers,
    /// A polyline through the points in order.
    Line,
    /// A thin polyline (reference lines such as the diagonal).
    Thin,
}

/// One data series of a panel.
#[derive(Debug, Clone)]
pub struct Series {
    pub label: Option<String>,
    pub style: Style,
    pub points: Vec<(f64, f64)>,
}

impl Series {
    pub fn new(style: Style, points: Vec<(f64, f64)>) -> Self {
        Self {
            label: None,
            style,
            points,
        }
    }

    pub fn labelled(mut self, label: impl Into<String>) -> Self {
        self.label = Some(label.into());
        self
    }
}

/// One panel: title, axis labels, series, and an optional fixed range.
#[derive(Debug, Clone, Default)]
pub struct Panel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    pub x_range: Option<(f64, f64)>,
    pub y_range: Option<(f64, f64)>,
    /// Relative height in the figure (default 1).
    pub weight: Option<f64>,
}

impl Panel {
    pub fn new(title: &str, x_label: &str, y_label: &str) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            ..Default::default()
        }
    }

    pub fn with(mut self, series: Series) -> Self {
        self.series.push(series);
        self
    }
}

const COLORS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(80, 80, 80),
];

/// The range of the finite values, padded by 3 %, never empty.
fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let span = hi - lo;
    let pad = if span > 0.0 {
        0.03 * span
    } else {
        0.5 * lo.abs().max(1e-12)
    };
    (lo - pad, hi + pad)
}

/// A tick label with as many digits as the axis span needs (plotters' default shows `0.0` for
/// every tick of a span of 1e-5).
pub fn tick(v: f64, span: f64) -> String {
    if v == 0.0 || v.abs() < 1e-6 * span {
        return "0".into();
    }
    let mag = v.abs().log10().floor();
    if !(-3.0..5.0).contains(&mag) {
        // Digits enough to tell ticks a tenth of the span apart.
        let digits = ((v.abs() / span * 10.0).log10().ceil()).clamp(1.0, 8.0) as usize;
        return format!("{v:.digits$e}");
    }
    let decimals = (-(span / 10.0).log10().floor()).clamp(0.0, 12.0) as usize;
    format!("{v:.decimals$}")
}

type PlotResult = Result<(), String>;

fn err<E: std::fmt::Debug>(e: E) -> String {
    format!("plot: {e:?}")
}

type Chart<'a, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// A chart with its caption, labelled axes and tick labels drawn; `grid` draws the light grid
/// lines of a panel (a category map has none).
fn axes<'a, DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    [title, x_label, y_label]: [&str; 3],
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
    grid: bool,
) -> Result<Chart<'a, DB>, String> {
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(78)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(err)?;
    let x_tick = |v: &f64| tick(*v, x1 - x0);
    let y_tick = |v: &f64| tick(*v, y1 - y0);
    let mut mesh = chart.configure_mesh();
    mesh.x_desc(x_label)
        .y_desc(y_label)
        .x_labels(8)
        .y_labels(if grid { 6 } else { 8 })
        .x_label_formatter(&x_tick)
        .y_label_formatter(&y_tick)
        .label_style(("sans-serif", 12))
        .axis_desc_style(("sans-serif", 14));
    if grid {
        mesh.light_line_style(WHITE);
    } else {
        mesh.disable_mesh();
    }
    mesh.draw().map_err(err)?;
    Ok(chart)
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    panel: &Panel,
) -> PlotResult {
    let xs = panel
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.0));
    let ys = panel
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.1));
    let (x0, x1) = panel.x_range.unwrap_or_else(|| range(xs));
    let (y0, y1) = panel.y_range.unwrap_or_else(|| range(ys));
    let mut chart = axes(
        area,
        [&panel.title, &panel.x_label, &panel.y_label],
        (x0, x1),
        (y0, y1),
        true,
    )?;
    let inside = |&(x, y): &(f64, f64)| x >= x0 && x <= x1 && y >= y0 && y <= y1;
    let mut legend = false;
    for (i, s) in panel.series.iter().enumerate() {
        let color = COLORS[i % COLORS.len()];
        let finite: Vec<(f64, f64)> = s
            .points
            .iter()
            .copied()
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .collect();
        let anno = match s.style {
            Style::Dots => {
                // One dot per pixel: a dense diagram stays a small file.
                let mut seen = std::collections::HashSet::new();
                let dots: Vec<(f64, f64)> = finite
                    .iter()
                    .copied()
                    .filter(|p| inside(p) && seen.insert(chart.backend_coord(p)))
                    .collect();
                chart
                    .draw_series(dots.into_iter().map(|p| Circle::new(p, 1, color.filled())))
                    .map_err(err)?
            }
            Style::Markers => chart
                .draw_series(
                    finite
                        .iter()
                        .filter(|p| inside(p))
                        .map(|&p| Circle::new(p, 3, color.filled())),
                )
                .map_err(err)?,
            Style::Line => chart
                .draw_series(LineSeries::new(finite, color.stroke_width(2)))
                .map_err(err)?,
            Style::Thin => chart
                .draw_series(LineSeries::new(finite, color.stroke_width(1)))
                .map_err(err)?,
        };
        if let Some(label) = &s.label {
            legend = true;
            anno.label(label.as_str()).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 16, y)], color.stroke_width(2))
            });
        }
    }
    if legend {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 12))
            .draw()
            .map_err(err)?;
    }
    Ok(())
}

/// Renders panels stacked vertically into an SVG document of the given width and total height.
pub fn render_svg(panels: &[Panel], width: u32, height: u32) -> Result<String, String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let weights: Vec<f64> = panels.iter().map(|p| p.weight.unwrap_or(1.0)).collect();
        let total: f64 = weights.iter().sum();
        let mut rest = root.clone();
        for (i, panel) in panels.iter().enumerate() {
            if i + 1 == panels.len() {
                draw_panel(&rest, panel)?;
            } else {
                let h = (height as f64 * weights[i] / total).round() as u32;
                let (top, bottom) = rest.split_vertically(h);
                draw_panel(&top, panel)?;
                rest = bottom;
            }
        }
        root.present().map_err(err)?;
    }
    Ok(svg)
}

/// A map of categories over a grid (row by row, x fastest), with curves drawn over it.
#[derive(Debug, Clone)]
pub struct CategoryMap {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub xs: Vec<f64>,
    pub ys: Vec<f64>,
    /// The category of each cell, as an index into `categories`; `xs.len() * ys.len()` of them.
    pub cells: Vec<usize>,
    /// Legend labels and fill colours (RGB) of the categories.
    pub categories: Vec<(String, (u8, u8, u8))>,
    /// Curves over the map, drawn with visible markers and a line.
    pub overlay: Vec<Series>,
}

/// Cell edges: midway between neighbouring values, half a step beyond the ends.
fn edges(values: &[f64]) -> Vec<f64> {
    let n = values.len();
    if n < 2 {
        let v = values.first().copied().unwrap_or(0.0);
        let half = 0.5 * v.abs().max(1e-12) * 1e-3;
        return vec![v - half, v + half];
    }
    let mut e = Vec::with_capacity(n + 1);
    e.push(values[0] - 0.5 * (values[1] - values[0]));
    e.extend(values.windows(2).map(|w| 0.5 * (w[0] + w[1])));
    e.push(values[n - 1] + 0.5 * (values[n - 1] - values[n - 2]));
    e
}

/// Renders a category map as SVG, with a legend of the categories that occur (and of the
/// labelled overlay curves) to the right of the map.
pub fn render_category_map(map: &CategoryMap, width: u32, height: u32) -> Result<String, String> {
    let (nx, ny) = (map.xs.len(), map.ys.len());
    if map.cells.len() != nx * ny {
        return Err(format!(
            "plot: {} cells for a {nx} × {ny} grid",
            map.cells.len()
        ));
    }
    let (ex, ey) = (edges(&map.xs), edges(&map.ys));
    let (x0, x1, y0, y1) = (ex[0], ex[nx], ey[0], ey[ny]);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let legend_width = 270.min(width / 3);
        let (plot_area, legend_area) = root.split_horizontally(width - legend_width);
        let mut chart = axes(
            &plot_area,
            [&map.title, &map.x_label, &map.y_label],
            (x0, x1),
            (y0, y1),
            false,
        )?;
        let colour = |k: usize| {
            let (r, g, b) = map.categories.get(k).map_or((0, 0, 0), |c| c.1);
            RGBColor(r, g, b)
        };
        // Runs of equal cells along x are one rectangle: a 200 × 200 map stays a small file.
        let mut rects = Vec::new();
        for iy in 0..ny {
            let row = &map.cells[iy * nx..(iy + 1) * nx];
            let mut start = 0;
            for ix in 1..=nx {
                if ix == nx || row[ix] != row[start] {
                    rects.push(Rectangle::new(
                        [(ex[start], ey[iy]), (ex[ix], ey[iy + 1])],
                        colour(row[start]).filled(),
                    ));
                    start = ix;
                }
            }
        }
        chart.draw_series(rects).map_err(err)?;
        let mut labels: Vec<(String, RGBColor, bool)> = Vec::new();
        for (k, (label, _)) in map.categories.iter().enumerate() {
            if map.cells.contains(&k) {
                labels.push((label.clone(), colour(k), true));
            }
        }
        for (i, s) in map.overlay.iter().enumerate() {
            // The first curve black (as every map has drawn it), further ones in colour.
            let ink = [BLACK, COLORS[1], COLORS[3], COLORS[4]][i % 4];
            let points: Vec<(f64, f64)> = s
                .points
                .iter()
                .copied()
                .filter(|p| p.0.is_finite() && p.1.is_finite())
                .collect();
            chart
                .draw_series(LineSeries::new(points.clone(), ink.stroke_width(2)))
                .map_err(err)?;
            chart
                .draw_series(points.iter().map(|&p| Circle::new(p, 4, WHITE.filled())))
                .map_err(err)?;
            chart
                .draw_series(
                    points
                        .iter()
                        .map(|&p| Circle::new(p, 4, ink.stroke_width(2))),
                )
                .map_err(err)?;
            if let Some(label) = &s.label {
                labels.push((label.clone(), ink, false));
            }
        }
        for (i, (label, c, filled)) in labels.iter().enumerate() {
            let y = 60 + 26 * i as i32;
            if *filled {
                legend_area
                    .draw(&Rectangle::new([(8, y), (26, y + 16)], c.filled()))
                    .map_err(err)?;
            } else {
                // A curve: a line through a marker, as drawn on the map.
                legend_area
                    .draw(&PathElement::new(
                        vec![(4, y + 8), (30, y + 8)],
                        c.stroke_width(2),
                    ))
                    .map_err(err)?;
                legend_area
                    .draw(&Circle::new((17, y + 8), 4, WHITE.filled()))
                    .map_err(err)?;
                legend_area
                    .draw(&Circle::new((17, y + 8), 4, c.stroke_width(2)))
                    .map_err(err)?;
            }
            legend_area
                .draw(&Text::new(
                    label.as_str(),
                    (34, y + 2),
                    ("sans-serif", 13).into_font(),
                ))
                .map_err(err)?;
        }
        root.present().map_err(err)?;
    }
    Ok(svg)
}
