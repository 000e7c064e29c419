//! A gait recording as the readers deliver it: named [`Channel`]s on a uniform time axis, with
//! their declared units and the events stored in the file, plus the vocabulary shared by the
//! pipeline ([`Side`], [`Joint`], [`Event`], [`SignalKind`]) and the column-name conventions
//! ([`split_unit`], [`side_of`]).
//!
//! Units: values are stored as written; [`Recording::si`] converts them to SI (s, rad, rad/s,
//! m, N, N·m/kg) once the analysis knows what a channel measures. No equation of the seed papers
//! is implemented here.

use std::fmt;

use serde::Serialize;

use super::GaitError;
use crate::units::{self, Dimension};

/// Body side of a limb or an event.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Side {
    /// The right leg (default).
    #[default]
    Right,
    /// The left leg.
    Left,
}

impl Side {
    /// `"right"` / `"left"`.
    pub fn name(self) -> &'static str {
        match self {
            Side::Right => "right",
            Side::Left => "left",
        }
    }

    /// The other side.
    pub fn other(self) -> Side {
        match self {
            Side::Right => Side::Left,
            Side::Left => Side::Right,
        }
    }
}

impl fmt::Display for Side {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Side {
    type Err = GaitError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "right" | "r" => Ok(Side::Right),
            "left" | "l" => Ok(Side::Left),
            _ => Err(GaitError::option(
                "side",
                format!("'{s}' is not a side; use right or left"),
            )),
        }
    }
}

/// A sagittal-plane joint.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Joint {
    /// Hip flexion (+) / extension.
    Hip,
    /// Knee flexion (+), 0 = straight.
    Knee,
    /// Ankle dorsiflexion (+) / plantarflexion.
    Ankle,
}

impl Joint {
    /// All joints in proximal-to-distal order.
    pub const ALL: [Joint; 3] = [Joint::Hip, Joint::Knee, Joint::Ankle];

    /// `"hip"`, `"knee"`, `"ankle"`.
    pub fn name(self) -> &'static str {
        match self {
            Joint::Hip => "hip",
            Joint::Knee => "knee",
            Joint::Ankle => "ankle",
        }
    }
}

/// Kind of a gait event.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum EventKind {
    /// Initial contact of the foot (start of stance, start of a stride).
    HeelStrike,
    /// Last contact of the foot (start of swing).
    ToeOff,
}

/// A gait event stored in a file (C3D `EVENT` group) or given by the user.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Event {
    /// The side it belongs to, if the file says.
    pub side: Option<Side>,
    /// Heel strike or toe-off.
    pub kind: EventKind,
    /// Time on the recording's time axis (s).
    pub time_s: f64,
}

/// One named channel of a recording: its values as read and the unit it was declared in.
///
/// Values are stored as written in the file; [`Recording::si`] converts them to SI once the
/// analysis knows what kind of quantity the channel is. `NaN` marks a missing sample.
#[derive(Debug, Clone, PartialEq)]
pub struct Channel {
    /// Name without its unit suffix (`knee_flexion` for `knee_flexion_deg`).
    pub name: String,
    /// The column's full name as written in the file (`knee_flexion_deg`, `RSHO.PosX`).
    pub label: String,
    /// The unit declared by the file (suffix, bracket or C3D `UNITS`), if any.
    pub unit: Option<String>,
    /// Samples, one per time stamp.
    pub values: Vec<f64>,
}

/// A uniformly sampled gait recording: time stamps, named channels with units, stored events.
///
/// Invariants (checked by [`Recording::new`]): at least 2 samples, time strictly increasing and
/// uniform within 5 % of the mean interval (so text files that round time stamps to 4 decimals
/// pass), every channel as long as the time axis. [`Recording::rate_hz`] is
/// `(n − 1) / (t_last − t_first)`. Marker coordinates are channels too; the axis convention
/// (X forward, Y up for text files) is stated by [`crate::gait::angles::MarkerSpec`].
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    /// Where it came from (file name).
    pub source: String,
    /// Name of the time column (or `"frame time"` for C3D).
    pub time_column: String,
    /// Time stamps (s).
    pub time_s: Vec<f64>,
    /// Sample rate (Hz).
    pub rate_hz: f64,
    /// Channels in file order.
    pub channels: Vec<Channel>,
    /// Events stored in the file (C3D), in time order.
    pub events: Vec<Event>,
    /// Lab axis (0 = x, 1 = y, 2 = z) that is vertical unless a marker spec says otherwise:
    /// 1 for text files (X forward, Y up), 2 for C3D files (Z up).
    pub vertical_axis: usize,
}

