//! Delimited text tables: CSV, TSV, whitespace-separated, with `%` or `#` comment lines.
//!
//! Layout rules:
//! * blank lines are skipped; a line whose first non-blank character is `%` or `#` is a
//!   comment;
//! * the header is the first non-comment line if any of its fields is not a number; otherwise
//!   (all numbers) it is the last comment line before the data, with the comment sign removed
//!   (GaitAnalysisToolKit's `% TimeStamp …`), which must have as many fields as the data. A first
//!   line with a few non-numbers after such a comment line is data with corrupt cells, not a
//!   header;
//! * the delimiter, unless given, is the first of tab, comma, semicolon found in the header
//!   line, else runs of whitespace; fields are trimmed;
//! * a cell `NaN`, `nan`, `NA`, `N/A` or empty is a missing sample (NaN); `inf` and anything
//!   else that is not a decimal number is an error naming the line and column;
//! * every data row must have as many fields as the header (a short last row is reported as a
//!   truncated file).
//!
//! No equation of the seed papers is implemented here.

use crate::gait::error::GaitError;
use crate::gait::recording::{Channel, Event, Recording, SignalKind, split_unit};

/// Options for reading text files.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ReadOptions {
    /// Name of the time column (the `time_column` option); by default the first column called `time`,
    /// `timestamp`, `t` or `frame time` (case ignored, unit suffix removed).
    pub time_column: Option<String>,
}

/// Field separator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Delimiter {
    /// `,`
    Comma,
    /// tab
    Tab,
    /// `;`
    Semicolon,
    /// runs of spaces or tabs
    Whitespace,
}

impl Delimiter {
    fn split(self, line: &str) -> Vec<&str> {
        match self {
            Delimiter::Comma => line.split(',').map(str::trim).collect(),
            Delimiter::Tab => line.split('\t').map(str::trim).collect(),
            Delimiter::Semicolon => line.split(';').map(str::trim).collect(),
            Delimiter::Whitespace => line.split_whitespace().collect(),
        }
    }

    fn detect(line: &str) -> Self {
        if line.contains('\t') {
            Delimiter::Tab
        } else if line.contains(',') {
            Delimiter::Comma
        } else if line.contains(';') {
            Delimiter::Semicolon
        } else {
            Delimiter::Whitespace
        }
    }
}

/// A parsed table: column labels and numeric columns.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// Column labels as written.
    pub labels: Vec<String>,
    /// Columns (each as long as the number of data rows).
    pub columns: Vec<Vec<f64>>,
    /// Comment lines (without the comment sign), in order.
    pub comments: Vec<String>,
}

pub(crate) fn perr(
    name: &str,
    location: impl Into<String>,
    reason: impl Into<String>,
) -> GaitError {
    GaitError::Parse {
        source_name: name.to_string(),
        location: location.into(),
        reason: reason.into(),
    }
}

/// Decodes `bytes` as UTF-8 text (a leading BOM is dropped).
///
/// # Errors
/// [`GaitError::Parse`] naming the line of the first invalid byte.
pub fn utf8<'a>(bytes: &'a [u8], name: &str) -> Result<&'a str, GaitError> {
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    if let Some((k, line)) = bytes
        .split(|&b| b == b'\n')
        .enumerate()
        .find(|(_, l)| l.len() > crate::limits::MAX_LINE_BYTES)
    {
        return Err(perr(
            name,
            format!("line {}", k + 1),
            format!(
                "{} bytes long; at most {} bytes per line (limits::MAX_LINE_BYTES)",
                crate::limits::thousands(line.len() as u64),
                crate::limits::thousands(crate::limits::MAX_LINE_BYTES as u64)
            ),
        ));
    }
    std::str::from_utf8(bytes).map_err(|e| {
        let line = bytes[..e.valid_up_to()]
            .iter()
            .filter(|&&b| b == b'\n')
            .count()
            + 1;
        perr(
            name,
            format!("line {line}"),
            "not UTF-8 text (a binary file? give `input_format` c3d for C3D)",
        )
    })
}

/// Parses one cell.
pub(crate) fn cell(s: &str) -> Result<f64, ()> {
    match s {
        "" | "NaN" | "nan" | "NAN" | "NA" | "N/A" | "na" => Ok(f64::NAN),
        _ => {
            let first = s.as_bytes()[0];
            if !(first.is_ascii_digit() || matches!(first, b'-' | b'+' | b'.')) {
                return Err(());
            }
            match s.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                Ok(v) if v.is_nan() => Ok(f64::NAN),
                _ => Err(()),
            }
        }
    }
}

/// Refuses a header of more than [`crate::limits::MAX_COLUMNS`] columns.
fn check_columns(name: &str, line: usize, n: usize) -> Result<(), GaitError> {
    if n > crate::limits::MAX_COLUMNS {
        return Err(perr(
            name,
            format!("line {line}"),
            format!(
                "{} columns; at most {} (limits::MAX_COLUMNS)",
                crate::limits::thousands(n as u64),
                crate::limits::thousands(crate::limits::MAX_COLUMNS as u64)
            ),
        ));
    }
    Ok(())
}

