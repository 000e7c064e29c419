//! Line plots with labelled, unit-carrying axes, rendered to SVG and PNG with `plotters`.
//!
//! A [`Figure`] is plain data (series, shaded bands, reference lines); [`Figure::svg`] and
//! [`Figure::png`] render it. PNG text needs a font registered with plotters ([`super::render`]): limbkit ships
//! DejaVu Sans (`assets/fonts/`, Bitstream Vera licence) and registers it on first use, so PNGs
//! look the same on every machine. Axis labels always carry their unit (`"knee angle [deg]"`).

use plotters::prelude::*;

use super::render::{render_png, render_svg};

/// A plot could not be rendered (a bug or degenerate data, never user input).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("cannot draw figure '{figure}': {reason}")]
pub struct PlotError {
    /// The figure's id.
    pub figure: String,
    /// What went wrong.
    pub reason: String,
}

/// An axis: what is plotted and in which unit.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// Quantity name, e.g. `"gait cycle"`.
    pub label: String,
    /// Unit, e.g. `"%"`, `"deg"`, `"N m"`; shown in brackets.
    pub unit: String,
}

impl Axis {
    /// An axis for `label` in `unit`.
    pub fn new(label: impl Into<String>, unit: impl Into<String>) -> Self {
        Self {
            label: label.into(),
            unit: unit.into(),
        }
    }

    fn text(&self) -> String {
        if self.unit.is_empty() {
            self.label.clone()
        } else {
            format!("{} [{}]", self.label, self.unit)
        }
    }
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Style {
    /// A solid line.
    #[default]
    Line,
    /// A dashed line.
    Dashed,
    /// Markers only.
    Points,
    /// A line with markers.
    LinePoints,
}

/// One named curve.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend text.
    pub name: String,
    /// Abscissae (same length as `y`).
    pub x: Vec<f64>,
    /// Ordinates.
    pub y: Vec<f64>,
    /// Drawing style.
    pub style: Style,
}

impl Series {
    /// A solid line.
    pub fn line(name: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Self {
            name: name.into(),
            x,
            y,
            style: Style::Line,
        }
    }

    /// The same series drawn in `style`.
    pub fn with_style(mut self, style: Style) -> Self {
        self.style = style;
        self
    }
}

/// A shaded band between two curves (e.g. mean ± SD).
#[derive(Debug, Clone, PartialEq)]
pub struct Band {
    /// Legend text.
    pub name: String,
    /// Abscissae.
    pub x: Vec<f64>,
    /// Lower edge.
    pub lo: Vec<f64>,
    /// Upper edge.
    pub hi: Vec<f64>,
}

/// A horizontal reference line (a limit, a rating).
#[derive(Debug, Clone, PartialEq)]
pub struct HLine {
    /// Legend text.
    pub name: String,
    /// Ordinate.
    pub y: f64,
}

/// A line plot.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// File stem (`"battery_life"` → `battery_life.svg`, `battery_life.png`).
    pub id: String,
    /// Title drawn above the plot.
    pub title: String,
    /// Horizontal axis.
    pub x: Axis,
    /// Vertical axis.
    pub y: Axis,
    /// Curves, drawn in order.
    pub series: Vec<Series>,
    /// Shaded bands, drawn under the curves.
    pub bands: Vec<Band>,
    /// Horizontal reference lines.
    pub hlines: Vec<HLine>,
    /// Colours chosen for particular series and bands (default: the palette in order).
    pub colors: Colors,
    /// Put the legend in the corner or edge middle that covers the fewest series points
    /// ([`Figure::with_legend_where_empty`]); default off: upper right.
    pub legend_where_empty: bool,
}

/// An RGB colour.
pub type Rgb = (u8, u8, u8);

/// Colour overrides of a [`Figure`]: entry `k` (if present and `Some`) is the colour of series
/// (band) `k`; bands are drawn in their colour at 22 % opacity.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Colors {
    /// Per-series colours.
    pub series: Vec<Option<Rgb>>,
    /// Per-band colours.
    pub bands: Vec<Option<Rgb>>,
}