impl Recording {
    /// Builds and validates a recording.
    ///
    /// # Errors
    /// [`GaitError::Time`] for fewer than 2 samples, non-finite, non-increasing or non-uniform
    /// time stamps; [`GaitError::Parse`] if a channel's length differs from the time axis.
    pub fn new(
        source: impl Into<String>,
        time_column: impl Into<String>,
        time_s: Vec<f64>,
        channels: Vec<Channel>,
        mut events: Vec<Event>,
    ) -> Result<Self, GaitError> {
        let source = source.into();
        let time_column = time_column.into();
        let terr = |reason: String| GaitError::Time {
            source_name: source.clone(),
            column: time_column.clone(),
            reason,
        };
        let n = time_s.len();
        if n < 2 {
            return Err(terr(format!("{n} sample(s); at least 2 are needed")));
        }
        if let Some(k) = time_s.iter().position(|t| !t.is_finite()) {
            return Err(terr(format!("sample {} is not a finite time", k + 1)));
        }
        for k in 1..n {
            if time_s[k] <= time_s[k - 1] {
                return Err(terr(format!(
                    "not strictly increasing at sample {} ({} s after {} s)",
                    k + 1,
                    time_s[k],
                    time_s[k - 1]
                )));
            }
        }
        let span = time_s[n - 1] - time_s[0];
        let dt = span / (n - 1) as f64;
        for k in 1..n {
            let d = time_s[k] - time_s[k - 1];
            if (d - dt).abs() > 0.05 * dt {
                return Err(terr(format!(
                    "not uniformly sampled: interval {d} s at sample {} differs from the mean {dt} s by more than 5 % (missing rows?)",
                    k + 1
                )));
            }
        }
        let rate_hz = 1.0 / dt;
        if !rate_hz.is_finite() {
            return Err(terr("time stamps too close together".into()));
        }
        for c in &channels {
            if c.values.len() != n {
                return Err(GaitError::Parse {
                    source_name: source.clone(),
                    location: format!("channel '{}'", c.label),
                    reason: format!("{} samples, the time axis has {n}", c.values.len()),
                });
            }
        }
        events.retain(|e| e.time_s.is_finite());
        events.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
        Ok(Self {
            source,
            time_column,
            time_s,
            rate_hz,
            channels,
            events,
            vertical_axis: 1,
        })
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    /// `true` if there are no samples (never, for a validated recording).
    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }

    /// The channel whose label or unit-less name equals `name` (exactly, then ignoring ASCII
    /// case).
    pub fn channel(&self, name: &str) -> Option<&Channel> {
        self.channels
            .iter()
            .find(|c| c.label == name || c.name == name)
            .or_else(|| {
                self.channels.iter().find(|c| {
                    c.label.eq_ignore_ascii_case(name) || c.name.eq_ignore_ascii_case(name)
                })
            })
    }

    /// The channel called `name`, or [`GaitError::MissingColumn`] listing the file's columns.
    ///
    /// # Errors
    /// [`GaitError::MissingColumn`].
    pub fn require(&self, name: &str, wanted: &str) -> Result<&Channel, GaitError> {
        self.channel(name).ok_or_else(|| self.missing(name, wanted))
    }

    pub(crate) fn missing(&self, name: &str, wanted: &str) -> GaitError {
        GaitError::MissingColumn {
            source_name: self.source.clone(),
            column: name.to_string(),
            wanted: wanted.to_string(),
            available: self.column_list(),
        }
    }