/// Parses a delimited text table (see the module doc for the layout rules).
///
/// # Errors
/// [`GaitError::Parse`] for non-UTF-8 bytes, no header, no data, ragged or truncated rows,
/// cells that are not numbers, duplicate column labels.
pub fn parse_table(
    bytes: &[u8],
    name: &str,
    delimiter: Option<Delimiter>,
) -> Result<Table, GaitError> {
    let text = utf8(bytes, name)?;
    let mut comments: Vec<(usize, String)> = Vec::new();
    let mut header: Option<(usize, Vec<String>, Delimiter)> = None;
    let mut columns: Vec<Vec<f64>> = Vec::new();
    let mut n_rows = 0usize;
    let mut first_data_line: Option<usize> = None;
    let total_lines = text.lines().count();
    for (k, raw) in text.lines().enumerate() {
        let lineno = k + 1;
        let line = raw.trim_end_matches('\r');
        let trimmed = line.trim();
        if trimmed.is_empty() {
            continue;
        }
        if header.is_none() && (trimmed.starts_with('%') || trimmed.starts_with('#')) {
            let c = trimmed.trim_start_matches(['%', '#']).trim().to_string();
            comments.push((lineno, c));
            continue;
        }
        if header.is_some() && (trimmed.starts_with('%') || trimmed.starts_with('#')) {
            continue;
        }
        let delim = match &header {
            Some((_, _, d)) => *d,
            None => delimiter.unwrap_or_else(|| Delimiter::detect(line)),
        };
        let fields = delim.split(line);
        if header.is_none() {
            // A line is data if all its fields are numbers, or if most are and a comment line
            // with as many fields precedes it (then the odd cell is reported as corrupt).
            let n_num = fields.iter().filter(|f| cell(f).is_ok()).count();
            let comment_fits = comments.last().is_some_and(|(_, c)| {
                delimiter
                    .unwrap_or_else(|| Delimiter::detect(c))
                    .split(c)
                    .len()
                    == fields.len()
            });
            let numeric = n_num == fields.len() || (comment_fits && 2 * n_num > fields.len());
            if numeric {
                // The header is the last comment line, split with the same delimiter.
                let Some((cl, c)) = comments.last() else {
                    return Err(perr(
                        name,
                        format!("line {lineno}"),
                        "no header line with column names before the first row of numbers",
                    ));
                };
                let d = delimiter.unwrap_or_else(|| Delimiter::detect(c));
                let labels: Vec<String> = d.split(c).iter().map(|s| s.to_string()).collect();
                if labels.len() != fields.len() {
                    return Err(perr(
                        name,
                        format!("line {cl}"),
                        format!(
                            "the header comment has {} fields but the first data row (line {lineno}) has {}",
                            labels.len(),
                            fields.len()
                        ),
                    ));
                }
                check_columns(name, *cl, labels.len())?;
                header = Some((*cl, labels, d));
                columns = vec![Vec::new(); fields.len()];
            } else {
                check_columns(name, lineno, fields.len())?;
                let labels: Vec<String> = fields.iter().map(|s| s.to_string()).collect();
                header = Some((lineno, labels, delim));
                columns = vec![Vec::new(); fields.len()];
                continue;
            }
        }
        let (hl, labels, d) = header.as_ref().expect("header set above");
        let fields = d.split(line);
        if fields.len() != labels.len() {
            let truncated = lineno == total_lines && fields.len() < labels.len();
            return Err(perr(
                name,
                format!("line {lineno}"),
                format!(
                    "{} fields, the header (line {hl}) has {}{}",
                    fields.len(),
                    labels.len(),
                    if truncated { " (truncated file?)" } else { "" }
                ),
            ));
        }
        for (j, f) in fields.iter().enumerate() {
            let v = cell(f).map_err(|()| {
                perr(
                    name,
                    format!("line {lineno}, column '{}'", labels[j]),
                    format!("'{f}' is not a number"),
                )
            })?;
            columns[j].push(v);
        }
        first_data_line.get_or_insert(lineno);
        n_rows += 1;
    }
    let Some((hl, labels, _)) = header else {
        return Err(perr(name, "file", "no header and no data (empty file?)"));
    };
    if n_rows == 0 {
        return Err(perr(
            name,
            format!("line {hl}"),
            "a header but no data rows (truncated file?)",
        ));
    }
    let mut seen = std::collections::HashSet::with_capacity(labels.len());
    for (j, l) in labels.iter().enumerate() {
        if l.is_empty() {
            return Err(perr(
                name,
                format!("line {hl}"),
                format!("column {} has no name", j + 1),
            ));
        }
        if !seen.insert(l.as_str()) {
            return Err(perr(
                name,
                format!("line {hl}"),
                format!("column name '{l}' appears twice"),
            ));
        }
    }
    Ok(Table {
        labels,
        columns,
        comments: comments.into_iter().map(|(_, c)| c).collect(),
    })
}

/// Names accepted as the time column when the `time_column` option is not given.
const TIME_NAMES: [&str; 6] = [
    "time",
    "timestamp",
    "t",
    "times",
    "frame time",
    "time_stamp",
];

