//! OpenSim motion (`.mot`) and storage (`.sto`) files.
//!
//! Layout: free header lines up to a line `endheader`; among them `inDegrees=yes|no` (angles in
//! degrees or radians; absent = radians, OpenSim's default for `.sto`) and, optionally,
//! `nRows=N` / `datarows N` (checked against the rows read, to catch a truncated file). Then a
//! line of column labels and tab- or whitespace-separated rows. The time column is `time`.
//!
//! Units follow OpenSim's column names ([`column_unit`]): an inverse-dynamics generalized force
//! `*_moment` (or `*_torque`) is in N·m and `*_force` in N; a force-plate column
//! `ground_force_*_v*` is a force (N), `ground_force_*_p*` a centre of pressure (m),
//! `ground_moment_*`/`ground_torque_*` a moment (N·m); a translational coordinate `*_tx|_ty|_tz`
//! is in m. Every other column is a rotational model coordinate with the angle unit of
//! `inDegrees`. Check the sign of your model's knee coordinate (the `columns` item
//! `knee=-knee_angle_r:deg` negates it). No equation of the seed papers is implemented here.

use super::text::{Delimiter, ReadOptions, Table, cell, perr, to_recording, utf8};
use crate::gait::error::GaitError;
use crate::gait::recording::Recording;

/// Reads an OpenSim `.mot`/`.sto` file.
///
/// # Errors
/// [`GaitError::Parse`] for a missing `endheader`, a missing label line, bad cells, ragged rows
/// or fewer rows than the header's `nRows`; errors of [`to_recording`].
pub fn read(bytes: &[u8], name: &str, opts: &ReadOptions) -> Result<Recording, GaitError> {
    let text = utf8(bytes, name)?;
    let mut lines = text.lines().enumerate();
    let mut in_degrees = false;
    let mut n_rows: Option<usize> = None;
    let mut found_end = false;
    for (k, l) in lines.by_ref() {
        let l = l.trim();
        if l.eq_ignore_ascii_case("endheader") {
            found_end = true;
            break;
        }
        let lower = l.to_ascii_lowercase();
        if let Some(v) = lower.strip_prefix("indegrees=") {
            in_degrees = match v.trim() {
                "yes" => true,
                "no" => false,
                other => {
                    return Err(perr(
                        name,
                        format!("line {}, inDegrees", k + 1),
                        format!("'{other}' is neither yes nor no (angles in degrees or radians)"),
                    ));
                }
            };
        } else if let Some(v) = lower
            .strip_prefix("nrows=")
            .or_else(|| lower.strip_prefix("datarows"))
        {
            n_rows = v.trim().parse().ok();
        }
    }
    if !found_end {
        return Err(perr(
            name,
            "header",
            "no 'endheader' line: not an OpenSim .mot/.sto file (or truncated)",
        ));
    }
    let mut label_line = None;
    let mut labels: Vec<String> = Vec::new();
    let mut columns: Vec<Vec<f64>> = Vec::new();
    let mut rows = 0usize;
    for (k, l) in lines {
        let lineno = k + 1;
        let l = l.trim_end_matches('\r');
        if l.trim().is_empty() {
            continue;
        }
        let delim = if l.contains('\t') {
            Delimiter::Tab
        } else {
            Delimiter::Whitespace
        };
        let fields: Vec<&str> = match delim {
            Delimiter::Tab => l.split('\t').map(str::trim).collect(),
            _ => l.split_whitespace().collect(),
        };
        if label_line.is_none() {
            if fields.len() > crate::limits::MAX_COLUMNS {
                return Err(perr(
                    name,
                    format!("line {lineno}"),
                    format!(
                        "{} column labels; at most {} (limits::MAX_COLUMNS)",
                        fields.len(),
                        crate::limits::MAX_COLUMNS
                    ),
                ));
            }
            labels = fields.iter().map(|s| s.to_string()).collect();
            columns = vec![Vec::new(); labels.len()];
            label_line = Some(lineno);
            continue;
        }
        if fields.len() != labels.len() {
            return Err(perr(
                name,
                format!("line {lineno}"),
                format!(
                    "{} fields, the column labels have {} (truncated file?)",
                    fields.len(),
                    labels.len()
                ),
            ));
        }
        for (j, f) in fields.iter().enumerate() {
            columns[j].push(cell(f).map_err(|()| {
                perr(
                    name,
                    format!("line {lineno}, column '{}'", labels[j]),
                    format!("'{f}' is not a number"),
                )
            })?);
        }
        rows += 1;
    }
    if label_line.is_none() || rows == 0 {
        return Err(perr(
            name,
            "data",
            "no column labels or no data rows after 'endheader'",
        ));
    }
    if let Some(n) = n_rows {
        if rows < n {
            return Err(perr(
                name,
                "data",
                format!("{rows} rows, the header says nRows={n} (truncated file?)"),
            ));
        }
    }
    let angle_unit = if in_degrees { "deg" } else { "rad" };
    let labels = labels
        .into_iter()
        .map(|l| {
            if l.eq_ignore_ascii_case("time") {
                l
            } else {
                let unit = column_unit(&l, angle_unit);
                format!("{l} [{unit}]")
            }
        })
        .collect();
    let table = Table {
        labels,
        columns,
        comments: Vec::new(),
    };
    let mut opts = opts.clone();
    if opts.time_column.is_none() {
        opts.time_column = Some("time".into());
    }
    to_recording(table, name, &opts, Vec::new())
}