    /// This recording with the channels of `other` added, which must be on the same time base
    /// (as many samples, each time stamp within 1 % of a sample interval): an OpenSim
    /// inverse-dynamics `.sto` beside its inverse-kinematics `.mot`. `field` names the option
    /// that gave `other` (`moment_file`), for the error.
    ///
    /// # Errors
    /// [`GaitError::Option`] (`field`) for another time base or a channel name both have.
    pub fn with_channels_of(mut self, other: Recording, field: &str) -> Result<Self, GaitError> {
        let n = self.len();
        let tol = 0.01 / self.rate_hz;
        let span = |r: &Recording| {
            format!(
                "{} samples from {} s to {} s",
                r.len(),
                r.time_s[0],
                r.time_s[r.len() - 1]
            )
        };
        let same = other.len() == n
            && self
                .time_s
                .iter()
                .zip(&other.time_s)
                .all(|(a, b)| (a - b).abs() <= tol);
        if !same {
            return Err(GaitError::option(
                field,
                format!(
                    "{}: not on the time base of {} ({}; it has {}); export both from the same trial",
                    other.source,
                    self.source,
                    span(&self),
                    span(&other)
                ),
            ));
        }
        for c in other.channels {
            if self.channels.iter().any(|d| d.name == c.name) {
                return Err(GaitError::option(
                    field,
                    format!(
                        "{}: column '{}' is in {} too",
                        other.source, c.label, self.source
                    ),
                ));
            }
            self.channels.push(c);
        }
        Ok(self)
    }

    /// The channel labels, comma-separated (for messages).
    pub fn column_list(&self) -> String {
        let mut s: Vec<&str> = self.channels.iter().map(|c| c.label.as_str()).collect();
        if s.len() > 40 {
            let more = s.len() - 40;
            s.truncate(40);
            return format!("{}, … ({more} more)", s.join(", "));
        }
        s.join(", ")
    }

    /// The values of `channel` in SI units of `kind`, using `declared` (a unit given in the
    /// options, `columns` or `markers`) or else the file's unit; with neither, the numbers are taken as SI, as
    /// everywhere in limbkit, after a plausibility check for angles (a unit-less angle column
    /// whose values exceed 2π is almost certainly in degrees and is refused).
    ///
    /// # Errors
    /// [`GaitError::Unit`] for an unknown unit, a unit of another kind, a declared unit that
    /// contradicts the file's, or implausible unit-less angles; [`GaitError::AllNaN`] if no
    /// value is finite.
    pub fn si(
        &self,
        channel: &Channel,
        kind: SignalKind,
        declared: Option<&str>,
    ) -> Result<Vec<f64>, GaitError> {
        let uerr = |reason: String| GaitError::Unit {
            source_name: self.source.clone(),
            column: channel.label.clone(),
            reason,
        };
        let unit = match (declared, channel.unit.as_deref()) {
            (Some(d), Some(f)) => {
                let fd = kind.factor(d).map_err(&uerr)?;
                let ff = kind.factor(f).map_err(|e| {
                    uerr(format!("the file declares '{f}', but {d} was given: {e}"))
                })?;
                if (fd - ff).abs() > 1e-12 * ff.abs() {
                    return Err(uerr(format!(
                        "the file declares the unit '{f}', but '{d}' was given in the options"
                    )));
                }
                Some(d)
            }
            (Some(d), None) => Some(d),
            (None, Some(f)) => Some(f),
            (None, None) => None,
        };
        let factor = match unit {
            Some(u) => kind.factor(u).map_err(&uerr)?,
            None => 1.0,
        };
        if !channel.values.iter().any(|v| v.is_finite()) {
            return Err(GaitError::AllNaN {
                source_name: self.source.clone(),
                column: channel.label.clone(),
            });
        }
        if unit.is_none() && kind == SignalKind::Angle {
            let max = channel
                .values
                .iter()
                .filter(|v| v.is_finite())
                .fold(0.0_f64, |m, v| m.max(v.abs()));
            if max > 2.0 * std::f64::consts::PI {
                return Err(uerr(format!(
                    "no unit is declared, so the values are read as rad, but they reach {max}; if they are degrees, declare the unit (e.g. `columns` knee={}:deg)",
                    channel.label
                )));
            }
        }
        Ok(channel.values.iter().map(|v| v * factor).collect())
    }
}