fn pick(over: &[Option<Rgb>], k: usize) -> RGBColor {
    match over.get(k).copied().flatten() {
        Some((r, g, b)) => RGBColor(r, g, b),
        None => PALETTE[k % PALETTE.len()],
    }
}

fn set_color(v: &mut Vec<Option<Rgb>>, k: usize, c: Rgb) {
    if v.len() <= k {
        v.resize(k + 1, None);
    }
    v[k] = Some(c);
}

/// Colour-blind-safe palette (Okabe–Ito), the one every figure and drawing uses in this order.
pub const PALETTE: [RGBColor; 7] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
];

/// Size of rendered figures in pixels.
pub const SIZE: (u32, u32) = (900, 540);

impl Figure {
    /// An empty figure.
    pub fn new(id: impl Into<String>, title: impl Into<String>, x: Axis, y: Axis) -> Self {
        Self {
            id: id.into(),
            title: title.into(),
            x,
            y,
            series: Vec::new(),
            bands: Vec::new(),
            hlines: Vec::new(),
            colors: Colors::default(),
            legend_where_empty: false,
        }
    }

    /// The legend placed where it covers the fewest series points (a corner if one is as empty
    /// as anywhere), for scatter plots whose points can fill any corner.
    pub fn with_legend_where_empty(mut self) -> Self {
        self.legend_where_empty = true;
        self
    }

    /// The legend position: upper right, or with [`Figure::with_legend_where_empty`] the box
    /// (the legend's estimated size in pixels, 6 px of clearance) over the `plot` area (pixels)
    /// that holds the fewest series points within `ranges`: the four corners first, then a
    /// 24 × 16 grid of positions, the first of the fewest winning.
    fn legend_position(&self, ranges: [(f64, f64); 2], plot: (u32, u32)) -> SeriesLabelPosition {
        if !self.legend_where_empty {
            return SeriesLabelPosition::UpperRight;
        }
        let names = self.series.iter().map(|s| s.name.chars().count());
        let names = names
            .chain(self.bands.iter().map(|b| b.name.chars().count()))
            .chain(self.hlines.iter().map(|h| h.name.chars().count()));
        let entries = self.series.len() + self.bands.len() + self.hlines.len();
        // sans-serif 14 px: ~7.5 px a character; plotters' legend area 30 px, margins 2 × 10.
        let w = 7.5 * names.max().unwrap_or(0) as f64 + 50.0;
        let h = 17.0 * entries as f64 + 20.0;
        let (pw, ph) = (f64::from(plot.0), f64::from(plot.1));
        let [(x0, x1), (y0, y1)] = ranges;
        let (sx, sy) = (
            (x1 - x0).max(f64::MIN_POSITIVE),
            (y1 - y0).max(f64::MIN_POSITIVE),
        );
        let pts: Vec<(f64, f64)> = self
            .series
            .iter()
            .flat_map(|s| s.x.iter().zip(&s.y))
            .filter(|(x, y)| x.is_finite() && y.is_finite())
            .map(|(x, y)| ((x - x0) / sx * pw, (1.0 - (y - y0) / sy) * ph))
            .collect();
        let (xmax, ymax) = ((pw - w - 5.0).max(5.0), (ph - h - 5.0).max(5.0));
        let mut places = vec![(xmax, 5.0), (5.0, 5.0), (xmax, ymax), (5.0, ymax)];
        for i in 0..=24 {
            for j in 0..=16 {
                places.push((
                    5.0 + (xmax - 5.0) * f64::from(i) / 24.0,
                    5.0 + (ymax - 5.0) * f64::from(j) / 16.0,
                ));
            }
        }
        let mut best = (usize::MAX, places[0]);
        for (px, py) in places {
            let n = pts
                .iter()
                .filter(|(u, v)| {
                    (px - 6.0..=px + w + 6.0).contains(u) && (py - 6.0..=py + h + 6.0).contains(v)
                })
                .count();
            if n < best.0 {
                best = (n, (px, py));
            }
        }
        SeriesLabelPosition::Coordinate(best.1.0.round() as i32, best.1.1.round() as i32)
    }

    /// Adds a series drawn in colour `c`.
    pub fn with_series_in(mut self, s: Series, c: Rgb) -> Self {
        set_color(&mut self.colors.series, self.series.len(), c);
        self.series.push(s);
        self
    }