/// Turns a table into a [`Recording`], taking the time column from `opts` or by name.
///
/// # Errors
/// [`GaitError::MissingColumn`] if there is no time column; [`GaitError::Unit`] if its unit is
/// not a time; [`GaitError::Time`] for a bad time axis.
pub fn to_recording(
    table: Table,
    name: &str,
    opts: &ReadOptions,
    events: Vec<Event>,
) -> Result<Recording, GaitError> {
    let split: Vec<(String, Option<String>)> = table.labels.iter().map(|l| split_unit(l)).collect();
    let idx = match &opts.time_column {
        Some(tc) => table
            .labels
            .iter()
            .position(|l| l == tc)
            .or_else(|| split.iter().position(|(n, _)| n == tc))
            .or_else(|| table.labels.iter().position(|l| l.eq_ignore_ascii_case(tc))),
        None => split
            .iter()
            .position(|(n, _)| TIME_NAMES.contains(&n.to_ascii_lowercase().as_str())),
    };
    let Some(ti) = idx else {
        return Err(GaitError::MissingColumn {
            source_name: name.to_string(),
            column: opts.time_column.clone().unwrap_or_else(|| "time".into()),
            wanted: "time axis; name it with `time_column`".into(),
            available: table.labels.join(", "),
        });
    };
    let factor = match &split[ti].1 {
        Some(u) => SignalKind::Time
            .factor(u)
            .map_err(|reason| GaitError::Unit {
                source_name: name.to_string(),
                column: table.labels[ti].clone(),
                reason,
            })?,
        None => 1.0,
    };
    let time_label = table.labels[ti].clone();
    let mut columns = table.columns;
    let time: Vec<f64> = columns[ti].iter().map(|t| t * factor).collect();
    let mut channels = Vec::with_capacity(columns.len().saturating_sub(1));
    for (j, (label, (base, unit))) in table.labels.into_iter().zip(split).enumerate() {
        if j == ti {
            continue;
        }
        channels.push(Channel {
            name: base,
            label,
            unit,
            values: std::mem::take(&mut columns[j]),
        });
    }
    Recording::new(name, time_label, time, channels, events)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_from_comment_line_and_tabs() {
        let t = "% TimeStamp\tA.PosX\tB\n7.00\t1.5\tNaN \n7.01\t 1.6\t2\n";
        let tab = parse_table(t.as_bytes(), "f", None).unwrap();
        assert_eq!(tab.labels, vec!["TimeStamp", "A.PosX", "B"]);
        assert!(tab.columns[2][0].is_nan());
        assert_eq!(tab.columns[1], vec![1.5, 1.6]);
        let r = to_recording(tab, "f", &ReadOptions::default(), vec![]).unwrap();
        assert!((r.rate_hz - 100.0).abs() < 1e-6);
    }

    #[test]
    fn csv_with_units_in_names() {
        let t = "# a comment\ntime_s,knee_flexion_deg\n0,1\n0.01,2\n0.02,3\n";
        let tab = parse_table(t.as_bytes(), "f", None).unwrap();
        let r = to_recording(tab, "f", &ReadOptions::default(), vec![]).unwrap();
        assert_eq!(r.channels[0].name, "knee_flexion");
        assert_eq!(r.channels[0].unit.as_deref(), Some("deg"));
        let t = "time_ms knee\n0 1\n10 2\n";
        let tab = parse_table(t.as_bytes(), "f", None).unwrap();
        let r = to_recording(tab, "f", &ReadOptions::default(), vec![]).unwrap();
        assert!((r.time_s[1] - 0.01).abs() < 1e-15);
    }

    #[test]
    fn malformed_text_is_named() {
        let cases = [
            ("", "empty"),
            ("time,a\n", "no data"),
            ("time,a\n0,1\n0.01,x\n", "'x' is not a number"),
            ("time,a\n0,1\n0.01,2,3\n", "3 fields"),
            ("time,a,b\n0,1,2\n0.01,2\n", "truncated"),
            ("1,2\n3,4\n", "no header"),
            ("time,a,a\n0,1,2\n", "appears twice"),
            ("time,a\n0,inf\n", "not a number"),
        ];
        for (text, want) in cases {
            let e = parse_table(text.as_bytes(), "f.csv", None).unwrap_err();
            assert!(e.to_string().contains(want), "{text:?}: {e}");
        }
        let e = parse_table(b"time,a\n0,\xff\n", "f.csv", None).unwrap_err();
        assert!(e.to_string().contains("UTF-8"), "{e}");
        let tab = parse_table(b"time_deg,a\n0,1\n1,2\n", "f", None).unwrap();
        let e = to_recording(tab, "f", &ReadOptions::default(), vec![]).unwrap_err();
        assert!(e.to_string().contains("angle"), "{e}");
        let tab = parse_table(b"x,a\n0,1\n1,2\n", "f", None).unwrap();
        let e = to_recording(tab, "f", &ReadOptions::default(), vec![]).unwrap_err();
        assert!(e.to_string().contains("name it with `time_column`"), "{e}");
    }
}