/// One walking trial: the recording its strides are cut from (angles, and moments on the same
/// time base) and, optionally, a force-plate recording on its own time base (an OpenSim
/// `_forces.sto` at the plates' rate), where a `force:` heel-strike column is looked up.
#[derive(Debug, Clone, PartialEq)]
pub struct Trial {
    /// Angles (and moments), one time base.
    pub recording: Recording,
    /// Force plates, if given (their own time base, the same clock).
    pub forces: Option<Recording>,
}

/// What a channel measures, for unit conversion to SI.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SignalKind {
    /// Time (s).
    Time,
    /// Joint or segment angle (rad).
    Angle,
    /// Joint angular speed (rad/s).
    AngularSpeed,
    /// Marker coordinate (m).
    Length,
    /// Force (N).
    Force,
    /// Joint moment per kilogram of body mass (N·m/kg).
    MomentPerMass,
}

impl SignalKind {
    /// Human name for messages.
    pub fn name(self) -> &'static str {
        match self {
            SignalKind::Time => "time",
            SignalKind::Angle => "angle",
            SignalKind::AngularSpeed => "angular speed",
            SignalKind::Length => "length",
            SignalKind::Force => "force",
            SignalKind::MomentPerMass => "moment per body mass",
        }
    }

    fn dimension(self) -> Option<Dimension> {
        match self {
            SignalKind::Time => Some(Dimension::Time),
            SignalKind::Angle => Some(Dimension::Angle),
            SignalKind::AngularSpeed => Some(Dimension::AngularSpeed),
            SignalKind::Length => Some(Dimension::Length),
            SignalKind::Force => Some(Dimension::Force),
            SignalKind::MomentPerMass => None,
        }
    }

    /// The factor converting a value in `unit` to SI.
    ///
    /// # Errors
    /// A message naming the unit, what it measures (if limbkit knows it) and what is expected.
    pub fn factor(self, unit: &str) -> Result<f64, String> {
        match self.dimension() {
            Some(d) => {
                if let Some(f) = d.factor_of(unit) {
                    return Ok(f);
                }
                match units::dimension_of(unit) {
                    Some((found, _)) => Err(format!(
                        "unit '{unit}' is a {found}, but a {} is expected ({})",
                        self.name(),
                        d.accepted()
                    )),
                    None if per_kg(unit).is_some() => Err(format!(
                        "unit '{unit}' is a moment per body mass, but a {} is expected ({})",
                        self.name(),
                        d.accepted()
                    )),
                    None => Err(format!(
                        "unknown unit '{unit}'; a {} is expected ({})",
                        self.name(),
                        d.accepted()
                    )),
                }
            }
            None => {
                if let Some(f) = per_kg(unit) {
                    return Ok(f);
                }
                match units::dimension_of(unit) {
                    Some((Dimension::Torque, _)) => Err(format!(
                        "unit '{unit}' is a moment, not a moment per body mass; divide by the body mass and write N m/kg"
                    )),
                    Some((found, _)) => Err(format!(
                        "unit '{unit}' is a {found}, but a moment per body mass (N m/kg) is expected"
                    )),
                    None => Err(format!(
                        "unknown unit '{unit}'; a moment per body mass (N m/kg) is expected"
                    )),
                }
            }
        }
    }
}

/// Factor to N·m/kg of a `<torque unit>/kg` spelling.
fn per_kg(unit: &str) -> Option<f64> {
    let u: String = unit.chars().filter(|c| !c.is_whitespace()).collect();
    let base = u.strip_suffix("/kg")?;
    Dimension::Torque.factor_of(base)
}