    /// Adds a band drawn in colour `c` (at 22 % opacity: black gives grey, red gives pink).
    pub fn with_band_in(mut self, b: Band, c: Rgb) -> Self {
        set_color(&mut self.colors.bands, self.bands.len(), c);
        self.bands.push(b);
        self
    }

    /// Adds a series.
    pub fn with_series(mut self, s: Series) -> Self {
        self.series.push(s);
        self
    }

    /// Adds a band.
    pub fn with_band(mut self, b: Band) -> Self {
        self.bands.push(b);
        self
    }

    /// Adds a horizontal reference line.
    pub fn with_hline(mut self, name: impl Into<String>, y: f64) -> Self {
        self.hlines.push(HLine {
            name: name.into(),
            y,
        });
        self
    }

    fn err(&self, reason: impl ToString) -> PlotError {
        PlotError {
            figure: self.id.clone(),
            reason: reason.to_string(),
        }
    }

    /// Data ranges with a margin; NaN/inf points are skipped.
    fn ranges(&self) -> Result<[(f64, f64); 2], PlotError> {
        let mut xs = Vec::new();
        let mut ys = Vec::new();
        for s in &self.series {
            if s.x.len() != s.y.len() {
                return Err(self.err(format!(
                    "series '{}' has {} x and {} y",
                    s.name,
                    s.x.len(),
                    s.y.len()
                )));
            }
            xs.extend(&s.x);
            ys.extend(&s.y);
        }
        for b in &self.bands {
            if b.x.len() != b.lo.len() || b.x.len() != b.hi.len() {
                return Err(self.err(format!("band '{}' has mismatched lengths", b.name)));
            }
            xs.extend(&b.x);
            ys.extend(&b.lo);
            ys.extend(&b.hi);
        }
        ys.extend(self.hlines.iter().map(|h| h.y));
        let span = |v: &[f64]| {
            let f: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
            if f.is_empty() {
                return None;
            }
            let lo = f.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = f.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            Some((lo, hi))
        };
        let (x0, x1) = span(&xs).ok_or_else(|| self.err("no finite data"))?;
        let (y0, y1) = span(&ys).ok_or_else(|| self.err("no finite data"))?;
        let pad = |a: f64, b: f64, frac: f64| {
            let w = b - a;
            if w <= 0.0 {
                let d = if a == 0.0 { 1.0 } else { a.abs() * 0.1 };
                (a - d, b + d)
            } else {
                (a - w * frac, b + w * frac)
            }
        };
        Ok([pad(x0, x1, 0.0), pad(y0, y1, 0.06)])
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: DrawingArea<DB, plotters::coord::Shift>,
    ) -> Result<(), PlotError>
    where
        DB::ErrorType: 'static,
    {
        self.draw_on(&root)?;
        root.present().map_err(|e| self.err(e))?;
        Ok(())
    }

