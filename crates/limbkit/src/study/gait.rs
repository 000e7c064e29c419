//! The output files of a gait summary (`limbkit gait summarize --out DIR`): the summary as
//! JSON, the stride and curve tables as CSV, the seed000.fig6 plot for the data (SVG, PNG) and
//! `report.html`. The gait module computes and draws ([`crate::gait::summarize`],
//! [`GaitSummary::figure`]); turning that into a set of files is this study-layer step. No
//! equation of the seed papers is implemented here.

use crate::gait::GaitSummary;
use crate::report::{Block, OutputSet, Report, Section, Table, fmt_num};
use crate::study::error::Error;

/// `summary.json`, `strides.csv`, `curves.csv`, `gait_summary.svg/png`, `report.html` of
/// `summary`.
///
/// # Errors
/// [`Error::Internal`] if the figure cannot be drawn or the summary serialised.
pub fn outputs(summary: &GaitSummary) -> Result<OutputSet, Error> {
    let internal = |e: &dyn std::fmt::Display| Error::Internal(e.to_string());
    let fig = summary.figure();
    let mut set = OutputSet::new();
    let json = serde_json::to_string_pretty(summary).map_err(|e| internal(&e))?;
    set.add("summary.json", json + "\n")?;
    set.add("strides.csv", summary.strides_table().to_csv())?;
    set.add("curves.csv", summary.curves_table().to_csv())?;
    let svg = fig.svg().map_err(|e| internal(&e))?;
    set.add("gait_summary.svg", svg.clone())?;
    set.add("gait_summary.png", fig.png().map_err(|e| internal(&e))?)?;
    set.add("report.html", report(summary, svg).to_html())?;
    Ok(set)
}

/// `report.html`: strides (included and excluded), the knee kinematics plot (`svg`), the design
/// targets and the notes.
fn report(s: &GaitSummary, svg: String) -> Report {
    let mut report = Report::new(
        "limbkit gait summary",
        format!(
            "limbkit {} · strides, mean ± SD curves, design targets",
            crate::VERSION
        ),
    )
    .section(strides_section(s));
    let mut kin = Section::new("Knee kinematics over the gait cycle (after seed 000 Figure 6)");
    kin.blocks.push(Block::Svg {
        caption: "(a) knee angular speed, mean (black) ± 1 SD (grey); (b) knee angle, mean (red) ± 1 SD (pink)".into(),
        svg,
    });
    let t = &s.design_targets;
    let (lo, hi) = t.knee_rom_interval_rad();
    let m = &t.knee_moment;
    let targets = Section::new("Design targets").paragraph(format!(
        "Knee range of the mean curve {}–{}° ({}°), cycle time {} s. Knee moment demand {} N·m/kg (range {}–{}), source: {}.",
        fmt_num(lo.to_degrees(), 4),
        fmt_num(hi.to_degrees(), 4),
        fmt_num((hi - lo).to_degrees(), 4),
        t.cycle_time_s().map_or("—".into(), |c| fmt_num(c, 4)),
        fmt_num(m.peak_n_m_per_kg, 3),
        fmt_num(m.low_n_m_per_kg, 3),
        fmt_num(m.high_n_m_per_kg, 3),
        m.source.describe()
    ));
    report = report.section(kin).section(targets);
    if !s.warnings.is_empty() {
        let mut w = Section::new("Notes");
        for x in &s.warnings {
            w = w.paragraph(x.clone());
        }
        report = report.section(w);
    }
    report
}

/// The "Strides" section: the recording, the method, the filter and both stride tables.
fn strides_section(s: &GaitSummary) -> Section {
    let mut sec = Section::new("Strides")
        .paragraph(format!(
            "{}: {} leg, {}, heel strikes by {}; {}.",
            s.source,
            s.side,
            s.sample_rate_hz
                .map_or_else(|| "no sample rate (a table)".to_string(), |f| format!("{} Hz", fmt_num(f, 5))),
            s.heel_strike_method,
            match s.lowpass_hz {
                Some(f) => format!(
                    "zero-phase 2nd-order Butterworth low-pass, {} Hz (−3 dB of the forward-backward filter)",
                    fmt_num(f, 4)
                ),
                None => "no filtering".into(),
            }
        ))
        .table("Included strides", s.strides_table());
    if !s.excluded_strides.is_empty() {
        let mut ex = Table::new(["t_start_s", "duration_s", "reason"]);
        for e in &s.excluded_strides {
            ex.push([
                format!("{:.3}", e.t_start_s),
                format!("{:.3}", e.duration_s),
                e.reason.clone(),
            ]);
        }
        sec = sec.table("Excluded strides", ex);
    }
    sec
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_treadmill_summary_makes_every_file() {
        let s = crate::gait::builtin::treadmill_summary().unwrap();
        let set = outputs(&s).unwrap();
        assert_eq!(set.len(), 6);
        let html = report(&s, "<svg/>".into()).to_html();
        assert!(
            html.contains("Design targets") && html.contains("measured ("),
            "{html}"
        );
    }
}
