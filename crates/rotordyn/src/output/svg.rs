//! A small dependency-free 2-D chart writer producing SVG text (fonts are left to the viewer).

use std::fmt::Write;

/// Line pattern of a series.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stroke {
    /// Continuous line.
    Solid,
    /// Long dashes.
    Dashed,
    /// Dots.
    Dotted,
    /// No line (markers only).
    None,
}

/// Marker drawn at each point of a series.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Marker {
    /// No marker.
    None,
    /// Filled circle.
    Circle,
    /// Filled square.
    Square,
    /// Filled triangle.
    Triangle,
    /// Diagonal cross.
    Cross,
}

/// Appearance of a series.
#[derive(Debug, Clone, PartialEq)]
pub struct Style {
    /// SVG colour, e.g. "#1f77b4".
    pub color: String,
    /// Line pattern.
    pub stroke: Stroke,
    /// Point marker.
    pub marker: Marker,
    /// Line width, px.
    pub width: f64,
    /// Whether the series gets a legend entry.
    pub in_legend: bool,
}

impl Default for Style {
    fn default() -> Self {
        Style::line(palette(0))
    }
}

impl Style {
    /// A solid 1.5 px line of `color`, shown in the legend.
    pub fn line(color: &str) -> Style {
        Style {
            color: color.to_string(),
            stroke: Stroke::Solid,
            marker: Marker::None,
            width: 1.5,
            in_legend: true,
        }
    }

    /// Markers of `color` without a line, shown in the legend.
    pub fn markers(color: &str, marker: Marker) -> Style {
        Style {
            stroke: Stroke::None,
            marker,
            ..Style::line(color)
        }
    }

    /// This style with another line pattern.
    pub fn with_stroke(mut self, stroke: Stroke) -> Style {
        self.stroke = stroke;
        self
    }

    /// This style with another marker.
    pub fn with_marker(mut self, marker: Marker) -> Style {
        self.marker = marker;
        self
    }

    /// This style with another line width.
    pub fn with_width(mut self, width: f64) -> Style {
        self.width = width;
        self
    }

    /// This style with or without a legend entry.
    pub fn in_legend(mut self, show: bool) -> Style {
        self.in_legend = show;
        self
    }
}

/// A named set of (x, y) points drawn with one style.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend text.
    pub name: String,
    /// Data points; non-finite points break the line.
    pub points: Vec<(f64, f64)>,
    /// Appearance.
    pub style: Style,
}

impl Series {
    /// A series from its name, points and style.
    pub fn new(name: impl Into<String>, points: Vec<(f64, f64)>, style: Style) -> Series {
        Series {
            name: name.into(),
            points,
            style,
        }
    }
}

/// A text note placed at data coordinates (kept inside the plot area).
#[derive(Debug, Clone, PartialEq)]
pub struct Annotation {
    /// Data x.
    pub x: f64,
    /// Data y.
    pub y: f64,
    /// Text.
    pub text: String,
    /// SVG colour.
    pub color: String,
    /// Other end of a straight line the note labels: the note may slide toward it to clear the legend.
    pub along: Option<(f64, f64)>,
}

/// A 2-D line/scatter chart.
#[derive(Debug, Clone, PartialEq)]
pub struct Chart {
    /// Title above the plot.
    pub title: String,
    /// Label of the horizontal axis.
    pub x_label: String,
    /// Label of the vertical axis.
    pub y_label: String,
    /// Logarithmic horizontal axis.
    pub x_log: bool,
    /// Logarithmic vertical axis.
    pub y_log: bool,
    /// Horizontal range; None for automatic.
    pub x_range: Option<(f64, f64)>,
    /// Vertical range; None for automatic.
    pub y_range: Option<(f64, f64)>,
    /// Data series, drawn in order.
    pub series: Vec<Series>,
    /// Text notes.
    pub annotations: Vec<Annotation>,
    /// Image width, px.
    pub width: u32,
    /// Image height, px.
    pub height: u32,
}

/// The i-th of 10 distinct colours (wrapping).
pub fn palette(i: usize) -> &'static str {
    const P: [&str; 10] = [
        "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
        "#bcbd22", "#17becf",
    ];
    P[i % P.len()]
}