    fn draw_on<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, plotters::coord::Shift>,
    ) -> Result<(), PlotError>
    where
        DB::ErrorType: 'static,
    {
        let ranges = self.ranges()?;
        let [(x0, x1), (y0, y1)] = ranges;
        root.fill(&WHITE).map_err(|e| self.err(e))?;
        let mut chart = ChartBuilder::on(root)
            .caption(&self.title, ("sans-serif", 22))
            .margin(14)
            .margin_right(30)
            .x_label_area_size(48)
            .y_label_area_size(72)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| self.err(e))?;
        let plot_px = chart.plotting_area().dim_in_pixel();
        chart
            .configure_mesh()
            .x_desc(self.x.text())
            .y_desc(self.y.text())
            .label_style(("sans-serif", 15))
            .axis_desc_style(("sans-serif", 17))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(|e| self.err(e))?;

        for (k, b) in self.bands.iter().enumerate() {
            let c = pick(&self.colors.bands, k).mix(0.22);
            let mut poly: Vec<(f64, f64)> = b.x.iter().copied().zip(b.hi.iter().copied()).collect();
            poly.extend(b.x.iter().copied().zip(b.lo.iter().copied()).rev());
            let poly: Vec<(f64, f64)> = poly
                .into_iter()
                .filter(|(x, y)| x.is_finite() && y.is_finite())
                .collect();
            chart
                .draw_series(std::iter::once(Polygon::new(poly, c.filled())))
                .map_err(|e| self.err(e))?
                .label(b.name.clone())
                .legend(move |(x, y)| Rectangle::new([(x, y - 6), (x + 20, y + 6)], c.filled()));
        }
        for (k, s) in self.series.iter().enumerate() {
            let color = pick(&self.colors.series, k);
            let pts: Vec<(f64, f64)> =
                s.x.iter()
                    .copied()
                    .zip(s.y.iter().copied())
                    .filter(|(x, y)| x.is_finite() && y.is_finite())
                    .collect();
            let stroke = color.stroke_width(2);
            let anno = match s.style {
                Style::Line | Style::LinePoints => chart
                    .draw_series(LineSeries::new(pts.clone(), stroke))
                    .map_err(|e| self.err(e))?,
                Style::Dashed => chart
                    .draw_series(DashedLineSeries::new(pts.clone(), 8, 5, stroke))
                    .map_err(|e| self.err(e))?,
                Style::Points => chart
                    .draw_series(pts.iter().map(|&p| Circle::new(p, 4, color.filled())))
                    .map_err(|e| self.err(e))?,
            };
            anno.label(s.name.clone()).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
            });
            if s.style == Style::LinePoints {
                chart
                    .draw_series(pts.iter().map(|&p| Circle::new(p, 3, color.filled())))
                    .map_err(|e| self.err(e))?;
            }
        }
        for h in &self.hlines {
            let grey = RGBColor(90, 90, 90);
            chart
                .draw_series(DashedLineSeries::new(
                    vec![(x0, h.y), (x1, h.y)],
                    4,
                    4,
                    grey.stroke_width(1),
                ))
                .map_err(|e| self.err(e))?
                .label(h.name.clone())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], grey.stroke_width(1))
                });
        }
        if !(self.series.is_empty() && self.bands.is_empty() && self.hlines.is_empty()) {
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(RGBColor(180, 180, 180))
                .label_font(("sans-serif", 14))
                .position(self.legend_position(ranges, plot_px))
                .draw()
                .map_err(|e| self.err(e))?;
        }
        Ok(())
    }

    /// Renders the figure as a standalone SVG document.
    ///
    /// # Errors
    /// [`PlotError`] if there is no finite data or series lengths differ.
    pub fn svg(&self) -> Result<String, PlotError> {
        render_svg(SIZE, |root| self.draw(root))
    }

    /// Renders the figure as a PNG image (RGB, [`SIZE`] pixels).
    ///
    /// # Errors
    /// [`PlotError`] as for [`Figure::svg`], or if PNG encoding fails.
    pub fn png(&self) -> Result<Vec<u8>, PlotError> {
        render_png(SIZE, |root| self.draw(root), |e| self.err(e))
    }
}

/// Figures stacked vertically into one image (panels `(a)`, `(b)`, … of a published figure),
/// each panel [`PANEL_SIZE`] pixels.
#[derive(Debug, Clone, PartialEq)]
pub struct Stack {
    /// File stem.
    pub id: String,
    /// Panels from top to bottom.
    pub panels: Vec<Figure>,
}

/// Size of one panel of a [`Stack`] in pixels.
pub const PANEL_SIZE: (u32, u32) = (900, 420);

impl Stack {
    /// A stack of `panels` named `id`.
    pub fn new(id: impl Into<String>, panels: Vec<Figure>) -> Self {
        Self {
            id: id.into(),
            panels,
        }
    }

    fn size(&self) -> (u32, u32) {
        let n = u32::try_from(self.panels.len().max(1)).unwrap_or(1);
        (PANEL_SIZE.0, PANEL_SIZE.1 * n)
    }

    fn err(&self, reason: impl ToString) -> PlotError {
        PlotError {
            figure: self.id.clone(),
            reason: reason.to_string(),
        }
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: DrawingArea<DB, plotters::coord::Shift>,
    ) -> Result<(), PlotError>
    where
        DB::ErrorType: 'static,
    {
        if self.panels.is_empty() {
            return Err(self.err("no panels"));
        }
        root.fill(&WHITE).map_err(|e| self.err(e))?;
        let areas = root.split_evenly((self.panels.len(), 1));
        for (fig, area) in self.panels.iter().zip(&areas) {
            fig.draw_on(area)?;
        }
        root.present().map_err(|e| self.err(e))?;
        Ok(())
    }

