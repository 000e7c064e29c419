//! Tables (CSV and HTML) and the self-contained `report.html`.
//!
//! A [`Table`] has column headers that carry their unit (`"knee_angle_deg"` or
//! `"knee angle [deg]"`) and string or number cells; it renders to CSV (with the `csv` crate) and
//! to HTML. A [`Report`] is a title, sections of paragraphs, tables and inline SVG figures, and an
//! echo of the study file that produced it; [`Report::to_html`] writes one file with no external
//! references, so it can be mailed or archived as it is.

use std::fmt::Write as _;

use super::plot::{Figure, PlotError};

/// Escapes text for HTML element content and attribute values.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// A table of strings with named (unit-carrying) columns.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Table {
    /// Column headers; each names its unit.
    pub header: Vec<String>,
    /// Rows, each as long as `header`.
    pub rows: Vec<Vec<String>>,
}

/// Formats a number for tables: up to `sig` significant digits, no trailing zeros, `—` for NaN.
pub fn fmt_num(v: f64, sig: usize) -> String {
    if !v.is_finite() {
        return "—".to_string();
    }
    if v == 0.0 {
        return "0".to_string();
    }
    let mag = v.abs().log10().floor() as i32;
    if !(-4..=9).contains(&mag) {
        return format!("{:.*e}", sig.saturating_sub(1), v);
    }
    let decimals = (sig as i32 - 1 - mag).max(0) as usize;
    let s = format!("{v:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

impl Table {
    /// A table with the given headers and no rows.
    pub fn new<S: Into<String>>(header: impl IntoIterator<Item = S>) -> Self {
        Self {
            header: header.into_iter().map(Into::into).collect(),
            rows: Vec::new(),
        }
    }

    /// Builds a table from numeric columns of equal length (full precision in the cells).
    ///
    /// # Panics
    /// Never on user data; columns of unequal length are truncated to the shortest.
    pub fn from_columns<S: Into<String>>(
        header: impl IntoIterator<Item = S>,
        columns: &[&[f64]],
    ) -> Self {
        let mut t = Self::new(header);
        let n = columns.iter().map(|c| c.len()).min().unwrap_or(0);
        for i in 0..n {
            t.rows
                .push(columns.iter().map(|c| format!("{}", c[i])).collect());
        }
        t
    }

    /// Appends a row.
    pub fn push<S: Into<String>>(&mut self, row: impl IntoIterator<Item = S>) {
        self.rows.push(row.into_iter().map(Into::into).collect());
    }

    /// The table as CSV text (RFC 4180 quoting).
    pub fn to_csv(&self) -> String {
        let mut w = csv::Writer::from_writer(Vec::new());
        // Writing to a Vec cannot fail; rows of any length are allowed by `flexible`.
        let _ = w.write_record(&self.header);
        for r in &self.rows {
            let _ = w.write_record(r);
        }
        let bytes = w.into_inner().unwrap_or_default();
        String::from_utf8(bytes).unwrap_or_default()
    }

    /// The table as an HTML `<table>`.
    pub fn to_html(&self) -> String {
        let mut s = String::from("<table>\n<thead><tr>");
        for h in &self.header {
            let _ = write!(s, "<th>{}</th>", escape(h));
        }
        s.push_str("</tr></thead>\n<tbody>\n");
        for r in &self.rows {
            s.push_str("<tr>");
            for c in r {
                let _ = write!(s, "<td>{}</td>", escape(c));
            }
            s.push_str("</tr>\n");
        }
        s.push_str("</tbody>\n</table>\n");
        s
    }
}

/// One element of a report section.
#[derive(Debug, Clone, PartialEq)]
pub enum Block {
    /// A paragraph of plain text (escaped).
    Paragraph(String),
    /// A table with a caption.
    Table {
        /// Caption shown above the table.
        caption: String,
        /// The table.
        table: Table,
    },
    /// An SVG drawing inlined into the page, with a caption.
    Svg {
        /// Caption shown under the drawing.
        caption: String,
        /// The SVG document.
        svg: String,
    },
    /// Preformatted text (escaped), e.g. a log or a file.
    Pre(String),
}

/// A titled section of a report.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Section {
    /// Heading.
    pub heading: String,
    /// Content, in order.
    pub blocks: Vec<Block>,
}

impl Section {
    /// An empty section.
    pub fn new(heading: impl Into<String>) -> Self {
        Self {
            heading: heading.into(),
            blocks: Vec::new(),
        }
    }

    /// Adds a paragraph.
    pub fn paragraph(mut self, text: impl Into<String>) -> Self {
        self.blocks.push(Block::Paragraph(text.into()));
        self
    }

    /// Adds a table.
    pub fn table(mut self, caption: impl Into<String>, table: Table) -> Self {
        self.blocks.push(Block::Table {
            caption: caption.into(),
            table,
        });
        self
    }

    /// Renders `fig` to SVG and adds it, captioned with its title.
    ///
    /// # Errors
    /// [`PlotError`] if the figure cannot be drawn.
    pub fn figure(mut self, fig: &Figure) -> Result<Self, PlotError> {
        self.blocks.push(Block::Svg {
            caption: fig.title.clone(),
            svg: fig.svg()?,
        });
        Ok(self)
    }
}

/// A self-contained HTML report.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Report {
    /// Page title.
    pub title: String,
    /// Line under the title (tool version, source paper).
    pub subtitle: String,
    /// Body sections.
    pub sections: Vec<Section>,
    /// The study file that produced the report: (name, text).
    pub study_file: Option<(String, String)>,
}

