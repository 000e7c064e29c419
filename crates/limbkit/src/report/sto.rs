//! OpenSim storage files (`.sto`): time series as OpenSim writes and reads them.
//!
//! Layout (OpenSim's `Storage` format, version 1, as in the inverse-dynamics output
//! `*_ID.sto`): a first line with the file's name, then `version=1`, `nRows=N` (data rows),
//! `nColumns=M` (columns including `time`), `inDegrees=yes|no` (the unit of the rotational
//! columns), `endheader`; a tab-separated line of labels starting with `time`; then one
//! tab-separated row per instant. Numbers are written in Rust's shortest round-trip form, so
//! a reader gets back exactly the doubles written (limbkit's own reader,
//! [`crate::gait::read::mot`], is tested to). OpenSim infers nothing from a label but its
//! coordinate or actuator name; limbkit's reader gives `*_moment`/`*_torque` columns N·m,
//! `*_force` N, and every other column the angle unit of `inDegrees`, so non-angle signals
//! (current, voltage) are read back as written, without conversion.

use crate::error::InvalidInput;

/// A storage table: a name, the time column (s) and named columns of equal length.
#[derive(Debug, Clone, PartialEq)]
pub struct Storage {
    /// First header line (OpenSim shows it as the storage's name).
    pub name: String,
    /// Rotational columns are in degrees (`inDegrees=yes`) or radians.
    pub in_degrees: bool,
    /// Time of each row (s), non-decreasing.
    pub time: Vec<f64>,
    /// Column labels and values, one value per time.
    pub columns: Vec<(String, Vec<f64>)>,
}

impl Storage {
    /// An empty storage with `name` and the times `time` (s), angles in radians.
    pub fn new(name: impl Into<String>, time: Vec<f64>) -> Self {
        Self {
            name: name.into(),
            in_degrees: false,
            time,
            columns: Vec::new(),
        }
    }

    /// Adds column `label` (builder style).
    pub fn column(mut self, label: impl Into<String>, values: Vec<f64>) -> Self {
        self.columns.push((label.into(), values));
        self
    }

    /// The file's text.
    ///
    /// # Errors
    /// [`InvalidInput`] naming the column for a label that is empty, holds whitespace or is
    /// `time`, a duplicate label, a column whose length differs from the time column's, a
    /// non-finite value, no rows, or times that decrease.
    pub fn to_text(&self) -> Result<String, InvalidInput> {
        let n = self.time.len();
        if n == 0 {
            return Err(InvalidInput::new(
                "time",
                0,
                "a storage file needs at least one row",
            ));
        }
        if self.time.windows(2).any(|w| w[1] < w[0]) || self.time.iter().any(|t| !t.is_finite()) {
            return Err(InvalidInput::new(
                "time",
                "",
                "times must be finite and non-decreasing",
            ));
        }
        for (k, (label, values)) in self.columns.iter().enumerate() {
            let bad = |reason: &str| Err(InvalidInput::new(format!("column {label:?}"), k, reason));
            if label.is_empty() || label.chars().any(char::is_whitespace) {
                return bad("a label must be non-empty and hold no whitespace");
            }
            if label.eq_ignore_ascii_case("time")
                || self.columns[..k].iter().any(|(l, _)| l == label)
            {
                return bad("labels must be unique and not 'time'");
            }
            if values.len() != n {
                return bad("every column needs one value per time");
            }
            if values.iter().any(|v| !v.is_finite()) {
                return bad("values must be finite");
            }
        }
        let name = self.name.replace(['\n', '\r'], " ");
        let mut s = format!(
            "{name}\nversion=1\nnRows={n}\nnColumns={}\ninDegrees={}\nendheader\ntime",
            self.columns.len() + 1,
            if self.in_degrees { "yes" } else { "no" }
        );
        for (label, _) in &self.columns {
            s.push('\t');
            s.push_str(label);
        }
        s.push('\n');
        for (k, t) in self.time.iter().enumerate() {
            s.push_str(&t.to_string());
            for (_, v) in &self.columns {
                s.push('\t');
                s.push_str(&v[k].to_string());
            }
            s.push('\n');
        }
        Ok(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_follows_opensim() {
        let s = Storage::new("Joint angles", vec![0.0, 0.01])
            .column("knee", vec![0.1, -0.2])
            .to_text()
            .unwrap();
        let lines: Vec<&str> = s.lines().collect();
        assert_eq!(
            lines[..7],
            [
                "Joint angles",
                "version=1",
                "nRows=2",
                "nColumns=2",
                "inDegrees=no",
                "endheader",
                "time\tknee"
            ]
        );
        assert_eq!(lines[8], "0.01\t-0.2");
    }

    #[test]
    fn bad_columns_are_named() {
        let e = Storage::new("x", vec![0.0])
            .column("a b", vec![1.0])
            .to_text()
            .unwrap_err();
        assert!(e.to_string().contains("a b"), "{e}");
        let e = Storage::new("x", vec![0.0, 1.0])
            .column("a", vec![1.0])
            .to_text()
            .unwrap_err();
        assert!(e.to_string().contains("one value per time"), "{e}");
        let e = Storage::new("x", vec![0.0])
            .column("a", vec![f64::NAN])
            .to_text()
            .unwrap_err();
        assert!(e.to_string().contains("finite"), "{e}");
    }
}