    /// Renders the stack as one SVG document.
    ///
    /// # Errors
    /// [`PlotError`] if there are no panels or a panel cannot be drawn.
    pub fn svg(&self) -> Result<String, PlotError> {
        render_svg(self.size(), |root| self.draw(root))
    }

    /// Renders the stack as one PNG image (RGB).
    ///
    /// # Errors
    /// As [`Stack::svg`], or if PNG encoding fails.
    pub fn png(&self) -> Result<Vec<u8>, PlotError> {
        render_png(self.size(), |root| self.draw(root), |e| self.err(e))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fig() -> Figure {
        let x: Vec<f64> = (0..=100).map(f64::from).collect();
        let y: Vec<f64> = x.iter().map(|t| (t / 10.0).sin()).collect();
        Figure::new(
            "t",
            "test",
            Axis::new("gait cycle", "%"),
            Axis::new("knee angle", "deg"),
        )
        .with_band(Band {
            name: "±1 SD".into(),
            x: x.clone(),
            lo: y.iter().map(|v| v - 0.2).collect(),
            hi: y.iter().map(|v| v + 0.2).collect(),
        })
        .with_series(Series::line("mean", x, y))
        .with_hline("limit", 0.9)
    }

    #[test]
    fn svg_carries_axis_units_and_legend() {
        let svg = fig().svg().unwrap();
        assert!(svg.starts_with("<svg"));
        assert!(svg.contains("knee angle [deg]"));
        assert!(svg.contains("gait cycle [%]"));
        assert!(svg.contains("mean"));
    }

    #[test]
    fn png_is_a_png_with_text_drawn() {
        let png_bytes = fig().png().unwrap();
        assert_eq!(&png_bytes[..8], b"\x89PNG\r\n\x1a\n");
        // Without the font, axis labels would be missing; a plot with text has many more
        // non-white pixels than one without. Render a figure with no data lines but a title.
        let dec = png::Decoder::new(std::io::Cursor::new(png_bytes));
        let mut reader = dec.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        reader.next_frame(&mut buf).unwrap();
        let dark = buf.chunks(3).filter(|p| p.iter().all(|&c| c < 60)).count();
        assert!(dark > 500, "expected text pixels, found {dark}");
    }

    #[test]
    fn empty_or_mismatched_data_is_an_error() {
        let f = Figure::new("e", "e", Axis::new("x", ""), Axis::new("y", ""));
        assert!(f.svg().is_err());
        let f = f.with_series(Series::line("bad", vec![1.0, 2.0], vec![1.0]));
        assert!(f.svg().is_err());
    }

    #[test]
    fn colours_and_stacks() {
        let x: Vec<f64> = (0..=10).map(f64::from).collect();
        let a = Figure::new(
            "a",
            "(a)",
            Axis::new("gait cycle", "%"),
            Axis::new("v", "deg/s"),
        )
        .with_band_in(
            Band {
                name: "SD".into(),
                x: x.clone(),
                lo: vec![-1.0; 11],
                hi: vec![1.0; 11],
            },
            (0, 0, 0),
        )
        .with_series_in(Series::line("mean", x.clone(), vec![0.0; 11]), (200, 0, 0));
        assert_eq!(a.colors.series, vec![Some((200, 0, 0))]);
        let svg = a.svg().unwrap();
        assert!(
            svg.contains("#C80000") || svg.contains("#c80000"),
            "series colour missing"
        );
        let s = Stack::new("s", vec![a.clone(), a]);
        let svg = s.svg().unwrap();
        assert_eq!(svg.matches("gait cycle [%]").count(), 2);
        let png_bytes = s.png().unwrap();
        let dec = png::Decoder::new(std::io::Cursor::new(png_bytes));
        let reader = dec.read_info().unwrap();
        assert_eq!(reader.info().height, 2 * PANEL_SIZE.1);
        assert!(Stack::new("e", vec![]).svg().is_err());
    }
}