/// Text with the XML special characters escaped.
pub fn escape_xml(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

/// A short decimal or scientific rendering of `v` (1e6, 0.25, 1500).
pub fn format_number(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    if !v.is_finite() {
        return "".into();
    }
    let a = v.abs();
    if !(1e-3..1e5).contains(&a) {
        let s = format!("{v:.3e}");
        let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
        return format!("{}e{e}", trim_zeros(m));
    }
    let decimals = (5 - a.log10().floor() as i32).clamp(0, 8) as usize;
    trim_zeros(&format!("{v:.decimals$}"))
}

fn trim_zeros(s: &str) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s.to_string()
    }
}

/// Ticks at multiples of a 1-2-5 step covering [lo, hi] with about `target` intervals.
pub fn linear_ticks(lo: f64, hi: f64, target: usize) -> Vec<f64> {
    let span = hi - lo;
    if !(span.is_finite() && span > 0.0) {
        return if lo.is_finite() { vec![lo] } else { vec![] };
    }
    let raw = span / target.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = match raw / mag {
        n if n < 1.5 => 1.0,
        n if n < 3.0 => 2.0,
        n if n < 7.0 => 5.0,
        _ => 10.0,
    } * mag;
    let eps = 1e-9 * step;
    let (k0, k1) = (
        ((lo - eps) / step).ceil() as i64,
        ((hi + eps) / step).floor() as i64,
    );
    (k0..=k1).map(|k| k as f64 * step).collect()
}

/// Major (powers of ten, every n-th decade when many) and minor (2..9 × 10^k) ticks in [lo, hi].
pub fn log_ticks(lo: f64, hi: f64) -> (Vec<f64>, Vec<f64>) {
    if !(lo > 0.0 && hi > lo && hi.is_finite()) {
        return (vec![], vec![]);
    }
    let (e0, e1) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
    let every = ((e1 - e0) as f64 / 8.0).ceil().max(1.0) as i32;
    let inside = |v: f64| v >= lo * (1.0 - 1e-9) && v <= hi * (1.0 + 1e-9);
    let mut major = vec![];
    let mut minor = vec![];
    for e in e0..=e1 {
        let p = 10f64.powi(e);
        if inside(p) && e.rem_euclid(every) == 0 {
            major.push(p);
        } else if inside(p) {
            minor.push(p);
        }
        if every == 1 {
            minor.extend((2..10).map(|m| m as f64 * p).filter(|&v| inside(v)));
        }
    }
    (major, minor)
}

/// One axis: data range and mapping to the unit interval.
#[derive(Debug, Clone, Copy)]
struct Axis {
    lo: f64,
    hi: f64,
    log: bool,
}

impl Axis {
    fn frac(&self, v: f64) -> f64 {
        if self.log {
            (v.log10() - self.lo.log10()) / (self.hi.log10() - self.lo.log10())
        } else {
            (v - self.lo) / (self.hi - self.lo)
        }
    }

    fn usable(&self, v: f64) -> bool {
        v.is_finite() && (!self.log || v > 0.0)
    }

    /// Labelled ticks and unlabelled minor ticks.
    fn ticks(&self) -> (Vec<f64>, Vec<f64>) {
        if !self.log {
            return (linear_ticks(self.lo, self.hi, 6), vec![]);
        }
        let (major, minor) = log_ticks(self.lo, self.hi);
        if major.len() >= 2 {
            return (major, minor);
        }
        let mut all: Vec<f64> = major.into_iter().chain(minor).collect();
        all.sort_by(f64::total_cmp);
        if all.len() < 2 {
            all = linear_ticks(self.lo, self.hi, 4);
        }
        (all, vec![])
    }
}

/// A data range for `values` padded by 5 % (in log space on log axes).
fn auto_range(values: impl Iterator<Item = f64>, log: bool) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite() && (!log || *v > 0.0)) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if lo > hi {
        return if log { (1.0, 10.0) } else { (0.0, 1.0) };
    }
    if log {
        let (a, b) = (lo.log10(), hi.log10());
        let pad = if b > a { 0.05 * (b - a) } else { 0.5 };
        return (10f64.powf(a - pad), 10f64.powf(b + pad));
    }
    let pad = if hi > lo {
        0.05 * (hi - lo)
    } else {
        0.5 * lo.abs().max(1.0)
    };
    (lo - pad, hi + pad)
}