/// Splits a column label into its name and the unit written in it, if any.
///
/// Recognised forms: `knee [deg]`, `knee (deg)`, and an underscore suffix that is a unit
/// spelling limbkit knows: `knee_flexion_deg`, `left_hip_x_mm`, `fp_vertical_force_N`,
/// `time_s`, `knee_speed_deg_s` (deg/s), `knee_moment_n_m_per_kg` (N·m/kg), `knee_moment_N_m`.
/// A label without one (`RSHO.PosX`) has no unit.
pub fn split_unit(label: &str) -> (String, Option<String>) {
    let l = label.trim();
    for (open, close) in [('[', ']'), ('(', ')')] {
        let Some(stripped) = l.strip_suffix(close) else {
            continue;
        };
        let Some(k) = stripped.rfind(open) else {
            continue;
        };
        let unit = stripped[k + open.len_utf8()..].trim();
        let name = stripped[..k].trim();
        if !unit.is_empty() && !name.is_empty() {
            return (name.to_string(), Some(unit.to_string()));
        }
    }
    const SUFFIXES: [(&str, &str); 14] = [
        ("_n_m_per_kg", "N m/kg"),
        ("_N_m_per_kg", "N m/kg"),
        ("_Nm_per_kg", "N m/kg"),
        ("_nm_per_kg", "N m/kg"),
        ("_Nm_kg", "N m/kg"),
        ("_deg_per_s", "deg/s"),
        ("_rad_per_s", "rad/s"),
        ("_deg_s", "deg/s"),
        ("_rad_s", "rad/s"),
        ("_N_m", "N m"),
        ("_n_m", "N m"),
        ("_Nm", "N m"),
        ("_mm_s", "mm/s"),
        ("_m_s", "m/s"),
    ];
    for (suffix, unit) in SUFFIXES {
        match l.strip_suffix(suffix) {
            Some(name) if !name.is_empty() => {
                return (name.to_string(), Some(unit.to_string()));
            }
            _ => {}
        }
    }
    if let Some(k) = l.rfind('_') {
        let (name, tail) = (&l[..k], &l[k + 1..]);
        let unit = match tail {
            "n" => Some("N"),
            _ if units::dimension_of(tail).is_some() && tail != "1" => Some(tail),
            _ => None,
        };
        if let (Some(u), false) = (unit, name.is_empty()) {
            return (name.to_string(), Some(u.to_string()));
        }
    }
    (l.to_string(), None)
}

