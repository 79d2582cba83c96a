//! Line charts as SVG for `documentation/index.html`, drawn by `plotters`
//! through its SVG backend: axes, ticks, tick labels and the legend come
//! from a crate made for the job instead of hand-written layout code, and
//! with its default features off (no bitmap, no font files) it adds only
//! plotters' own crates and num-traits to build-fmu. The SVG names a font
//! family and leaves the text to the browser.

use std::ops::Range;

use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::prelude::*;

/// Pixels of one chart.
const SIZE: (u32, u32) = (640, 400);

/// Line colours, told apart also by readers with a colour-vision deficiency
/// (the Okabe–Ito palette).
const COLOURS: [RGBColor; 4] = [RGBColor(0, 114, 178), RGBColor(230, 159, 0), RGBColor(0, 158, 115), RGBColor(213, 94, 0)];

/// One line of a chart.
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
}

/// A chart: its axis labels (with their SI units) and its lines.
pub struct Chart {
    pub x_label: &'static str,
    pub y_label: &'static str,
    /// A logarithmic x axis (positive x only).
    pub log_x: bool,
    pub series: Vec<Series>,
}

impl Chart {
    /// The chart as an `<svg>` element.
    pub fn svg(&self) -> Result<String, String> {
        let (x, y) = (self.range(|p| p.0), self.range(|p| p.1));
        // Forces and powers from 0: their size reads off the axis.
        let y = pad(y.start.min(0.0)..y.end.max(0.0));
        let mut svg = String::new();
        let drawn = if self.log_x { self.draw(&mut svg, x.log_scale(), y) } else { self.draw(&mut svg, pad(x), y) };
        drawn.map_err(|e| format!("plot '{}': {e}", self.y_label))?;
        Ok(svg)
    }

    /// The smallest and the largest coordinate `of` the points.
    fn range(&self, of: impl Fn(&(f64, f64)) -> f64) -> Range<f64> {
        let values = self.series.iter().flat_map(|s| s.points.iter().map(&of));
        values.fold(f64::INFINITY..f64::NEG_INFINITY, |r, x| r.start.min(x)..r.end.max(x))
    }

    fn draw<X>(&self, svg: &mut String, x: X, y: Range<f64>) -> Result<(), Box<dyn std::error::Error + '_>>
    where
        X: AsRangedCoord<Value = f64>,
        X::CoordDescType: ValueFormatter<f64>,
    {
        let root = SVGBackend::with_string(svg, SIZE).into_drawing_area();
        root.fill(&WHITE)?;
        let mut chart = ChartBuilder::on(&root)
            .margin(12)
            .margin_right(30)
            .x_label_area_size(48)
            .y_label_area_size(72)
            .build_cartesian_2d(x, y.clone())?;
        chart
            .configure_mesh()
            .x_desc(self.x_label)
            .y_desc(self.y_label)
            .x_label_formatter(&|x| tick(*x))
            .y_label_formatter(&|y| tick(*y))
            .label_style(("sans-serif", 14))
            .axis_desc_style(("sans-serif", 16))
            .light_line_style(WHITE)
            .draw()?;
        // The zero line: the sign of the force or power at a glance.
        if y.start < 0.0 && y.end > 0.0 {
            let x = chart.x_range();
            chart.draw_series(LineSeries::new([(x.start, 0.0), (x.end, 0.0)], BLACK.mix(0.3)))?;
        }
        for (k, s) in self.series.iter().enumerate() {
            let colour = COLOURS[k % COLOURS.len()];
            chart
                .draw_series(LineSeries::new(s.points.iter().copied(), colour.stroke_width(2)))?
                .label(&s.label)
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], colour.stroke_width(2)));
        }
        chart
            .configure_series_labels()
            .position(self.legend_corner())
            .label_font(("sans-serif", 14))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.4))
            .draw()?;
        root.present()?;
        Ok(())
    }
}

impl Chart {
    /// The upper corner the lines leave emptier, for the legend: the one
    /// with fewer points in the top third and the outer third of the width.
    fn legend_corner(&self) -> SeriesLabelPosition {
        let at = |x: f64| if self.log_x { libm::log10(x) } else { x };
        let (x, y) = (self.range(|p| at(p.0)), self.range(|p| p.1));
        let top = |p: &&(f64, f64)| p.1 > y.end - (y.end - y.start) / 3.0;
        let points = || self.series.iter().flat_map(|s| s.points.iter()).filter(top);
        let left = points().filter(|p| at(p.0) < x.start + (x.end - x.start) / 3.0).count();
        let right = points().filter(|p| at(p.0) > x.end - (x.end - x.start) / 3.0).count();
        if left <= right {
            SeriesLabelPosition::UpperLeft
        } else {
            SeriesLabelPosition::UpperRight
        }
    }
}

/// A tick label: the value to six decimals at most, without trailing zeros.
fn tick(x: f64) -> String {
    let s = format!("{:.6}", x + 0.0);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.into()
    }
}

/// `r` widened by 5 % on each side (by 1 where it is a point).
fn pad(r: Range<f64>) -> Range<f64> {
    let margin = if r.end > r.start { 0.05 * (r.end - r.start) } else { 1.0 };
    r.start - margin..r.end + margin
}