/// A usable range: the given one if valid, else automatic.
fn axis_of(given: Option<(f64, f64)>, log: bool, values: impl Iterator<Item = f64>) -> Axis {
    let ok = |(a, b): (f64, f64)| a.is_finite() && b.is_finite() && b > a && (!log || a > 0.0);
    let (lo, hi) = given
        .filter(|r| ok(*r))
        .unwrap_or_else(|| auto_range(values, log));
    Axis { lo, hi, log }
}

/// Pixel rectangle of the plot area.
#[derive(Debug, Clone, Copy)]
struct Frame {
    left: f64,
    top: f64,
    right: f64,
    bottom: f64,
}

fn px(v: f64) -> String {
    format!("{:.1}", v.clamp(-1e5, 1e5))
}

fn dasharray(s: Stroke, width: f64) -> String {
    match s {
        Stroke::Dashed => format!(
            " stroke-dasharray=\"{},{}\"",
            px(6.0 * width.max(1.0)),
            px(4.0 * width.max(1.0))
        ),
        Stroke::Dotted => format!(
            " stroke-dasharray=\"{},{}\"",
            px(width.max(1.0)),
            px(3.0 * width.max(1.0))
        ),
        _ => String::new(),
    }
}

fn marker_svg(out: &mut String, m: Marker, x: f64, y: f64, color: &str) {
    let r = 3.5;
    let (xs, ys) = (px(x), px(y));
    let _ = match m {
        Marker::None => Ok(()),
        Marker::Circle => writeln!(
            out,
            r#"<circle cx="{xs}" cy="{ys}" r="{r}" fill="{color}" stroke="black" stroke-width="0.5"/>"#
        ),
        Marker::Square => writeln!(
            out,
            r#"<rect x="{}" y="{}" width="{}" height="{}" fill="{color}"/>"#,
            px(x - r),
            px(y - r),
            2.0 * r,
            2.0 * r
        ),
        Marker::Triangle => writeln!(
            out,
            r#"<polygon points="{},{} {},{} {},{}" fill="{color}"/>"#,
            px(x),
            px(y - r),
            px(x - r),
            px(y + r),
            px(x + r),
            px(y + r)
        ),
        Marker::Cross => writeln!(
            out,
            r#"<path d="M{} {}L{} {}M{} {}L{} {}" stroke="{color}" stroke-width="1.5"/>"#,
            px(x - r),
            px(y - r),
            px(x + r),
            px(y + r),
            px(x - r),
            px(y + r),
            px(x + r),
            px(y - r)
        ),
    };
}

