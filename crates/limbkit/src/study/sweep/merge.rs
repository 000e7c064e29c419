//! `sweep merge`: every case's result gathered into one table (CSV and Parquet), the Pareto
//! front over the cases, and a report naming the missing and failed cases.
//!
//! The table has one row per planned case, in case order: `case`, `hash`, `seed`, `status`
//! (`ok`, `failed` or `missing`), the axis values as written in the case study, the metrics
//! (empty/null when absent), `pareto` (1 for the cases on the front), `error`. It holds nothing
//! that depends on how the cases were split or timed, so merging the results of N shards gives
//! the same bytes as one run. The front is over the `ok` cases with every `[pareto]` metric
//! present, maximised metrics negated, by Pareto dominance ([`crate::optimize::nsga2::non_dominated`]).
//!
//! Parquet is written with the `parquet` crate's low-level column writer (no Arrow, no
//! compression codecs: uncompressed pages, a fixed `created_by`), one row group; column names
//! are the CSV's with every character other than a letter, digit or `_` replaced by `_`.

use std::path::Path;
use std::sync::Arc;

use serde::Serialize;

use super::execute::{CaseResult, done};
use super::plan::{Manifest, read_manifest};
use crate::optimize::nsga2::non_dominated;
use crate::report::html::{Report, Section, Table, escape};
use crate::report::output::{OutputSet, write_dir};
use crate::report::plot::{Axis, Figure, Series, Style};
use crate::study::error::Error;

/// One failed case.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Failed {
    /// The case id.
    pub id: String,
    /// The study's error message.
    pub error: String,
}

/// The merged sweep.
#[derive(Debug, Clone, Serialize)]
pub struct MergeOutcome {
    /// Planned cases.
    pub cases: usize,
    /// Cases with an `ok` result.
    pub ok: usize,
    /// Failed cases and why.
    pub failed: Vec<Failed>,
    /// Cases with no result (not run yet, or their shard was killed before them).
    pub missing: Vec<String>,
    /// Cases on the Pareto front, in case order.
    pub pareto: Vec<String>,
    /// The front's metrics (minimised as given, maximised as given).
    pub pareto_metrics: Vec<String>,
    /// Sum of the cases' wall times (s), as run.
    pub case_time_total_s: f64,
    /// Mean wall time of an `ok` or failed case (s).
    pub case_time_mean_s: Option<f64>,
    /// The table as CSV.
    #[serde(skip)]
    pub csv: String,
    /// The table as Parquet.
    #[serde(skip)]
    pub parquet: Vec<u8>,
    /// The output files (`cases.csv`, `cases.parquet`, `pareto.csv`, `summary.json`,
    /// `report.html`, the scatter plot).
    #[serde(skip)]
    pub outputs: OutputSet,
}

fn plot(e: crate::report::plot::PlotError) -> Error {
    Error::Internal(format!("plot: {e}"))
}

fn num(v: Option<f64>) -> String {
    v.map_or(String::new(), |x| format!("{x}"))
}

fn csv_of(header: &[String], rows: &[Vec<String>]) -> Result<String, Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let internal = |e: csv::Error| Error::Internal(format!("CSV: {e}"));
    w.write_record(header).map_err(internal)?;
    for r in rows {
        w.write_record(r).map_err(internal)?;
    }
    let bytes = w
        .into_inner()
        .map_err(|e| Error::Internal(format!("CSV: {e}")))?;
    String::from_utf8(bytes).map_err(|e| Error::Internal(e.to_string()))
}