/// The side a channel name refers to, if it says: `right_knee`, `knee_angle_r`, `RKneeAngles`,
/// `R.Knee`, `LHEE`.
pub fn side_of(name: &str) -> Option<Side> {
    let lower = name.to_ascii_lowercase();
    let tokens: Vec<&str> = lower
        .split(|c: char| !c.is_ascii_alphanumeric())
        .filter(|t| !t.is_empty())
        .collect();
    for t in &tokens {
        match *t {
            "right" | "r" | "rt" => return Some(Side::Right),
            "left" | "l" | "lt" => return Some(Side::Left),
            _ => {}
        }
    }
    for t in &tokens {
        if t.starts_with("right") {
            return Some(Side::Right);
        }
        if t.starts_with("left") {
            return Some(Side::Left);
        }
    }
    let b = name.as_bytes();
    if b.len() >= 2 && b[1].is_ascii_uppercase() {
        match b[0] {
            b'R' => return Some(Side::Right),
            b'L' => return Some(Side::Left),
            _ => {}
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_suffixes_are_split_off() {
        let s = |l: &str| split_unit(l);
        assert_eq!(
            s("knee_flexion_deg"),
            ("knee_flexion".into(), Some("deg".into()))
        );
        assert_eq!(s("left_hip_x_mm"), ("left_hip_x".into(), Some("mm".into())));
        assert_eq!(
            s("fp_vertical_force_N"),
            ("fp_vertical_force".into(), Some("N".into()))
        );
        assert_eq!(s("time_s"), ("time".into(), Some("s".into())));
        assert_eq!(s("Knee [deg]"), ("Knee".into(), Some("deg".into())));
        assert_eq!(s("Knee (rad)"), ("Knee".into(), Some("rad".into())));
        assert_eq!(
            s("knee_moment_n_m_per_kg"),
            ("knee_moment".into(), Some("N m/kg".into()))
        );
        assert_eq!(
            s("knee_velocity_deg_s"),
            ("knee_velocity".into(), Some("deg/s".into()))
        );
        assert_eq!(s("RSHO.PosX"), ("RSHO.PosX".into(), None));
        assert_eq!(s("left_hip_x"), ("left_hip_x".into(), None));
        assert_eq!(s("Free_knee_sd"), ("Free_knee_sd".into(), None));
    }

    #[test]
    fn sides_are_read_from_names() {
        assert_eq!(side_of("right_knee_flexion_deg"), Some(Side::Right));
        assert_eq!(side_of("knee_angle_l"), Some(Side::Left));
        assert_eq!(side_of("RKneeAngles"), Some(Side::Right));
        assert_eq!(side_of("LHEE"), Some(Side::Left));
        assert_eq!(side_of("knee_flexion"), None);
        assert_eq!(side_of("Knee"), None);
    }

    #[test]
    fn moment_per_kg_units() {
        assert_eq!(SignalKind::MomentPerMass.factor("N m/kg"), Ok(1.0));
        assert_eq!(SignalKind::MomentPerMass.factor("N·m/kg"), Ok(1.0));
        assert!((SignalKind::MomentPerMass.factor("N mm/kg").unwrap() - 1e-3).abs() < 1e-15);
        let e = SignalKind::MomentPerMass.factor("N m").unwrap_err();
        assert!(e.contains("body mass"), "{e}");
        let e = SignalKind::Angle.factor("N").unwrap_err();
        assert!(e.contains("force") && e.contains("angle"), "{e}");
    }

    #[test]
    fn recording_checks_time_axis() {
        let ch = |n: usize| Channel {
            name: "a".into(),
            label: "a".into(),
            unit: None,
            values: vec![0.0; n],
        };
        assert!(Recording::new("f", "t", vec![0.0, 0.01, 0.02], vec![ch(3)], vec![]).is_ok());
        let e = Recording::new("f", "t", vec![0.0, 0.01, 0.01], vec![], vec![]).unwrap_err();
        assert!(e.to_string().contains("strictly increasing"), "{e}");
        let e = Recording::new("f", "t", vec![0.0, 0.01, 0.03, 0.04], vec![], vec![]).unwrap_err();
        assert!(e.to_string().contains("uniformly"), "{e}");
        let e = Recording::new("f", "t", vec![0.0, 0.01, 0.02], vec![ch(2)], vec![]).unwrap_err();
        assert!(matches!(e, GaitError::Parse { .. }));
        // Rounded time stamps (4 decimals at 150 Hz) are uniform enough.
        let t: Vec<f64> = (0..300)
            .map(|k| (k as f64 / 150.0 * 1e4).round() / 1e4)
            .collect();
        let r = Recording::new("f", "t", t, vec![], vec![]).unwrap();
        assert!((r.rate_hz - 150.0).abs() < 0.01, "{}", r.rate_hz);
    }

    #[test]
    fn unitless_degrees_are_refused_as_radians() {
        let c = Channel {
            name: "knee".into(),
            label: "knee".into(),
            unit: None,
            values: vec![5.0, 60.0],
        };
        let r = Recording::new("f", "t", vec![0.0, 0.01], vec![c.clone()], vec![]).unwrap();
        let e = r.si(&c, SignalKind::Angle, None).unwrap_err();
        assert!(e.to_string().contains("knee=knee:deg"), "{e}");
        let v = r.si(&c, SignalKind::Angle, Some("deg")).unwrap();
        assert!((v[1] - 60f64.to_radians()).abs() < 1e-15);
        let e = r.si(&c, SignalKind::Angle, Some("N")).unwrap_err();
        assert!(e.to_string().contains("force"), "{e}");
    }
}