/// The unit of an OpenSim column called `label` (see the module doc): N·m, N or m by
/// OpenSim's naming of generalized forces, force-plate columns and translations, else
/// `angle_unit` (`deg` or `rad`, from `inDegrees`).
pub fn column_unit(label: &str, angle_unit: &'static str) -> &'static str {
    let l = label.to_ascii_lowercase();
    let plate = l.contains("ground_force") || l.starts_with("force") || l.contains("_force_");
    if l.contains("ground_moment") || l.contains("ground_torque") {
        "N m"
    } else if plate
        && (l.contains("_p_") || l.ends_with("_px") || l.ends_with("_py") || l.ends_with("_pz"))
    {
        "m"
    } else if plate
        && (l.contains("_v_") || l.ends_with("_vx") || l.ends_with("_vy") || l.ends_with("_vz"))
    {
        "N"
    } else if l.ends_with("_moment") || l.ends_with("_torque") {
        "N m"
    } else if l.ends_with("_force") {
        "N"
    } else if l.ends_with("_tx") || l.ends_with("_ty") || l.ends_with("_tz") {
        "m"
    } else {
        angle_unit
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_a_mot_in_degrees() {
        let t = "walk\nversion=1\nnRows=3\nnColumns=2\ninDegrees=yes\nendheader\ntime\tknee_angle_r\n0\t1\n0.01\t2\n0.02\t3\n";
        let r = read(t.as_bytes(), "w.mot", &ReadOptions::default()).unwrap();
        assert_eq!(r.channels[0].name, "knee_angle_r");
        assert_eq!(r.channels[0].unit.as_deref(), Some("deg"));
        let cut = &t[..t.len() - 7];
        let e = read(cut.as_bytes(), "w.mot", &ReadOptions::default()).unwrap_err();
        assert!(e.to_string().contains("truncated"), "{e}");
        let e = read(b"time\tknee\n0\t1\n", "w.mot", &ReadOptions::default()).unwrap_err();
        assert!(e.to_string().contains("endheader"), "{e}");
    }

    #[test]
    fn opensim_column_names_carry_their_units() {
        let t = "ID\ninDegrees=no\nendheader\ntime\tknee_angle_r_moment\tknee_angle_r_beta_force\tpelvis_tx\tknee_angle_r\n0\t-4\t1\t0.5\t0.1\n0.004\t-3\t1\t0.5\t0.2\n";
        let r = read(t.as_bytes(), "w_ID.sto", &ReadOptions::default()).unwrap();
        let units: Vec<_> = r
            .channels
            .iter()
            .map(|c| c.unit.as_deref().unwrap())
            .collect();
        assert_eq!(units, ["N m", "N", "m", "rad"]);
        for (label, unit) in [
            ("ground_force_1_v_2", "N"),
            ("ground_force_vy", "N"),
            ("1_ground_force_px", "m"),
            ("ground_force_2_p_1", "m"),
            ("ground_moment_1_m_2", "N m"),
            ("1_ground_torque_y", "N m"),
            ("hip_flexion_r", "deg"),
        ] {
            assert_eq!(column_unit(label, "deg"), unit, "{label}");
        }
    }
}
