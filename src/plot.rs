//! Line plots as PNG (plotters), for the experiment's figures.

use anyhow::anyhow;
use plotters::prelude::*;
use plotters::style::{register_font, FontStyle};
use std::path::Path;
use std::sync::OnceLock;

const FONT_PATHS: &[&str] = &[
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/TTF/DejaVuSans.ttf",
];

fn font() -> anyhow::Result<()> {
    // Registered once per process; the outcome is kept as text, which every later call repeats.
    static FONT: OnceLock<Result<(), &str>> = OnceLock::new();
    let outcome = FONT.get_or_init(|| {
        let bytes = FONT_PATHS
            .iter()
            .find_map(|p| std::fs::read(p).ok())
            .ok_or("no DejaVu Sans font found for plot labels: install the Debian package fonts-dejavu-core")?;
        register_font("sans-serif", FontStyle::Normal, Box::leak(bytes.into_boxed_slice()))
            .map_err(|_| "the DejaVu Sans font file is not a usable TrueType font")
    });
    outcome.map_err(anyhow::Error::msg)
}

pub struct Series<'a> {
    pub name: &'a str,
    pub points: &'a [(f64, f64)],
    pub color: RGBColor,
}

pub const COLORS: [RGBColor; 5] = [
    RGBColor(0, 0, 0),
    RGBColor(214, 39, 40),
    RGBColor(31, 119, 180),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
];

/// One chart of several lines, with a legend.
pub fn lines(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
) -> anyhow::Result<()> {
    font()?;
    let fail = |e: &dyn std::fmt::Display| anyhow!("cannot draw {}: {e}", path.display());
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for s in series {
        for &(x, y) in s.points {
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
    }
    if x0.partial_cmp(&x1) != Some(std::cmp::Ordering::Less) {
        // Empty or single-point data: any sensible window.
        (x0, x1) = (0.0, 1.0);
        if !(y0.is_finite() && y1.is_finite()) {
            (y0, y1) = (0.0, 1.0);
        }
    }
    let pad = ((y1 - y0) * 0.08).max(0.1);
    // Room below the data for the legend, so it never hides a line: its height in pixels
    // (about 22 per entry) as a share of the plot area's roughly 440.
    let legend_share = (20.0 + 22.0 * series.len() as f64) / 440.0;
    let below = pad + (y1 - y0 + 2.0 * pad) * legend_share / (1.0 - legend_share);
    let root = BitMapBackend::new(path, (1000, 560)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| fail(&e))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 24))
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(60)
        .build_cartesian_2d(x0..x1, (y0 - below)..(y1 + pad))
        .map_err(|e| fail(&e))?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .label_style(("sans-serif", 15))
        .draw()
        .map_err(|e| fail(&e))?;
    for s in series {
        let color = s.color;
        chart
            .draw_series(LineSeries::new(
                s.points.iter().copied(),
                color.stroke_width(2),
            ))
            .map_err(|e| fail(&e))?
            .label(s.name)
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 24, y)], color.stroke_width(2)));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 15))
        .position(SeriesLabelPosition::LowerRight)
        .draw()
        .map_err(|e| fail(&e))?;
    root.present().map_err(|e| fail(&e))
}

/// One box per group: the box from the first to the third quartile with the median, whiskers
/// to the 5th and 95th percentiles, each group's name under it.
pub fn boxes(
    path: &Path,
    title: &str,
    y_label: &str,
    groups: &[(String, Vec<f64>)],
) -> anyhow::Result<()> {
    font()?;
    let fail = |e: &dyn std::fmt::Display| anyhow!("cannot draw {}: {e}", path.display());
    let stats: Vec<Option<[f64; 5]>> = groups
        .iter()
        .map(|(_, v)| {
            let mut s: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
            s.sort_by(f64::total_cmp);
            (!s.is_empty()).then(|| {
                [0.05, 0.25, 0.5, 0.75, 0.95].map(|q| crate::benchmark::stats::quantile(&s, q))
            })
        })
        .collect();
    let top = stats.iter().flatten().map(|q| q[4]).fold(0.0, f64::max);
    let top = if top > 0.0 { top * 1.08 } else { 1.0 };
    let n = groups.len().max(1) as f64;
    let root = BitMapBackend::new(path, (1200, 600)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| fail(&e))?;
    let names: Vec<String> = groups.iter().map(|(name, _)| name.clone()).collect();
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 24))
        .margin(12)
        .x_label_area_size(60)
        .y_label_area_size(60)
        .build_cartesian_2d(-0.5..n - 0.5, 0.0..top)
        .map_err(|e| fail(&e))?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(groups.len())
        .x_label_formatter(&|x| {
            let i = x.round();
            if (x - i).abs() < 1e-6 && i >= 0.0 {
                names.get(i as usize).cloned().unwrap_or_default()
            } else {
                String::new()
            }
        })
        .y_desc(y_label)
        .label_style(("sans-serif", 13))
        .draw()
        .map_err(|e| fail(&e))?;
    for (i, q) in stats.iter().enumerate() {
        let Some([p5, q1, med, q3, p95]) = *q else {
            continue;
        };
        let x = i as f64;
        let color = COLORS[1 + i % (COLORS.len() - 1)];
        chart
            .draw_series([
                Rectangle::new([(x - 0.3, q1), (x + 0.3, q3)], color.mix(0.25).filled()),
                Rectangle::new([(x - 0.3, q1), (x + 0.3, q3)], color.stroke_width(2)),
            ])
            .map_err(|e| fail(&e))?;
        chart
            .draw_series([
                PathElement::new([(x - 0.3, med), (x + 0.3, med)], BLACK.stroke_width(3)),
                PathElement::new([(x, q3), (x, p95)], color.stroke_width(2)),
                PathElement::new([(x, q1), (x, p5)], color.stroke_width(2)),
                PathElement::new([(x - 0.15, p95), (x + 0.15, p95)], color.stroke_width(2)),
                PathElement::new([(x - 0.15, p5), (x + 0.15, p5)], color.stroke_width(2)),
            ])
            .map_err(|e| fail(&e))?;
    }
    root.present().map_err(|e| fail(&e))
}