fn column_name(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// The table as Parquet: text columns, `seed` INT64, metric columns optional DOUBLE.
fn parquet_of(m: &Manifest, rows: &[Row]) -> Result<Vec<u8>, Error> {
    use parquet::data_type::{ByteArray, ByteArrayType, DoubleType, Int64Type};
    use parquet::file::properties::WriterProperties;
    use parquet::file::writer::SerializedFileWriter;
    use parquet::schema::parser::parse_message_type;
    let pq = |e: parquet::errors::ParquetError| Error::Internal(format!("Parquet: {e}"));
    let mut fields = vec![
        "REQUIRED BYTE_ARRAY case (UTF8);".to_string(),
        "REQUIRED BYTE_ARRAY hash (UTF8);".into(),
        "REQUIRED INT64 seed;".into(),
        "REQUIRED BYTE_ARRAY status (UTF8);".into(),
    ];
    for a in &m.axes {
        fields.push(format!("REQUIRED BYTE_ARRAY {} (UTF8);", column_name(a)));
    }
    for x in &m.metrics {
        fields.push(format!("OPTIONAL DOUBLE {};", column_name(x)));
    }
    fields.push("REQUIRED INT64 pareto;".into());
    fields.push("REQUIRED BYTE_ARRAY error (UTF8);".into());
    let schema = Arc::new(
        parse_message_type(&format!("message sweep {{ {} }}", fields.join(" "))).map_err(pq)?,
    );
    let props = Arc::new(
        WriterProperties::builder()
            .set_created_by("limbkit sweep".into())
            .build(),
    );
    let mut buf = Vec::new();
    let mut w = SerializedFileWriter::new(&mut buf, schema, props).map_err(pq)?;
    let mut rg = w.next_row_group().map_err(pq)?;
    let (na, nm) = (m.axes.len(), m.metrics.len());
    let mut col = 0usize;
    while let Some(mut c) = rg.next_column().map_err(pq)? {
        let text = |f: &dyn Fn(&Row) -> String| -> Vec<ByteArray> {
            rows.iter()
                .map(|r| ByteArray::from(f(r).as_str()))
                .collect()
        };
        match col {
            0 => c
                .typed::<ByteArrayType>()
                .write_batch(&text(&|r| r.id.clone()), None, None),
            1 => c
                .typed::<ByteArrayType>()
                .write_batch(&text(&|r| r.hash.clone()), None, None),
            2 => {
                let v: Vec<i64> = rows.iter().map(|r| r.seed as i64).collect();
                c.typed::<Int64Type>().write_batch(&v, None, None)
            }
            3 => c
                .typed::<ByteArrayType>()
                .write_batch(&text(&|r| r.status.clone()), None, None),
            k if k < 4 + na => {
                let a = k - 4;
                c.typed::<ByteArrayType>()
                    .write_batch(&text(&|r| r.values[a].clone()), None, None)
            }
            k if k < 4 + na + nm => {
                let j = k - 4 - na;
                let v: Vec<f64> = rows.iter().filter_map(|r| r.metrics[j]).collect();
                let def: Vec<i16> = rows
                    .iter()
                    .map(|r| i16::from(r.metrics[j].is_some()))
                    .collect();
                c.typed::<DoubleType>().write_batch(&v, Some(&def), None)
            }
            k if k == 4 + na + nm => {
                let v: Vec<i64> = rows.iter().map(|r| i64::from(r.pareto)).collect();
                c.typed::<Int64Type>().write_batch(&v, None, None)
            }
            _ => c
                .typed::<ByteArrayType>()
                .write_batch(&text(&|r| r.error.clone()), None, None),
        }
        .map_err(pq)?;
        c.close().map_err(pq)?;
        col += 1;
    }
    rg.close().map_err(pq)?;
    w.close().map_err(pq)?;
    Ok(buf)
}

struct Row {
    id: String,
    hash: String,
    seed: u64,
    status: String,
    values: Vec<String>,
    metrics: Vec<Option<f64>>,
    pareto: bool,
    error: String,
}

/// Gathers the results of the sweep in `dir` and builds the outputs (does not write them).
///
/// # Errors
/// [`Error::Invalid`] for a missing or foreign manifest, or a `[pareto]` metric that is not a
/// metric; [`Error::Internal`] if the table cannot be encoded.
pub fn merge(dir: &Path) -> Result<MergeOutcome, Error> {
    let m = read_manifest(dir)?;
    let results: Vec<Option<CaseResult>> = m.cases.iter().map(|c| done(dir, c)).collect();
    let mut rows: Vec<Row> = m
        .cases
        .iter()
        .zip(&results)
        .map(|(c, r)| Row {
            id: c.id.clone(),
            hash: c.hash.clone(),
            seed: c.seed,
            status: r.as_ref().map_or("missing".into(), |r| r.status.clone()),
            values: c.values.clone(),
            metrics: r
                .as_ref()
                .map_or(vec![None; m.metrics.len()], |r| r.metrics.clone()),
            pareto: false,
            error: r.as_ref().and_then(|r| r.error.clone()).unwrap_or_default(),
        })
        .collect();
    let pareto_metrics: Vec<(usize, f64)> = m
        .pareto
        .minimize
        .iter()
        .map(|n| (n, 1.0))
        .chain(m.pareto.maximize.iter().map(|n| (n, -1.0)))
        .filter_map(|(n, s)| m.metrics.iter().position(|x| x == n).map(|j| (j, s)))
        .collect();
    let front = front_of(&rows, &pareto_metrics);
    for &i in &front {
        rows[i].pareto = true;
    }
    let mut header: Vec<String> = ["case", "hash", "seed", "status"]
        .map(String::from)
        .to_vec();
    header.extend(m.axes.iter().cloned());
    header.extend(m.metrics.iter().cloned());
    header.push("pareto".into());
    header.push("error".into());
    let table: Vec<Vec<String>> = rows
        .iter()
        .map(|r| {
            let mut v = vec![
                r.id.clone(),
                r.hash.clone(),
                r.seed.to_string(),
                r.status.clone(),
            ];
            v.extend(r.values.iter().cloned());
            v.extend(r.metrics.iter().map(|x| num(*x)));
            v.push(if r.pareto { "1" } else { "0" }.into());
            v.push(r.error.clone());
            v
        })
        .collect();
    let csv = csv_of(&header, &table)?;
    let front_rows: Vec<Vec<String>> = front.iter().map(|&i| table[i].clone()).collect();
    let pareto_csv = csv_of(&header, &front_rows)?;
    let parquet = parquet_of(&m, &rows)?;
    let times: Vec<f64> = results.iter().flatten().map(|r| r.elapsed_s).collect();
    let mut out = MergeOutcome {
        cases: m.cases.len(),
        ok: rows.iter().filter(|r| r.status == "ok").count(),
        failed: rows
            .iter()
            .filter(|r| r.status == "failed")
            .map(|r| Failed {
                id: r.id.clone(),
                error: r.error.clone(),
            })
            .collect(),
        missing: rows
            .iter()
            .filter(|r| r.status == "missing")
            .map(|r| r.id.clone())
            .collect(),
        pareto: front.iter().map(|&i| rows[i].id.clone()).collect(),
        pareto_metrics: pareto_metrics
            .iter()
            .map(|(j, _)| m.metrics[*j].clone())
            .collect(),
        case_time_total_s: times.iter().sum(),
        case_time_mean_s: (!times.is_empty())
            .then(|| times.iter().sum::<f64>() / times.len() as f64),
        csv: csv.clone(),
        parquet: parquet.clone(),
        outputs: OutputSet::new(),
    };
    let mut set = OutputSet::new();
    set.add("cases.csv", csv)?;
    set.add("cases.parquet", parquet)?;
    set.add("pareto.csv", pareto_csv)?;
    let summary = serde_json::to_string_pretty(&out).map_err(|e| Error::Internal(e.to_string()))?;
    set.add("summary.json", summary + "\n")?;
    let figure = scatter(&m, &rows, &pareto_metrics);
    if let Some(f) = &figure {
        set.add("pareto.svg", f.svg().map_err(plot)?)?;
        set.add("pareto.png", f.png().map_err(plot)?)?;
    }
    set.add(
        "report.html",
        report(&m, &out, &header, &front_rows, figure.as_ref())?,
    )?;
    out.outputs = set;
    Ok(out)
}

/// Indices of the rows on the front (ok, every pareto metric present).
fn front_of(rows: &[Row], metrics: &[(usize, f64)]) -> Vec<usize> {
    if metrics.is_empty() {
        return Vec::new();
    }
    let eligible: Vec<usize> = (0..rows.len())
        .filter(|&i| {
            rows[i].status == "ok" && metrics.iter().all(|(j, _)| rows[i].metrics[*j].is_some())
        })
        .collect();
    let pts: Vec<Vec<f64>> = eligible
        .iter()
        .map(|&i| {
            metrics
                .iter()
                .map(|(j, s)| s * rows[i].metrics[*j].unwrap_or(0.0))
                .collect()
        })
        .collect();
    non_dominated(&pts)
        .into_iter()
        .map(|k| eligible[k])
        .collect()
}

fn scatter(m: &Manifest, rows: &[Row], metrics: &[(usize, f64)]) -> Option<Figure> {
    let [(a, _), (b, _), ..] = metrics else {
        return None;
    };
    let pick = |on: bool| -> (Vec<f64>, Vec<f64>) {
        rows.iter()
            .filter(|r| r.pareto == on || !on)
            .filter_map(|r| Some((r.metrics[*a]?, r.metrics[*b]?)))
            .unzip()
    };
    let (ax, ay) = pick(false);
    let (fx, fy) = pick(true);
    if ax.is_empty() {
        return None;
    }
    Some(
        Figure::new(
            "pareto",
            "Cases and their Pareto front",
            Axis::new(&m.metrics[*a], ""),
            Axis::new(&m.metrics[*b], ""),
        )
        .with_series(Series::line("all cases", ax, ay).with_style(Style::Points))
        .with_series(Series::line("Pareto front", fx, fy).with_style(Style::LinePoints)),
    )
}

fn report(
    m: &Manifest,
    out: &MergeOutcome,
    header: &[String],
    front_rows: &[Vec<String>],
    figure: Option<&Figure>,
) -> Result<String, Error> {
    let mut s = Section::new("Cases").paragraph(format!(
        "{} study, {} planned cases: {} ok, {} failed, {} missing. Case time: {:.3} s in total{}.",
        m.study.name(),
        out.cases,
        out.ok,
        out.failed.len(),
        out.missing.len(),
        out.case_time_total_s,
        out.case_time_mean_s
            .map_or(String::new(), |t| format!(", {t:.3} s per case"))
    ));
    if !out.missing.is_empty() {
        s = s.paragraph(format!(
            "Missing (no result file): {}.",
            escape(&out.missing.join(", "))
        ));
    }
    if !out.failed.is_empty() {
        let mut t = Table::new(["case", "error"]);
        for f in &out.failed {
            t.push([f.id.clone(), f.error.clone()]);
        }
        s = s.table("Failed cases and why", t);
    }
    let mut p = Section::new("Pareto front").paragraph(if out.pareto_metrics.is_empty() {
        "No [pareto] metrics were named in the sweep file.".to_string()
    } else {
        format!(
            "{} cases on the front of {} (minimised: {}; maximised: {}).",
            out.pareto.len(),
            out.pareto_metrics.join(", "),
            m.pareto.minimize.join(", "),
            m.pareto.maximize.join(", ")
        )
    });
    let mut t = Table::new(header.iter().cloned());
    for r in front_rows {
        t.push(r.iter().cloned());
    }
    p = p.table("Cases on the front (cases/<case>.toml re-runs each)", t);
    if let Some(f) = figure {
        p = p.figure(f).map_err(plot)?;
    }
    Ok(Report::new("limbkit sweep", format!("{} cases", out.cases))
        .section(s)
        .section(p)
        .to_html())
}

/// Merges the sweep in `dir` and writes `dir/merged/` (replacing an earlier merge).
///
/// # Errors
/// As [`merge`], and [`Error::Output`] when the files cannot be written.
pub fn merge_and_write(dir: &Path) -> Result<MergeOutcome, Error> {
    let out = merge(dir)?;
    write_dir(&dir.join("merged"), &out.outputs, true)?;
    Ok(out)
}