impl Chart {
    /// An empty 800 × 500 px chart with linear automatic axes.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Chart {
        Chart {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            x_log: false,
            y_log: false,
            x_range: None,
            y_range: None,
            series: vec![],
            annotations: vec![],
            width: 800,
            height: 500,
        }
    }

    /// This chart with logarithmic or linear axes.
    pub fn log_axes(mut self, x_log: bool, y_log: bool) -> Chart {
        self.x_log = x_log;
        self.y_log = y_log;
        self
    }

    /// This chart with a fixed horizontal range.
    pub fn with_x_range(mut self, lo: f64, hi: f64) -> Chart {
        self.x_range = Some((lo, hi));
        self
    }

    /// This chart with a fixed vertical range.
    pub fn with_y_range(mut self, lo: f64, hi: f64) -> Chart {
        self.y_range = Some((lo, hi));
        self
    }

    /// This chart with another image size, px.
    pub fn with_size(mut self, width: u32, height: u32) -> Chart {
        self.width = width;
        self.height = height;
        self
    }

    /// Appends a series.
    pub fn push(&mut self, series: Series) -> &mut Chart {
        self.series.push(series);
        self
    }

    /// Appends a text note at data coordinates.
    pub fn annotate(&mut self, x: f64, y: f64, text: impl Into<String>, color: &str) -> &mut Chart {
        self.annotations.push(Annotation {
            x,
            y,
            text: text.into(),
            color: color.to_string(),
            along: None,
        });
        self
    }

    /// Appends a label for the straight line `from`–`to`, placed near `to` but clear of the legend.
    pub fn label_line(
        &mut self,
        from: (f64, f64),
        to: (f64, f64),
        text: impl Into<String>,
        color: &str,
    ) -> &mut Chart {
        self.annotations.push(Annotation {
            x: to.0,
            y: to.1,
            text: text.into(),
            color: color.to_string(),
            along: Some(from),
        });
        self
    }

    /// Engine-order lines f = k·rpm/60 (Hz against rpm) for each order k over the speeds
    /// `lo`–`hi`, clipped at frequency `top`, grey in `stroke`, each labelled `k×`.
    pub fn order_lines(
        &mut self,
        (lo, hi): (f64, f64),
        top: f64,
        orders: &[f64],
        stroke: Stroke,
    ) -> &mut Chart {
        if hi <= lo {
            return self;
        }
        for &k in orders {
            let x_end = hi.min(top.max(1.0) * 60.0 / k);
            if x_end <= lo {
                continue;
            }
            let from = (lo, k * lo / 60.0);
            let to = (x_end, k * x_end / 60.0);
            let style = Style::line("#888888")
                .with_stroke(stroke)
                .with_width(1.0)
                .in_legend(false);
            self.push(Series::new(format!("{k}×"), vec![from, to], style));
            self.label_line(from, to, format!("{k}×"), "#888888");
        }
        self
    }

    /// The chart as a standalone SVG document.
    pub fn to_svg(&self) -> String {
        let (w, h) = (self.width.max(200) as f64, self.height.max(150) as f64);
        let f = Frame {
            left: 80.0,
            top: 40.0,
            right: w - 20.0,
            bottom: h - 55.0,
        };
        let pts = || self.series.iter().flat_map(|s| s.points.iter());
        let xa = axis_of(self.x_range, self.x_log, pts().map(|p| p.0));
        let ya = axis_of(self.y_range, self.y_log, pts().map(|p| p.1));
        let clip = self.clip_id();
        let mut out = String::new();
        let _ = writeln!(
            out,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif">"#
        );
        let _ = writeln!(
            out,
            r#"<defs><clipPath id="{clip}"><rect x="{}" y="{}" width="{}" height="{}"/></clipPath></defs>"#,
            px(f.left),
            px(f.top),
            px(f.right - f.left),
            px(f.bottom - f.top)
        );
        let _ = writeln!(out, r#"<rect width="{w}" height="{h}" fill="white"/>"#);
        self.grid_and_ticks(&mut out, f, xa, ya);
        let _ = writeln!(out, r#"<g clip-path="url(#{clip})">"#);
        for s in &self.series {
            series_svg(&mut out, s, f, xa, ya);
        }
        out.push_str("</g>\n");
        self.annotations_svg(&mut out, f, xa, ya);
        let _ = writeln!(
            out,
            r#"<rect x="{}" y="{}" width="{}" height="{}" fill="none" stroke="black"/>"#,
            px(f.left),
            px(f.top),
            px(f.right - f.left),
            px(f.bottom - f.top)
        );
        self.labels_svg(&mut out, f, w, h);
        self.legend_svg(&mut out, f);
        out.push_str("</svg>\n");
        out
    }

    /// A clip-path id derived from the chart's texts, so several charts can share a page.
    fn clip_id(&self) -> String {
        let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
        for b in self
            .title
            .bytes()
            .chain(self.x_label.bytes())
            .chain(self.y_label.bytes())
        {
            hash = (hash ^ b as u64).wrapping_mul(0x100_0000_01b3);
        }
        format!("plot-{:012x}", hash & 0xffff_ffff_ffff)
    }

    fn grid_and_ticks(&self, out: &mut String, f: Frame, xa: Axis, ya: Axis) {
        let (xmaj, xmin) = xa.ticks();
        let (ymaj, ymin) = ya.ticks();
        let to_x = |v: f64| f.left + xa.frac(v) * (f.right - f.left);
        let to_y = |v: f64| f.bottom - ya.frac(v) * (f.bottom - f.top);
        out.push_str("<g stroke-width=\"1\">\n");
        for (v, color) in xmin
            .iter()
            .map(|v| (v, "#eeeeee"))
            .chain(xmaj.iter().map(|v| (v, "#cccccc")))
        {
            let x = px(to_x(*v));
            let _ = writeln!(
                out,
                r#"<line x1="{x}" y1="{}" x2="{x}" y2="{}" stroke="{color}"/>"#,
                px(f.top),
                px(f.bottom)
            );
        }
        for (v, color) in ymin
            .iter()
            .map(|v| (v, "#eeeeee"))
            .chain(ymaj.iter().map(|v| (v, "#cccccc")))
        {
            let y = px(to_y(*v));
            let _ = writeln!(
                out,
                r#"<line x1="{}" y1="{y}" x2="{}" y2="{y}" stroke="{color}"/>"#,
                px(f.left),
                px(f.right)
            );
        }
        out.push_str("</g>\n<g font-size=\"11\" fill=\"black\">\n");
        for v in &xmaj {
            let _ = writeln!(
                out,
                r#"<text x="{}" y="{}" text-anchor="middle">{}</text>"#,
                px(to_x(*v)),
                px(f.bottom + 15.0),
                escape_xml(&format_number(*v))
            );
        }
        for v in &ymaj {
            let _ = writeln!(
                out,
                r#"<text x="{}" y="{}" text-anchor="end">{}</text>"#,
                px(f.left - 5.0),
                px(to_y(*v) + 4.0),
                escape_xml(&format_number(*v))
            );
        }
        out.push_str("</g>\n");
    }

    fn labels_svg(&self, out: &mut String, f: Frame, w: f64, h: f64) {
        let _ = writeln!(
            out,
            r#"<text x="{}" y="24" font-size="16" text-anchor="middle">{}</text>"#,
            px(w / 2.0),
            escape_xml(&self.title)
        );
        let _ = writeln!(
            out,
            r#"<text x="{}" y="{}" font-size="13" text-anchor="middle">{}</text>"#,
            px(0.5 * (f.left + f.right)),
            px(h - 15.0),
            escape_xml(&self.x_label)
        );
        let (x, y) = (18.0, 0.5 * (f.top + f.bottom));
        let _ = writeln!(
            out,
            r#"<text x="{}" y="{}" font-size="13" text-anchor="middle" transform="rotate(-90 {} {})">{}</text>"#,
            px(x),
            px(y),
            px(x),
            px(y),
            escape_xml(&self.y_label)
        );
    }

    fn annotations_svg(&self, out: &mut String, f: Frame, xa: Axis, ya: Axis) {
        let to_px = |x: f64, y: f64| {
            (xa.usable(x) && ya.usable(y)).then(|| {
                let p = (
                    f.left + xa.frac(x) * (f.right - f.left),
                    f.bottom - ya.frac(y) * (f.bottom - f.top),
                );
                (p.0.clamp(-1e5, 1e5), p.1.clamp(-1e5, 1e5))
            })
        };
        let legend = self.legend_rect(f);
        for a in &self.annotations {
            let Some(end) = to_px(a.x, a.y) else { continue };
            let start = a.along.and_then(|(x, y)| to_px(x, y));
            let width = 6.5 * a.text.chars().count() as f64;
            let (x, y) = place_label(end, start, width, f, legend);
            let _ = writeln!(
                out,
                r#"<text x="{}" y="{}" font-size="11" text-anchor="end" fill="{}">{}</text>"#,
                px(x),
                px(y),
                escape_xml(&a.color),
                escape_xml(&a.text)
            );
        }
    }

    /// Legend entries and their box (x, y, width, height) in px.
    fn legend_rect(&self, f: Frame) -> Option<(f64, f64, f64, f64)> {
        let entries = self
            .series
            .iter()
            .filter(|s| s.style.in_legend && !s.name.is_empty());
        let (n, chars) = entries.fold((0, 0), |(n, c), s| (n + 1, c.max(s.name.chars().count())));
        let (bw, bh) = (44.0 + 6.5 * chars as f64, 8.0 + 18.0 * n as f64);
        (n > 0).then_some((f.right - bw - 8.0, f.top + 8.0, bw, bh))
    }

    fn legend_svg(&self, out: &mut String, f: Frame) {
        let entries: Vec<&Series> = self
            .series
            .iter()
            .filter(|s| s.style.in_legend && !s.name.is_empty())
            .collect();
        if entries.is_empty() {
            return;
        }
        let Some((x0, y0, bw, bh)) = self.legend_rect(f) else {
            return;
        };
        let _ = writeln!(
            out,
            r##"<g font-size="12"><rect x="{}" y="{}" width="{}" height="{}" fill="white" fill-opacity="0.85" stroke="#999999"/>"##,
            px(x0),
            px(y0),
            px(bw),
            px(bh)
        );
        for (i, s) in entries.iter().enumerate() {
            let y = y0 + 13.0 + 18.0 * i as f64;
            let st = &s.style;
            let color = escape_xml(&st.color);
            if st.stroke != Stroke::None {
                let _ = writeln!(
                    out,
                    r#"<line x1="{}" y1="{}" x2="{}" y2="{}" stroke="{color}" stroke-width="{}"{}/>"#,
                    px(x0 + 6.0),
                    px(y),
                    px(x0 + 34.0),
                    px(y),
                    px(st.width),
                    dasharray(st.stroke, st.width)
                );
            }
            marker_svg(out, st.marker, x0 + 20.0, y, &color);
            let _ = writeln!(
                out,
                r#"<text x="{}" y="{}">{}</text>"#,
                px(x0 + 40.0),
                px(y + 4.0),
                escape_xml(&s.name)
            );
        }
        out.push_str("</g>\n");
    }
}

/// Baseline-end position of a right-aligned label near `end`, sliding toward `start` (if any)
/// until it fits in the frame and clears the legend box.
fn place_label(
    end: (f64, f64),
    start: Option<(f64, f64)>,
    width: f64,
    f: Frame,
    legend: Option<(f64, f64, f64, f64)>,
) -> (f64, f64) {
    let clamp = |(x, y): (f64, f64)| {
        (
            x.clamp(f.left + 4.0 + width, f.right - 4.0),
            y.clamp(f.top + 14.0, f.bottom - 4.0),
        )
    };
    let clear = |(x, y): (f64, f64)| {
        legend.is_none_or(|(lx, ly, lw, lh)| {
            x < lx || x - width > lx + lw || y - 11.0 > ly + lh || y < ly
        })
    };
    let Some(start) = start else {
        return clamp((end.0 - 4.0, end.1));
    };
    let inside = |(x, y): (f64, f64)| {
        x - width >= f.left + 4.0 && x <= f.right && y - 11.0 >= f.top + 2.0 && y <= f.bottom
    };
    (0..=50)
        .map(|i| {
            let t = i as f64 / 50.0;
            (
                end.0 + t * (start.0 - end.0) - 4.0,
                end.1 + t * (start.1 - end.1),
            )
        })
        .find(|&p| inside(p) && clear(p))
        .unwrap_or_else(|| clamp((end.0 - 4.0, end.1)))
}

/// Polylines (broken at unusable points) and markers of one series.
fn series_svg(out: &mut String, s: &Series, f: Frame, xa: Axis, ya: Axis) {
    let st = &s.style;
    let color = escape_xml(&st.color);
    let to_px = |&(x, y): &(f64, f64)| -> Option<(f64, f64)> {
        (xa.usable(x) && ya.usable(y)).then(|| {
            (
                f.left + xa.frac(x) * (f.right - f.left),
                f.bottom - ya.frac(y) * (f.bottom - f.top),
            )
        })
    };
    let mapped: Vec<Option<(f64, f64)>> = s.points.iter().map(to_px).collect();
    if st.stroke != Stroke::None {
        for run in mapped.split(Option::is_none).filter(|r| r.len() >= 2) {
            let pts: Vec<String> = run
                .iter()
                .flatten()
                .map(|(x, y)| format!("{},{}", px(*x), px(*y)))
                .collect();
            let _ = writeln!(
                out,
                r#"<polyline fill="none" stroke="{color}" stroke-width="{}" stroke-linejoin="round"{} points="{}"/>"#,
                px(st.width),
                dasharray(st.stroke, st.width),
                pts.join(" ")
            );
        }
    }
    for (x, y) in mapped.iter().flatten() {
        marker_svg(out, st.marker, *x, *y, &color);
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// Checks that `svg` starts with `<svg`, its tags balance and its entities are known.
    pub(crate) fn check_xml(svg: &str) -> Result<(), String> {
        if !svg.starts_with("<svg") {
            return Err("does not start with <svg".into());
        }
        let mut stack: Vec<String> = vec![];
        let mut rest = svg;
        while let Some(i) = rest.find(['<', '&']) {
            check_text(&rest[..i])?;
            rest = &rest[i..];
            if rest.starts_with('&') {
                let end = rest.find(';').ok_or("unterminated entity")?;
                if !["&amp;", "&lt;", "&gt;", "&quot;", "&apos;"].contains(&&rest[..=end]) {
                    return Err(format!("unknown entity {}", &rest[..=end]));
                }
                rest = &rest[end + 1..];
                continue;
            }
            let end = rest.find('>').ok_or("unterminated tag")?;
            let tag = &rest[1..end];
            rest = &rest[end + 1..];
            if !tag.matches('"').count().is_multiple_of(2) || tag.contains('<') {
                return Err(format!("bad tag <{tag}>"));
            }
            let name = |t: &str| {
                t.split_whitespace()
                    .next()
                    .unwrap_or("")
                    .trim_end_matches('/')
                    .to_string()
            };
            if let Some(closing) = tag.strip_prefix('/') {
                match stack.pop() {
                    Some(open) if open == name(closing) => {}
                    other => return Err(format!("</{closing}> closes {other:?}")),
                }
            } else if !tag.ends_with('/') {
                stack.push(name(tag));
            }
        }
        check_text(rest)?;
        if stack.is_empty() {
            Ok(())
        } else {
            Err(format!("unclosed {stack:?}"))
        }
    }

    fn check_text(t: &str) -> Result<(), String> {
        if t.contains('>') {
            Err(format!("raw '>' in text {t:?}"))
        } else {
            Ok(())
        }
    }

    fn sample() -> Chart {
        let mut c = Chart::new("A <title> & more", "x [m]", "y \"quoted\"");
        c.push(Series::new(
            "sine",
            (0..50)
                .map(|i| (i as f64 * 0.1, (i as f64 * 0.1).sin()))
                .collect(),
            Style::line(palette(0)),
        ));
        c.push(Series::new(
            "dots",
            vec![(0.5, 0.5), (1.0, f64::NAN), (2.0, -0.5)],
            Style::markers(palette(1), Marker::Triangle).with_stroke(Stroke::Dashed),
        ));
        c.annotate(1.0, 0.0, "1X", "#777777");
        c
    }

    #[test]
    fn well_formed() {
        let svg = sample().to_svg();
        check_xml(&svg).unwrap();
        assert!(svg.contains("A &lt;title&gt; &amp; more"));
        assert!(
            svg.contains("clipPath") && svg.contains(">sine</text>") && svg.contains(">1X</text>")
        );
        assert!(check_xml("<svg><g></svg>").is_err());
        assert!(check_xml("<svg>a & b</svg>").is_err());
    }

    #[test]
    fn every_marker_and_stroke_is_well_formed() {
        let mut c = Chart::new("m", "x", "y").log_axes(true, true);
        let markers = [
            Marker::None,
            Marker::Circle,
            Marker::Square,
            Marker::Triangle,
            Marker::Cross,
        ];
        let strokes = [Stroke::Solid, Stroke::Dashed, Stroke::Dotted, Stroke::None];
        for (i, m) in markers.iter().enumerate() {
            let st = Style::line(palette(i))
                .with_marker(*m)
                .with_stroke(strokes[i % 4])
                .with_width(2.0);
            c.push(Series::new(
                format!("s{i}"),
                vec![(1.0, 1.0 + i as f64), (1e3, 1e4)],
                st,
            ));
        }
        check_xml(&c.to_svg()).unwrap();
    }

    #[test]
    fn linear_ticks_are_1_2_5_and_cover_the_range() {
        for &(lo, hi) in &[
            (0.0, 1.0),
            (-3.7, 12.2),
            (0.013, 0.0171),
            (1500.0, 98765.0),
            (-1e-6, 3e-6),
            (2.0, 2.5),
        ] {
            let t = linear_ticks(lo, hi, 6);
            assert!(t.len() >= 3 && t.len() <= 12, "{lo}..{hi}: {t:?}");
            let step = t[1] - t[0];
            let m = step / 10f64.powf(step.log10().floor());
            assert!(
                [1.0, 2.0, 5.0, 10.0].iter().any(|n| (m - n).abs() < 1e-6),
                "step {step}"
            );
            assert!(t
                .windows(2)
                .all(|w| ((w[1] - w[0]) - step).abs() < 1e-9 * step));
            assert!(
                t[0] >= lo - 1e-9 * step && t[0] - lo < step,
                "{lo}..{hi}: {t:?}"
            );
            let last = *t.last().unwrap();
            assert!(
                last <= hi + 1e-9 * step && hi - last < step,
                "{lo}..{hi}: {t:?}"
            );
        }
        let labels: Vec<String> = linear_ticks(0.0, 1.0, 5)
            .into_iter()
            .map(format_number)
            .collect();
        assert_eq!(labels, ["0", "0.2", "0.4", "0.6", "0.8", "1"]);
    }

    #[test]
    fn log_ticks_are_powers_of_ten() {
        let (major, minor) = log_ticks(3.0, 2e5);
        assert_eq!(major, vec![10.0, 100.0, 1e3, 1e4, 1e5]);
        assert!(minor.contains(&3.0) && minor.contains(&2e5) && minor.contains(&5e4));
        assert!(minor.iter().all(|&v| (3.0..=2e5).contains(&v)));
        let (major, _) = log_ticks(1e-20, 1e20);
        assert!(major.len() <= 10 && major.contains(&1.0));
        for v in major {
            assert!((v.log10() - v.log10().round()).abs() < 1e-9);
        }
    }

    #[test]
    fn numbers_stay_short() {
        assert_eq!(format_number(1e6), "1e6");
        assert_eq!(format_number(2.5e6), "2.5e6");
        assert_eq!(format_number(0.25), "0.25");
        assert_eq!(format_number(1500.0), "1500");
        assert_eq!(format_number(0.1 + 0.2), "0.3");
        assert_eq!(format_number(-40.0), "-40");
        assert_eq!(format_number(1e-4), "1e-4");
        assert_eq!(format_number(0.0), "0");
        assert_eq!(format_number(12345.678), "12345.7");
    }

    #[test]
    fn nan_points_break_the_line_and_never_reach_the_output() {
        let mut c = Chart::new("nan", "x", "y");
        let pts = vec![
            (0.0, 0.0),
            (1.0, 1.0),
            (2.0, f64::NAN),
            (3.0, 3.0),
            (f64::INFINITY, 4.0),
            (5.0, 5.0),
            (6.0, 6.0),
        ];
        c.push(Series::new(
            "s",
            pts,
            Style::line("#000000").with_marker(Marker::Circle),
        ));
        let svg = c.to_svg();
        check_xml(&svg).unwrap();
        assert!(!svg.contains("NaN") && !svg.contains("inf"));
        assert_eq!(svg.matches("<polyline").count(), 2);
        assert_eq!(
            svg.matches("<circle").count(),
            5 + 1,
            "five points and the legend swatch"
        );
    }

    #[test]
    fn log_axes_skip_non_positive_values() {
        let mut c = Chart::new("log", "x", "y").log_axes(true, true);
        c.push(Series::new(
            "s",
            vec![
                (0.0, 1.0),
                (1.0, 10.0),
                (10.0, -1.0),
                (100.0, 100.0),
                (1e3, 1e3),
            ],
            Style::default(),
        ));
        let svg = c.to_svg();
        check_xml(&svg).unwrap();
        assert!(!svg.contains("NaN") && !svg.contains("inf"));
        assert_eq!(svg.matches("<polyline").count(), 1);
        assert!(svg.contains(">100</text>"));
    }

    #[test]
    fn empty_and_degenerate_charts_do_not_panic() {
        check_xml(&Chart::new("", "", "").to_svg()).unwrap();
        check_xml(&Chart::new("", "", "").log_axes(true, true).to_svg()).unwrap();
        let mut c = Chart::new("one", "x", "y")
            .with_x_range(5.0, 1.0)
            .with_size(0, 0);
        c.push(Series::new("p", vec![(2.0, 2.0)], Style::default()));
        c.push(Series::new("", vec![], Style::default()));
        check_xml(&c.to_svg()).unwrap();
        let mut c = Chart::new("narrow log", "x", "y").log_axes(false, true);
        c.push(Series::new(
            "p",
            vec![(0.0, 2.0), (1.0, 3.0)],
            Style::default(),
        ));
        let svg = c.to_svg();
        check_xml(&svg).unwrap();
        assert!(svg.contains(">2</text>") && svg.contains(">3</text>"));
    }
}