const CSS: &str = "body{font-family:system-ui,-apple-system,'DejaVu Sans',sans-serif;max-width:1000px;margin:2em auto;padding:0 1em;color:#222;line-height:1.45}\
h1{font-size:1.6em;margin-bottom:.2em}h2{font-size:1.25em;border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:1.8em}\
.sub{color:#666;margin-top:0}table{border-collapse:collapse;margin:.6em 0 1.2em;font-size:.92em}\
th,td{border:1px solid #ccc;padding:.25em .6em;text-align:left}th{background:#f3f3f3}\
td{font-variant-numeric:tabular-nums}figure{margin:1em 0}figure svg{max-width:100%;height:auto}\
figcaption,.cap{color:#555;font-size:.9em}pre{background:#f7f7f7;border:1px solid #ddd;padding:.8em;overflow-x:auto;font-size:.85em}";

fn strip_prolog(svg: &str) -> &str {
    match svg.find("<svg") {
        Some(i) => &svg[i..],
        None => svg,
    }
}

impl Report {
    /// A report with a title and subtitle.
    pub fn new(title: impl Into<String>, subtitle: impl Into<String>) -> Self {
        Self {
            title: title.into(),
            subtitle: subtitle.into(),
            ..Self::default()
        }
    }

    /// Adds a section.
    pub fn section(mut self, s: Section) -> Self {
        self.sections.push(s);
        self
    }

    /// Echoes the study file that produced the report at its end.
    pub fn with_study_file(mut self, name: impl Into<String>, text: impl Into<String>) -> Self {
        self.study_file = Some((name.into(), text.into()));
        self
    }

    /// The whole report as one HTML document with inline CSS and SVG.
    pub fn to_html(&self) -> String {
        let mut h = String::new();
        let _ = write!(
            h,
            "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{}</title>\n<style>{CSS}</style>\n</head>\n<body>\n<h1>{}</h1>\n<p class=\"sub\">{}</p>\n",
            escape(&self.title),
            escape(&self.title),
            escape(&self.subtitle)
        );
        for s in &self.sections {
            let _ = writeln!(h, "<h2>{}</h2>", escape(&s.heading));
            for b in &s.blocks {
                match b {
                    Block::Paragraph(p) => {
                        let _ = writeln!(h, "<p>{}</p>", escape(p));
                    }
                    Block::Table { caption, table } => {
                        let _ = writeln!(h, "<p class=\"cap\">{}</p>", escape(caption));
                        h.push_str(&table.to_html());
                    }
                    Block::Svg { caption, svg } => {
                        let _ = writeln!(
                            h,
                            "<figure>\n{}\n<figcaption>{}</figcaption>\n</figure>",
                            strip_prolog(svg),
                            escape(caption)
                        );
                    }
                    Block::Pre(t) => {
                        let _ = writeln!(h, "<pre>{}</pre>", escape(t));
                    }
                }
            }
        }
        if let Some((name, text)) = &self.study_file {
            let _ = writeln!(
                h,
                "<h2>Study file</h2>\n<p class=\"cap\">{}</p>\n<pre>{}</pre>",
                escape(name),
                escape(text)
            );
        }
        h.push_str("</body>\n</html>\n");
        h
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::plot::{Axis, Series};

    #[test]
    fn numbers_format_compactly() {
        assert_eq!(fmt_num(3.6919, 3), "3.69");
        assert_eq!(fmt_num(10548.3, 5), "10548");
        assert_eq!(fmt_num(0.0, 4), "0");
        assert_eq!(fmt_num(f64::NAN, 4), "—");
        assert_eq!(fmt_num(1.5e-7, 3), "1.50e-7");
        assert_eq!(fmt_num(-82.249, 4), "-82.25");
    }

    #[test]
    fn csv_quotes_and_html_escapes() {
        let mut t = Table::new(["name", "power_w"]);
        t.push(["a, \"b\"", "32.07"]);
        assert_eq!(t.to_csv(), "name,power_w\n\"a, \"\"b\"\"\",32.07\n");
        assert!(t.to_html().contains("a, &quot;b&quot;"));
    }

    #[test]
    fn report_is_self_contained_with_inline_svg_and_echo() {
        let fig = crate::report::plot::Figure::new(
            "f",
            "My <plot>",
            Axis::new("t", "s"),
            Axis::new("P", "W"),
        )
        .with_series(Series::line("p", vec![0.0, 1.0], vec![1.0, 2.0]));
        let r = Report::new("T & R", "sub")
            .section(Section::new("S").paragraph("x < y").figure(&fig).unwrap())
            .with_study_file("study.toml", "a = \"<b>\"");
        let html = r.to_html();
        assert!(html.contains("<svg") && html.contains("T &amp; R") && html.contains("x &lt; y"));
        assert!(html.contains("a = &quot;&lt;b&gt;&quot;"));
        assert!(!html.contains("src=\"http") && !html.contains("href=\"http"));
    }
}
