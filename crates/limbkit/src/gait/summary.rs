//! The gait pipeline and its results: per-stride figures, mean ± SD curves over the gait cycle
//! (seed 000 Figure 6) and the design targets other modules consume.
//!
//! [`analyze`] runs, on one side of a [`Recording`]:
//! 1. the joint angles, from `--markers` ([`super::angles`]) or from angle columns (given with
//!    `--column joint=NAME[:unit]` or found by name: the side's column containing `knee` and
//!    preferably `flex`), and knee/hip/ankle moments per kg where given;
//! 2. gap filling up to [`StrideBounds::max_gap_s`] and, only if asked, the zero-phase low-pass
//!    ([`super::filter::LowPass`]) on marker coordinates (before the angles) or on angle
//!    columns; moment columns are used as given (inverse-dynamics output is already filtered);
//! 3. angular speed by central differences ([`super::filter::derivative`]);
//! 4. heel strikes and toe-offs ([`super::events`]);
//! 5. strides ([`super::stride`]) with exclusion, then mean ± SD curves over the included strides
//!    (SD: sample standard deviation, n − 1; undefined for one stride) and the summary.
//!
//! The knee moment demand of [`DesignTargets`] is the measured one when the recording has knee
//! moments per kg, otherwise the 0.3–0.7 N·m/kg range that seed 000's introduction gives for
//! walking, with its source named.

use serde::Serialize;
use serde::ser::{SerializeMap, Serializer};

use super::angles::{self, HipReference, MarkerSpec, PlanarMarkers, Role};
use super::events::{self, GaitEvents, HeelStrikeSpec};
use super::filter::{self, Gap, LowPass};
use super::read::NormativeTable;
use super::stride::{self, ExcludedStride, StrideBounds};
use super::{GaitError, Joint, Recording, Side, SignalKind};

/// What a `--column` assigns: a joint angle or a joint moment per kg.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ColumnRole {
    /// Joint angle (flexion/dorsiflexion +).
    Angle(Joint),
    /// Joint moment per body mass (N·m/kg, flexion/dorsiflexion +).
    Moment(Joint),
}

/// `--column joint=NAME[:unit]`: a column for a joint angle (`hip`, `knee`, `ankle`) or moment
/// (`hip_moment`, `knee_moment`, `ankle_moment`), optionally negated (`knee=-knee_angle_r`)
/// and with a unit where the column name carries none.
#[derive(Debug, Clone, PartialEq)]
pub struct ColumnSpec {
    /// What the column is.
    pub role: ColumnRole,
    /// Column label or name.
    pub column: String,
    /// Declared unit, if any.
    pub unit: Option<String>,
    /// Multiply by −1 (for a model whose sign convention is the opposite).
    pub negate: bool,
}

impl std::str::FromStr for ColumnSpec {
    type Err = GaitError;
    fn from_str(s: &str) -> Result<Self, GaitError> {
        let err = |r: String| GaitError::option("--column", r);
        let (key, rest) = s.split_once('=').ok_or_else(|| {
            err(format!(
                "'{s}': write joint=NAME[:unit], e.g. knee=knee_flexion:deg"
            ))
        })?;
        let role = match key.trim() {
            "hip" => ColumnRole::Angle(Joint::Hip),
            "knee" => ColumnRole::Angle(Joint::Knee),
            "ankle" => ColumnRole::Angle(Joint::Ankle),
            "hip_moment" => ColumnRole::Moment(Joint::Hip),
            "knee_moment" => ColumnRole::Moment(Joint::Knee),
            "ankle_moment" => ColumnRole::Moment(Joint::Ankle),
            other => {
                return Err(err(format!(
                    "'{other}' is not hip, knee, ankle, hip_moment, knee_moment or ankle_moment"
                )));
            }
        };
        let rest = rest.trim();
        let (negate, rest) = match rest.strip_prefix('-') {
            Some(r) => (true, r.trim()),
            None => (false, rest),
        };
        let (column, unit) = match rest.rsplit_once(':') {
            Some((c, u)) if !u.trim().is_empty() => (c.trim(), Some(u.trim().to_string())),
            _ => (rest, None),
        };
        if column.is_empty() {
            return Err(err(format!("'{s}': no column name")));
        }
        if let Some(u) = &unit {
            let kind = match role {
                ColumnRole::Angle(_) => SignalKind::Angle,
                ColumnRole::Moment(_) => SignalKind::MomentPerMass,
            };
            kind.factor(u).map_err(|e| err(format!("{key}: {e}")))?;
        }
        Ok(Self {
            role,
            column: column.to_string(),
            unit,
            negate,
        })
    }
}

/// Options of [`analyze`] (the flags of `limbkit gait summarize`).
#[derive(Debug, Clone, PartialEq)]
pub struct AnalysisOptions {
    /// The leg to analyse.
    pub side: Side,
    /// Explicit columns.
    pub columns: Vec<ColumnSpec>,
    /// Markers to compute angles from.
    pub markers: Option<MarkerSpec>,
    /// How to find heel strikes; `None` = events stored in the file, if any.
    pub heel_strike: Option<HeelStrikeSpec>,
    /// Zero-phase low-pass; `None` = no filtering.
    pub lowpass: Option<LowPass>,
    /// Points per normalised stride (≥ 2; default 101).
    pub n_points: usize,
    /// Stride bounds and the longest fillable gap.
    pub bounds: StrideBounds,
    /// Fewest included strides accepted (default 1).
    pub min_strides: usize,
}

impl Default for AnalysisOptions {
    fn default() -> Self {
        Self {
            side: Side::Right,
            columns: Vec::new(),
            markers: None,
            heel_strike: None,
            lowpass: None,
            n_points: stride::DEFAULT_POINTS,
            bounds: StrideBounds::default(),
            min_strides: 1,
        }
    }
}

/// A signal used by the analysis, per sample, in SI.
#[derive(Debug, Clone)]
struct Signal {
    key: String,
    what: String,
    unit_out: &'static str,
    to_out: f64,
    values: Vec<f64>,
}

/// One stride's figures (angles in degrees, times in seconds).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StrideSummary {
    /// Heel strike that starts the stride (s).
    pub t_start_s: f64,
    /// Next heel strike of the same side (s).
    pub t_end_s: f64,
    /// Duration (s).
    pub duration_s: f64,
    /// Toe-off within the stride (s), if known.
    pub toe_off_s: Option<f64>,
    /// Stance as a share of the stride (%), if the toe-off is known.
    pub stance_pct: Option<f64>,
    /// Smallest knee flexion over the stride's samples (deg).
    pub knee_min_deg: f64,
    /// Largest knee flexion (deg).
    pub knee_max_deg: f64,
    /// knee_max − knee_min (deg).
    pub knee_rom_deg: f64,
    /// Largest knee flexion in swing (deg).
    pub peak_swing_knee_flexion_deg: f64,
    /// Its time as a share of the stride (%).
    pub peak_swing_time_pct: f64,
    /// Where swing was taken from: `"toe-off"` or `"second half of stride"`.
    pub swing_from: &'static str,
    /// Most negative (extension) knee moment (N·m/kg), if moments are given.
    pub knee_moment_min_n_m_per_kg: Option<f64>,
    /// Most positive (flexion) knee moment (N·m/kg), if moments are given.
    pub knee_moment_max_n_m_per_kg: Option<f64>,
}

/// Mean ± SD of one signal over the included strides, on the normalised grid.
#[derive(Debug, Clone, PartialEq)]
pub struct MeanCurve {
    /// Output key stem (`knee`, `knee_speed`, `knee_moment`).
    pub key: String,
    /// Output unit suffix (`deg`, `deg_s`, `n_m_per_kg`).
    pub unit: &'static str,
    /// Mean at each grid point, in the output unit.
    pub mean: Vec<f64>,
    /// SD at each grid point (output unit); `None` with fewer than 2 strides.
    pub sd: Vec<Option<f64>>,
}

/// The mean ± SD curves, serialised as `{"pct": […], "knee_mean_deg": […], "knee_sd_deg": […], …}`.
#[derive(Debug, Clone, PartialEq)]
pub struct Curves {
    /// Gait-cycle percentages of the grid.
    pub pct: Vec<f64>,
    /// One entry per signal, in a stable order (knee, hip, ankle; angle, speed, moment).
    pub curves: Vec<MeanCurve>,
}

impl Curves {
    /// The curve with key `key` (`knee`, `knee_speed`, …).
    pub fn get(&self, key: &str) -> Option<&MeanCurve> {
        self.curves.iter().find(|c| c.key == key)
    }
}

impl Serialize for Curves {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(1 + 2 * self.curves.len()))?;
        m.serialize_entry("pct", &self.pct)?;
        for c in &self.curves {
            m.serialize_entry(&format!("{}_mean_{}", c.key, c.unit), &c.mean)?;
            m.serialize_entry(&format!("{}_sd_{}", c.key, c.unit), &c.sd)?;
        }
        m.end()
    }
}

/// Where a knee moment demand comes from.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum MomentSource {
    /// Measured joint moments per kg in the recording.
    Measured {
        /// The recording and column.
        dataset: String,
        /// Strides averaged.
        n_strides: usize,
    },
    /// A published normative range (no moments in the data).
    Normative {
        /// The reference.
        reference: String,
    },
}

/// Knee moment demand per kilogram of body mass (N·m/kg).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MomentDemand {
    /// The design value: measured = mean over strides of the per-stride peak |knee moment|;
    /// normative = the upper end of the range.
    pub peak_n_m_per_kg: f64,
    /// Low end: measured = smallest per-stride peak; normative = the range's low end.
    pub low_n_m_per_kg: f64,
    /// High end: measured = largest per-stride peak; normative = the range's high end.
    pub high_n_m_per_kg: f64,
    /// Where it comes from.
    pub source: MomentSource,
}

impl MomentDemand {
    /// The walking range 0.3–0.7 N·m/kg of seed 000's introduction (citing its reference \[2\]).
    pub fn normative_walking() -> Self {
        Self {
            peak_n_m_per_kg: 0.7,
            low_n_m_per_kg: 0.3,
            high_n_m_per_kg: 0.7,
            source: MomentSource::Normative {
                reference: "0.3–0.7 N·m/kg in walking: Al Kouzbary et al. 2022 (seed 000), Introduction, citing its ref. [2]".into(),
            },
        }
    }
}

/// A curve over one gait cycle, periodic in phase, with its cycle time.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PeriodicCurve {
    /// SI unit of `values` and `sd` (`rad`, `rad/s`).
    pub unit: &'static str,
    /// Gait-cycle percentages, 0 … 100, increasing.
    pub pct: Vec<f64>,
    /// Values (SI) at each percentage.
    pub values: Vec<f64>,
    /// Between-stride (or between-subject) SD (SI), if known.
    pub sd: Option<Vec<f64>>,
    /// Duration of one cycle (s), if known.
    pub cycle_time_s: Option<f64>,
}

impl PeriodicCurve {
    /// Value at gait phase `phase` (0 = heel strike, 1 = next heel strike; taken modulo 1),
    /// by linear interpolation on the 0 … 100 % grid.
    pub fn at_phase(&self, phase: f64) -> f64 {
        let n = self.pct.len().min(self.values.len());
        if n == 0 || !phase.is_finite() {
            return f64::NAN;
        }
        let p = phase.rem_euclid(1.0) * 100.0;
        let k = self.pct.partition_point(|&q| q <= p).clamp(1, n - 1);
        let (a, b) = (self.pct[k - 1], self.pct[k]);
        if b <= a {
            return self.values[k - 1];
        }
        let f = ((p - a) / (b - a)).clamp(0.0, 1.0);
        self.values[k - 1] + f * (self.values[k] - self.values[k - 1])
    }

    /// Value at time `t_s` after a heel strike, for a curve with a cycle time.
    pub fn at_time(&self, t_s: f64) -> Option<f64> {
        self.cycle_time_s.map(|c| self.at_phase(t_s / c))
    }

    /// Smallest and largest value.
    pub fn range(&self) -> (f64, f64) {
        let lo = self.values.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = self
            .values
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max);
        (lo, hi)
    }
}

/// What the knee design needs from gait data, in SI units: consumed by the four-bar synthesis
/// and the knee study (seed 000) and the leg study's gait trajectory (seed 001).
///
/// Conventions: knee flexion positive, 0 = straight (rad); phase 0 = heel strike.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignTargets {
    /// Where the data come from.
    pub source: String,
    /// Strides averaged (0 for a normative table).
    pub n_strides: usize,
    /// Mean knee angle over the cycle (rad), with SD and cycle time.
    pub knee: PeriodicCurve,
    /// Mean knee angular speed (rad/s), if the cycle time is known.
    pub knee_speed: Option<PeriodicCurve>,
    /// Knee moment demand per kg.
    pub knee_moment: MomentDemand,
}

impl DesignTargets {
    /// The knee range of motion as an interval `(min, max)` of the mean curve (rad).
    pub fn knee_rom_interval_rad(&self) -> (f64, f64) {
        self.knee.range()
    }

    /// Width of [`DesignTargets::knee_rom_interval_rad`] (rad).
    pub fn knee_rom_rad(&self) -> f64 {
        let (a, b) = self.knee.range();
        b - a
    }

    /// Mean knee angle curve over 0–100 % (rad) with its SD and cycle time.
    pub fn knee_curve(&self) -> &PeriodicCurve {
        &self.knee
    }

    /// Mean knee angular speed curve (rad/s), if known.
    pub fn knee_speed_curve(&self) -> Option<&PeriodicCurve> {
        self.knee_speed.as_ref()
    }

    /// Knee moment demand per kg (N·m/kg) with its source.
    pub fn knee_moment_demand(&self) -> &MomentDemand {
        &self.knee_moment
    }

    /// Cycle time (s), if known.
    pub fn cycle_time_s(&self) -> Option<f64> {
        self.knee.cycle_time_s
    }

    /// Targets from a normative table's knee curve of `group`; `cycle_time_s` (if given)
    /// scales the phase derivative into an angular speed (periodic central differences).
    ///
    /// # Errors
    /// [`GaitError::Option`] if the table has no knee curve for `group`, or `cycle_time_s` is
    /// not positive and finite.
    pub fn from_normative(
        table: &NormativeTable,
        group: &str,
        cycle_time_s: Option<f64>,
    ) -> Result<Self, GaitError> {
        let c = table.curve(group, Joint::Knee).ok_or_else(|| {
            GaitError::option(
                "--column",
                format!(
                    "{}: no knee curve in group '{group}' (groups: {})",
                    table.source,
                    table.groups().join(", ")
                ),
            )
        })?;
        if let Some(t) = cycle_time_s {
            if !(t.is_finite() && t > 0.0) {
                return Err(GaitError::option(
                    "cycle time",
                    format!("{t} s is not a positive duration"),
                ));
            }
        }
        let knee = PeriodicCurve {
            unit: "rad",
            pct: table.pct.clone(),
            values: c.mean.clone(),
            sd: c.sd.clone(),
            cycle_time_s,
        };
        let knee_speed = cycle_time_s.map(|t| PeriodicCurve {
            unit: "rad/s",
            pct: table.pct.clone(),
            values: periodic_derivative(&table.pct, &c.mean, t),
            sd: None,
            cycle_time_s,
        });
        Ok(Self {
            source: format!(
                "{} ({}{} knee, mean ± SD between subjects)",
                table.source,
                if group.is_empty() { "" } else { group },
                if group.is_empty() { "" } else { " speed," }
            ),
            n_strides: 0,
            knee,
            knee_speed,
            knee_moment: MomentDemand::normative_walking(),
        })
    }
}

/// d/dt of a curve sampled at `pct` (0 … 100, last point = next cycle's first) over a cycle of
/// `cycle_s` seconds: central differences, wrapping around the cycle at the ends.
fn periodic_derivative(pct: &[f64], y: &[f64], cycle_s: f64) -> Vec<f64> {
    let n = pct.len().min(y.len());
    if n < 3 {
        return vec![f64::NAN; n];
    }
    let closed = (pct[n - 1] - pct[0] - 100.0).abs() < 1e-9;
    let t = |k: usize| pct[k] / 100.0 * cycle_s;
    (0..n)
        .map(|k| {
            let (a, ta, b, tb) = if k == 0 {
                if closed {
                    (y[n - 2], t(n - 2) - cycle_s, y[1], t(1))
                } else {
                    (y[0], t(0), y[1], t(1))
                }
            } else if k == n - 1 {
                if closed {
                    (y[n - 2], t(n - 2), y[1], t(1) + cycle_s)
                } else {
                    (y[n - 2], t(n - 2), y[n - 1], t(n - 1))
                }
            } else {
                (y[k - 1], t(k - 1), y[k + 1], t(k + 1))
            };
            (b - a) / (tb - ta)
        })
        .collect()
}

/// The result of [`analyze`]: what `limbkit gait summarize` prints as JSON.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GaitSummary {
    /// The input file.
    pub source: String,
    /// The leg analysed.
    pub side: Side,
    /// Sample rate (Hz).
    pub sample_rate_hz: f64,
    /// Low-pass cutoff (Hz, −3 dB of the zero-phase filter), or `null` if not filtered.
    pub lowpass_hz: Option<f64>,
    /// Longest gap filled by interpolation (s).
    pub max_gap_s: f64,
    /// How heel strikes were found.
    pub heel_strike_method: String,
    /// Where each angle came from (`"knee": "markers RGTRO, RLEK, RLM"`, …), serialised as an
    /// object.
    #[serde(serialize_with = "pairs_as_map")]
    pub channels: Vec<(String, String)>,
    /// What "hip" is measured against, if computed from markers.
    pub hip_reference: Option<HipReference>,
    /// Heel strikes found (s).
    pub heel_strikes_s: Vec<f64>,
    /// Toe-offs found (s).
    pub toe_offs_s: Vec<f64>,
    /// Included strides.
    pub strides: Vec<StrideSummary>,
    /// Strides left out, with the reason.
    pub excluded_strides: Vec<ExcludedStride>,
    /// Number of included strides.
    pub n_strides: usize,
    /// Mean knee RoM over strides (deg).
    pub knee_rom_mean_deg: f64,
    /// SD of the knee RoM (deg); `null` for one stride.
    pub knee_rom_sd_deg: Option<f64>,
    /// Mean peak swing knee flexion (deg).
    pub peak_swing_knee_flexion_mean_deg: f64,
    /// Its SD (deg).
    pub peak_swing_knee_flexion_sd_deg: Option<f64>,
    /// Mean stride duration (s).
    pub stride_duration_mean_s: f64,
    /// Its SD (s).
    pub stride_duration_sd_s: Option<f64>,
    /// Mean stance share (%), if toe-offs are known.
    pub stance_mean_pct: Option<f64>,
    /// Mean ± SD curves.
    pub curves: Curves,
    /// Targets for the design modules (SI).
    pub design_targets: DesignTargets,
    /// Things the user should know (assumptions taken, signals not found).
    pub warnings: Vec<String>,
}

fn pairs_as_map<S: Serializer>(v: &[(String, String)], s: S) -> Result<S::Ok, S::Error> {
    let mut m = s.serialize_map(Some(v.len()))?;
    for (k, x) in v {
        m.serialize_entry(k, x)?;
    }
    m.end()
}

fn mean_sd(v: &[f64]) -> (f64, Option<f64>) {
    let n = v.len();
    if n == 0 {
        return (f64::NAN, None);
    }
    let m = v.iter().sum::<f64>() / n as f64;
    if n < 2 {
        return (m, None);
    }
    let var = v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (n - 1) as f64;
    (m, Some(var.sqrt()))
}

/// Picks the column for a joint angle or moment by name when none was given.
fn auto_column(
    rec: &Recording,
    side: Side,
    joint: Joint,
    moment: bool,
) -> Result<Option<&super::Channel>, GaitError> {
    let j = joint.name();
    let excluded = [
        "sd", "std", "vel", "speed", "power", "force", "_x", "_y", "_z", "pos",
    ];
    let mut cands: Vec<(&super::Channel, u8)> = Vec::new();
    for c in &rec.channels {
        let l = c.name.to_ascii_lowercase();
        if !l.contains(j) {
            continue;
        }
        let is_moment = l.contains("moment") || l.contains("torque");
        if is_moment != moment {
            continue;
        }
        if excluded.iter().any(|e| l.contains(e)) {
            continue;
        }
        if let Some(s) = super::side_of(&c.name) {
            if s != side {
                continue;
            }
        }
        let kind = if moment {
            SignalKind::MomentPerMass
        } else {
            SignalKind::Angle
        };
        if let Some(u) = &c.unit {
            if kind.factor(u).is_err() {
                continue;
            }
        } else if moment {
            continue;
        }
        let prio = if moment || l.contains("flex") || l.contains("dorsi") {
            0
        } else {
            1
        };
        cands.push((c, prio));
    }
    let best = cands.iter().map(|c| c.1).min();
    let top: Vec<&super::Channel> = cands
        .iter()
        .filter(|c| Some(c.1) == best)
        .map(|c| c.0)
        .collect();
    match top.len() {
        0 => Ok(None),
        1 => Ok(Some(top[0])),
        _ => Err(GaitError::AmbiguousColumn {
            source_name: rec.source.clone(),
            wanted: format!("{side} {j} {}", if moment { "moment" } else { "angle" }),
            candidates: top
                .iter()
                .map(|c| c.label.as_str())
                .collect::<Vec<_>>()
                .join(", "),
            hint: format!(
                "--column {j}{}=NAME[:unit]",
                if moment { "_moment" } else { "" }
            ),
        }),
    }
}

/// Unfilled gaps of a signal, as time intervals, for exclusion messages.
fn gap_times(rec: &Recording, gaps: &[Gap]) -> Vec<(f64, f64)> {
    gaps.iter()
        .map(|g| {
            let a = rec.time_s[g.start];
            let b = rec.time_s[(g.start + g.len).min(rec.len()) - 1];
            (a, b)
        })
        .collect()
}

/// Per-sample joint signals of one side, after gap filling and the optional low-pass (SI:
/// rad, N·m/kg): steps 1–2 of [`analyze`], exposed for checks against other tools.
#[derive(Debug, Clone, PartialEq)]
pub struct JointSeries {
    /// Time stamps (s).
    pub time_s: Vec<f64>,
    /// Hip, knee, ankle angles (rad), where available.
    pub angles: [Option<Vec<f64>>; 3],
    /// Hip, knee, ankle moments (N·m/kg), where available.
    pub moments: [Option<Vec<f64>>; 3],
    /// Where each came from.
    pub channels: Vec<(String, String)>,
    /// What the hip angle is measured against, when computed from markers.
    pub hip_reference: Option<HipReference>,
    tracks: Option<PlanarMarkers>,
    long_gaps: Vec<(String, Vec<(f64, f64)>)>,
    warnings: Vec<String>,
}

/// Steps 1–2 of [`analyze`]: joint angles (and moments) per sample, gap-filled and, if asked,
/// low-pass filtered.
///
/// # Errors
/// As [`analyze`].
pub fn joint_series(rec: &Recording, opts: &AnalysisOptions) -> Result<JointSeries, GaitError> {
    let side = opts.side;
    let max_gap = opts.bounds.max_gap_s;
    if !(max_gap.is_finite() && max_gap >= 0.0) {
        return Err(GaitError::option(
            "max gap",
            format!("{max_gap} s is not a duration"),
        ));
    }
    let max_gap_n = (max_gap * rec.rate_hz + 1e-9).floor() as usize;
    let mut warnings = Vec::new();
    let mut channels_used: Vec<(String, String)> = Vec::new();
    let mut long_gaps: Vec<(String, Vec<(f64, f64)>)> = Vec::new();

    // 1–2. Markers → filtered tracks → angles.
    let mut tracks: Option<PlanarMarkers> = None;
    let mut marker_angles = None;
    if let Some(spec) = &opts.markers {
        let mut m = spec.resolve(rec, side, rec.vertical_axis)?;
        for t in m.tracks.iter_mut().flatten() {
            for v in [&mut t.x, &mut t.y] {
                let gaps = filter::fill_gaps(v, max_gap_n);
                if let Some(lp) = &opts.lowpass {
                    lp.apply(v, rec.rate_hz)?;
                }
                if !gaps.is_empty() {
                    long_gaps.push((format!("marker {}", t.marker), gap_times(rec, &gaps)));
                }
            }
        }
        let a = angles::joint_angles(&m)?;
        let names = |roles: &[Role]| {
            roles
                .iter()
                .filter_map(|r| m.get(*r).map(|t| t.marker.clone()))
                .collect::<Vec<_>>()
                .join(", ")
        };
        channels_used.push((
            "knee".into(),
            format!("markers {}", names(&[Role::Hip, Role::Knee, Role::Ankle])),
        ));
        if a.hip.is_some() {
            channels_used.push((
                "hip".into(),
                format!(
                    "markers {}",
                    names(&[Role::Shoulder, Role::Hip, Role::Knee])
                ),
            ));
            if a.hip_reference == HipReference::Vertical {
                warnings.push("no shoulder marker: \"hip\" is the thigh angle from the vertical, not a pelvis-based hip angle".into());
            }
        }
        if a.ankle.is_some() {
            channels_used.push((
                "ankle".into(),
                format!(
                    "markers {}",
                    names(&[Role::Knee, Role::Ankle, Role::Heel, Role::Toe])
                ),
            ));
        }
        marker_angles = Some(a);
        tracks = Some(m);
    }

    // Angle and moment columns (explicit or by name).
    let mut angle_sig: [Option<Vec<f64>>; 3] = [None, None, None];
    let mut moment_sig: [Option<Vec<f64>>; 3] = [None, None, None];
    if let Some(a) = &marker_angles {
        angle_sig[0] = a.hip.clone();
        angle_sig[1] = Some(a.knee.clone());
        angle_sig[2] = a.ankle.clone();
    }
    for (ji, joint) in Joint::ALL.into_iter().enumerate() {
        for moment in [false, true] {
            let explicit = opts.columns.iter().find(|c| {
                c.role
                    == if moment {
                        ColumnRole::Moment(joint)
                    } else {
                        ColumnRole::Angle(joint)
                    }
            });
            let slot = if moment {
                &mut moment_sig[ji]
            } else {
                &mut angle_sig[ji]
            };
            let kind = if moment {
                SignalKind::MomentPerMass
            } else {
                SignalKind::Angle
            };
            let (ch, unit, negate) = match explicit {
                Some(c) => (
                    rec.require(
                        &c.column,
                        &format!(
                            "{} {}",
                            joint.name(),
                            if moment { "moment" } else { "angle" }
                        ),
                    )?,
                    c.unit.as_deref(),
                    c.negate,
                ),
                None if slot.is_some() => continue,
                None => match auto_column(rec, side, joint, moment)? {
                    Some(c) => (c, None, false),
                    None => continue,
                },
            };
            let mut v = rec.si(ch, kind, unit)?;
            if negate {
                v.iter_mut().for_each(|x| *x = -*x);
            }
            let gaps = filter::fill_gaps(&mut v, max_gap_n);
            // Moments come from an inverse-dynamics tool that has filtered its inputs already.
            if let (Some(lp), false) = (&opts.lowpass, moment) {
                lp.apply(&mut v, rec.rate_hz)?;
            }
            let key = if moment {
                format!("{}_moment", joint.name())
            } else {
                joint.name().to_string()
            };
            if !gaps.is_empty() {
                long_gaps.push((format!("column {}", ch.label), gap_times(rec, &gaps)));
            }
            channels_used.retain(|(k, _)| *k != key);
            channels_used.push((
                key,
                format!("column {}{}", if negate { "−" } else { "" }, ch.label),
            ));
            *slot = Some(v);
        }
    }
    Ok(JointSeries {
        time_s: rec.time_s.clone(),
        angles: angle_sig,
        moments: moment_sig,
        channels: channels_used,
        hip_reference: marker_angles.as_ref().map(|a| a.hip_reference),
        tracks,
        long_gaps,
        warnings,
    })
}

/// Runs the gait pipeline (see the module doc) on one side of `rec`.
///
/// # Errors
/// [`GaitError`] for missing, ambiguous or badly-united columns, a malformed option, no way to
/// find heel strikes, or fewer than `min_strides` strides passing every check.
pub fn analyze(rec: &Recording, opts: &AnalysisOptions) -> Result<GaitSummary, GaitError> {
    if opts.n_points < 2 {
        return Err(GaitError::option(
            "points",
            "a normalised stride needs at least 2 points",
        ));
    }
    let side = opts.side;
    let dt = 1.0 / rec.rate_hz;
    let max_gap = opts.bounds.max_gap_s;
    let JointSeries {
        angles: angle_sig,
        moments: moment_sig,
        channels: channels_used,
        hip_reference,
        tracks,
        long_gaps,
        mut warnings,
        ..
    } = joint_series(rec, opts)?;
    let Some(knee) = angle_sig[1].clone() else {
        return Err(GaitError::MissingColumn {
            source_name: rec.source.clone(),
            column: format!("{side} knee angle"),
            wanted: "the knee flexion angle: name it with --column knee=NAME[:unit] or give --markers SPEC".into(),
            available: rec.column_list(),
        });
    };

    // 3. Signals with derivatives.
    let mut signals: Vec<Signal> = Vec::new();
    let deg = 180.0 / std::f64::consts::PI;
    for (ji, joint) in [Joint::Knee, Joint::Hip, Joint::Ankle]
        .into_iter()
        .enumerate()
    {
        let idx = match joint {
            Joint::Hip => 0,
            Joint::Knee => 1,
            Joint::Ankle => 2,
        };
        let _ = ji;
        if let Some(a) = &angle_sig[idx] {
            signals.push(Signal {
                key: joint.name().into(),
                what: format!("{} angle", joint.name()),
                unit_out: "deg",
                to_out: deg,
                values: a.clone(),
            });
            signals.push(Signal {
                key: format!("{}_speed", joint.name()),
                what: format!("{} angular speed", joint.name()),
                unit_out: "deg_s",
                to_out: deg,
                values: filter::derivative(a, dt),
            });
        }
        if let Some(m) = &moment_sig[idx] {
            signals.push(Signal {
                key: format!("{}_moment", joint.name()),
                what: format!("{} moment", joint.name()),
                unit_out: "n_m_per_kg",
                to_out: 1.0,
                values: m.clone(),
            });
        }
    }

    // 4. Events.
    let method = match &opts.heel_strike {
        Some(m) => m.clone(),
        None if !events::stored_events(&rec.events, side)
            .heel_strikes
            .is_empty() =>
        {
            HeelStrikeSpec::Stored
        }
        None => {
            return Err(GaitError::option(
                "--heel-strike",
                format!(
                    "{} stores no {side} heel-strike events; choose a method: force:COLUMN>20N, times:t1,t2,.., or kinematic (with --markers)",
                    rec.source
                ),
            ));
        }
    };
    let ev: GaitEvents = match &method {
        HeelStrikeSpec::Force {
            column,
            threshold_n,
            above,
        } => {
            let ch = rec.require(column, "vertical force for --heel-strike")?;
            let f = rec.si(ch, SignalKind::Force, None)?;
            events::force_events(&rec.time_s, &f, *threshold_n, *above)
        }
        HeelStrikeSpec::Times {
            heel_strikes,
            toe_offs,
        } => GaitEvents {
            heel_strikes: heel_strikes.clone(),
            toe_offs: toe_offs.clone(),
        },
        HeelStrikeSpec::Stored => events::stored_events(&rec.events, side),
        HeelStrikeSpec::Kinematic => {
            let spec = opts.markers.as_ref().ok_or_else(|| {
                GaitError::option(
                    "--heel-strike",
                    "kinematic detection needs --markers with heel, toe and hip (or pelvis) markers",
                )
            })?;
            let m = tracks
                .as_ref()
                .expect("tracks exist when markers are given");
            let (heel, toe) = match (m.get(Role::Heel), m.get(Role::Toe)) {
                (Some(h), Some(t)) => (h, t),
                _ => {
                    return Err(GaitError::option(
                        "--heel-strike",
                        "kinematic detection needs heel and toe markers in --markers",
                    ));
                }
            };
            let pelvis_x: Vec<f64> = match m.get(Role::Pelvis) {
                Some(p) => p.x.clone(),
                None => {
                    // Mean of both hip markers when the other side's is in the file.
                    let hip = m
                        .get(Role::Hip)
                        .expect("joint_angles checked the hip marker");
                    let other = spec
                        .resolve(rec, side.other(), rec.vertical_axis)
                        .ok()
                        .and_then(|o| o.get(Role::Hip).cloned());
                    match other {
                        Some(o) => hip.x.iter().zip(&o.x).map(|(a, b)| 0.5 * (a + b)).collect(),
                        None => {
                            warnings.push("kinematic events: pelvis = this side's hip marker (no pelvis or other-side hip marker)".into());
                            hip.x.clone()
                        }
                    }
                }
            };
            events::zeni_events(&rec.time_s, &heel.x, &toe.x, &pelvis_x)
        }
    };
    let t_first = rec.time_s[0];
    let t_last = rec.time_s[rec.len() - 1];
    let mut hs: Vec<f64> = ev
        .heel_strikes
        .iter()
        .copied()
        .filter(|t| t.is_finite())
        .collect();
    let outside: Vec<f64> = hs
        .iter()
        .copied()
        .filter(|&t| t < t_first - 1e-9 || t > t_last + 1e-9)
        .collect();
    if !outside.is_empty() {
        warnings.push(format!(
            "heel strikes outside the recording ({t_first}–{t_last} s) ignored: {outside:?}"
        ));
        hs.retain(|&t| t >= t_first - 1e-9 && t <= t_last + 1e-9);
    }
    let to = ev.toe_offs.clone();

    // 5. Strides.
    let n = opts.n_points;
    let pct: Vec<f64> = (0..n).map(|i| 100.0 * i as f64 / (n - 1) as f64).collect();
    let b = &opts.bounds;
    let mut strides = Vec::new();
    let mut excluded = Vec::new();
    let mut normalized: Vec<Vec<Vec<f64>>> = vec![Vec::new(); signals.len()];
    let knee_moment_idx = signals.iter().position(|s| s.key == "knee_moment");
    for w in hs.windows(2) {
        let (t0, t1) = (w[0], w[1]);
        let dur = t1 - t0;
        let exclude = |reason: String| ExcludedStride {
            t_start_s: t0,
            t_end_s: t1,
            duration_s: dur,
            reason,
        };
        if dur < b.min_duration_s || dur > b.max_duration_s {
            excluded.push(exclude(format!(
                "duration {dur:.3} s outside {}–{} s",
                b.min_duration_s, b.max_duration_s
            )));
            continue;
        }
        let r = stride::sample_range(&rec.time_s, t0, t1);
        if r.len() < 2 {
            excluded.push(exclude("fewer than 2 samples".into()));
            continue;
        }
        if let Some((what, gaps)) = long_gaps.iter().find_map(|(what, gaps)| {
            let g: Vec<&(f64, f64)> = gaps
                .iter()
                .filter(|(a, bb)| *a <= t1 && *bb >= t0)
                .collect();
            (!g.is_empty()).then(|| (what.clone(), g))
        }) {
            let (a, bb) = gaps[0];
            excluded.push(exclude(format!(
                "gap in {what} at {a:.3}–{bb:.3} s longer than {max_gap} s (not filled)"
            )));
            continue;
        }
        if let Some(s) = signals.iter().find(|s| {
            rec.time_s[r.clone()]
                .iter()
                .zip(&s.values[r.clone()])
                .any(|(_, v)| !v.is_finite())
        }) {
            excluded.push(exclude(format!("{} missing within the stride", s.what)));
            continue;
        }
        let ks = &knee[r.clone()];
        let kmin = ks.iter().copied().fold(f64::INFINITY, f64::min);
        let kmax = ks.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let rom = kmax - kmin;
        if rom < b.min_knee_rom_rad || rom > b.max_knee_rom_rad {
            excluded.push(exclude(format!(
                "knee range of motion {:.1}° outside {:.0}–{:.0}°",
                rom * deg,
                b.min_knee_rom_rad * deg,
                b.max_knee_rom_rad * deg
            )));
            continue;
        }
        let toe_off = to.iter().copied().find(|&t| t > t0 && t < t1);
        let (swing_start, swing_from) = match toe_off {
            Some(t) => (t, "toe-off"),
            None => (t0 + 0.5 * dur, "second half of stride"),
        };
        let mut peak = (f64::NEG_INFINITY, t0);
        for k in r.clone() {
            let t = rec.time_s[k];
            if t >= swing_start - 1e-9 && knee[k] > peak.0 {
                peak = (knee[k], t);
            }
        }
        let (mmin, mmax) = match knee_moment_idx {
            Some(i) => {
                let m = &signals[i].values[r.clone()];
                (
                    Some(m.iter().copied().fold(f64::INFINITY, f64::min)),
                    Some(m.iter().copied().fold(f64::NEG_INFINITY, f64::max)),
                )
            }
            None => (None, None),
        };
        for (si, s) in signals.iter().enumerate() {
            normalized[si].push(stride::normalize(&rec.time_s, &s.values, t0, t1, n));
        }
        strides.push(StrideSummary {
            t_start_s: t0,
            t_end_s: t1,
            duration_s: dur,
            toe_off_s: toe_off,
            stance_pct: toe_off.map(|t| (t - t0) / dur * 100.0),
            knee_min_deg: kmin * deg,
            knee_max_deg: kmax * deg,
            knee_rom_deg: rom * deg,
            peak_swing_knee_flexion_deg: peak.0 * deg,
            peak_swing_time_pct: (peak.1 - t0) / dur * 100.0,
            swing_from,
            knee_moment_min_n_m_per_kg: mmin,
            knee_moment_max_n_m_per_kg: mmax,
        });
    }
    if strides.len() < opts.min_strides.max(1) {
        let mut detail = format!(
            "{} {side} heel strike(s) found by {}",
            hs.len(),
            method.describe()
        );
        if !hs.is_empty() {
            let list: Vec<String> = hs.iter().map(|t| format!("{t:.3}")).collect();
            detail.push_str(&format!(" at {} s", list.join(", ")));
        }
        if hs.len() < 2 {
            detail.push_str("; a stride needs two consecutive heel strikes of the same side");
        }
        for e in &excluded {
            detail.push_str(&format!(
                "; stride {:.3}–{:.3} s excluded: {}",
                e.t_start_s, e.t_end_s, e.reason
            ));
        }
        return Err(GaitError::TooFewStrides {
            found: strides.len(),
            needed: opts.min_strides.max(1),
            detail,
        });
    }

    // Mean ± SD curves.
    let mut curves = Vec::new();
    for (si, s) in signals.iter().enumerate() {
        let rows = &normalized[si];
        let mut mean = Vec::with_capacity(n);
        let mut sd = Vec::with_capacity(n);
        for i in 0..n {
            let col: Vec<f64> = rows.iter().map(|r| r[i] * s.to_out).collect();
            let (m, d) = mean_sd(&col);
            mean.push(m);
            sd.push(d);
        }
        curves.push(MeanCurve {
            key: s.key.clone(),
            unit: s.unit_out,
            mean,
            sd,
        });
    }
    let curves = Curves { pct, curves };

    let (rom_m, rom_sd) = mean_sd(&strides.iter().map(|s| s.knee_rom_deg).collect::<Vec<_>>());
    let (pk_m, pk_sd) = mean_sd(
        &strides
            .iter()
            .map(|s| s.peak_swing_knee_flexion_deg)
            .collect::<Vec<_>>(),
    );
    let (dur_m, dur_sd) = mean_sd(&strides.iter().map(|s| s.duration_s).collect::<Vec<_>>());
    let stances: Vec<f64> = strides.iter().filter_map(|s| s.stance_pct).collect();
    let stance_mean = (stances.len() == strides.len()).then(|| mean_sd(&stances).0);

    // Design targets (SI).
    let kc = curves.get("knee").expect("the knee curve always exists");
    let ks = curves
        .get("knee_speed")
        .expect("the knee speed curve always exists");
    let rad = |v: &[f64]| v.iter().map(|x| x / deg).collect::<Vec<_>>();
    let rad_sd = |v: &[Option<f64>]| {
        v.iter()
            .map(|x| x.map(|y| y / deg))
            .collect::<Option<Vec<f64>>>()
    };
    let knee_moment = match (knee_moment_idx, strides.first()) {
        (Some(_), Some(_)) => {
            let peaks: Vec<f64> = strides
                .iter()
                .map(|s| {
                    s.knee_moment_min_n_m_per_kg
                        .unwrap_or(0.0)
                        .abs()
                        .max(s.knee_moment_max_n_m_per_kg.unwrap_or(0.0).abs())
                })
                .collect();
            let column = channels_used
                .iter()
                .find(|(k, _)| k == "knee_moment")
                .map_or(String::new(), |c| c.1.clone());
            MomentDemand {
                peak_n_m_per_kg: mean_sd(&peaks).0,
                low_n_m_per_kg: peaks.iter().copied().fold(f64::INFINITY, f64::min),
                high_n_m_per_kg: peaks.iter().copied().fold(f64::NEG_INFINITY, f64::max),
                source: MomentSource::Measured {
                    dataset: format!("{}, {column}", rec.source),
                    n_strides: strides.len(),
                },
            }
        }
        _ => MomentDemand::normative_walking(),
    };
    let design_targets = DesignTargets {
        source: format!("{} ({side} leg, {} strides)", rec.source, strides.len()),
        n_strides: strides.len(),
        knee: PeriodicCurve {
            unit: "rad",
            pct: curves.pct.clone(),
            values: rad(&kc.mean),
            sd: rad_sd(&kc.sd),
            cycle_time_s: Some(dur_m),
        },
        knee_speed: Some(PeriodicCurve {
            unit: "rad/s",
            pct: curves.pct.clone(),
            values: rad(&ks.mean),
            sd: rad_sd(&ks.sd),
            cycle_time_s: Some(dur_m),
        }),
        knee_moment,
    };
    if strides.len() < 2 {
        warnings.push("one stride: no SD between strides".into());
    }
    Ok(GaitSummary {
        source: rec.source.clone(),
        side,
        sample_rate_hz: rec.rate_hz,
        lowpass_hz: opts.lowpass.map(|l| l.cutoff_hz),
        max_gap_s: max_gap,
        heel_strike_method: method.describe(),
        channels: channels_used,
        hip_reference,
        heel_strikes_s: hs,
        toe_offs_s: to,
        n_strides: strides.len(),
        strides,
        excluded_strides: excluded,
        knee_rom_mean_deg: rom_m,
        knee_rom_sd_deg: rom_sd,
        peak_swing_knee_flexion_mean_deg: pk_m,
        peak_swing_knee_flexion_sd_deg: pk_sd,
        stride_duration_mean_s: dur_m,
        stride_duration_sd_s: dur_sd,
        stance_mean_pct: stance_mean,
        curves,
        design_targets,
        warnings,
    })
}

impl GaitSummary {
    /// A summary of a normative table's curves of `group` (no strides: the curves are the
    /// published between-subject mean ± SD). `cycle_time_s` scales the knee angular speed
    /// (default [`super::builtin::DEFAULT_CYCLE_TIME_S`], stated in the warnings). Per-stride
    /// figures are `null`.
    ///
    /// # Errors
    /// [`GaitError::Option`] if the group has no knee curve.
    pub fn from_normative(
        table: &NormativeTable,
        group: &str,
        cycle_time_s: Option<f64>,
    ) -> Result<Self, GaitError> {
        let mut warnings = vec![format!(
            "normative table: curves are the published mean ± SD between subjects of group '{group}', not strides of one walker"
        )];
        let cycle = match cycle_time_s {
            Some(c) => c,
            None => {
                warnings.push(format!(
                    "no cycle time given: the knee angular speed assumes a {} s gait cycle (--cycle-time)",
                    super::builtin::DEFAULT_CYCLE_TIME_S
                ));
                super::builtin::DEFAULT_CYCLE_TIME_S
            }
        };
        let targets = DesignTargets::from_normative(table, group, Some(cycle))?;
        let deg = 180.0 / std::f64::consts::PI;
        let mut curves = Vec::new();
        for joint in [Joint::Knee, Joint::Hip, Joint::Ankle] {
            let Some(c) = table.curve(group, joint) else {
                continue;
            };
            let sd: Vec<Option<f64>> = match &c.sd {
                Some(v) => v.iter().map(|x| Some(x * deg)).collect(),
                None => vec![None; c.mean.len()],
            };
            curves.push(MeanCurve {
                key: joint.name().into(),
                unit: "deg",
                mean: c.mean.iter().map(|x| x * deg).collect(),
                sd,
            });
            if joint == Joint::Knee {
                let speed = periodic_derivative(&table.pct, &c.mean, cycle);
                curves.push(MeanCurve {
                    key: "knee_speed".into(),
                    unit: "deg_s",
                    mean: speed.iter().map(|x| x * deg).collect(),
                    sd: vec![None; speed.len()],
                });
            }
        }
        Ok(Self {
            source: table.source.clone(),
            side: Side::Right,
            sample_rate_hz: f64::NAN,
            lowpass_hz: None,
            max_gap_s: 0.0,
            heel_strike_method: "none (normative table)".into(),
            channels: vec![("knee".into(), format!("normative curve {group}_knee"))],
            hip_reference: None,
            heel_strikes_s: Vec::new(),
            toe_offs_s: Vec::new(),
            strides: Vec::new(),
            excluded_strides: Vec::new(),
            n_strides: 0,
            knee_rom_mean_deg: f64::NAN,
            knee_rom_sd_deg: None,
            peak_swing_knee_flexion_mean_deg: f64::NAN,
            peak_swing_knee_flexion_sd_deg: None,
            stride_duration_mean_s: cycle,
            stride_duration_sd_s: None,
            stance_mean_pct: None,
            curves: Curves {
                pct: table.pct.clone(),
                curves,
            },
            design_targets: targets,
            warnings,
        })
    }
}

/// The group of a normative table to summarise: from `--column knee=GROUP_knee`, else the
/// only group, else `Free` (Schwartz 2008's self-selected speed).
///
/// # Errors
/// [`GaitError::Option`] if the table has several groups, none called `Free`, and none is
/// named.
pub fn normative_group(
    table: &NormativeTable,
    columns: &[ColumnSpec],
) -> Result<String, GaitError> {
    if let Some(c) = columns
        .iter()
        .find(|c| c.role == ColumnRole::Angle(Joint::Knee))
    {
        let name = c
            .column
            .trim_end_matches("_mean")
            .trim_end_matches("_mean_deg");
        let group = name
            .strip_suffix("_knee")
            .or_else(|| name.strip_suffix("_Knee"))
            .unwrap_or(if name.eq_ignore_ascii_case("knee") {
                ""
            } else {
                name
            });
        if table.curve(group, Joint::Knee).is_none() {
            return Err(GaitError::option(
                "--column",
                format!(
                    "no knee curve '{}' in {}; groups: {}",
                    c.column,
                    table.source,
                    table.groups().join(", ")
                ),
            ));
        }
        return Ok(group.to_string());
    }
    let groups = table.groups();
    if groups.len() == 1 {
        return Ok(groups[0].to_string());
    }
    if let Some(g) = groups.iter().find(|g| g.eq_ignore_ascii_case("Free")) {
        return Ok(g.to_string());
    }
    Err(GaitError::option(
        "--column",
        format!(
            "{} has groups {}; choose one with --column knee=GROUP_knee",
            table.source,
            groups.join(", ")
        ),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn column_spec_syntax() {
        let c: ColumnSpec = "knee=-knee_angle_r:deg".parse().unwrap();
        assert_eq!(c.role, ColumnRole::Angle(Joint::Knee));
        assert!(c.negate);
        assert_eq!(c.column, "knee_angle_r");
        assert_eq!(c.unit.as_deref(), Some("deg"));
        let c: ColumnSpec = "knee_moment=M:N m/kg".parse().unwrap();
        assert_eq!(c.role, ColumnRole::Moment(Joint::Knee));
        for bad in ["knee", "elbow=x", "knee=", "knee=x:N", "knee_moment=x:N m"] {
            let e = bad.parse::<ColumnSpec>().unwrap_err();
            assert!(e.to_string().starts_with("--column"), "{bad}: {e}");
        }
    }

    #[test]
    fn periodic_curve_interpolates_and_wraps() {
        let c = PeriodicCurve {
            unit: "rad",
            pct: vec![0.0, 50.0, 100.0],
            values: vec![0.0, 1.0, 0.0],
            sd: None,
            cycle_time_s: Some(2.0),
        };
        assert!((c.at_phase(0.25) - 0.5).abs() < 1e-15);
        assert!((c.at_phase(1.25) - 0.5).abs() < 1e-15);
        assert!((c.at_phase(-0.75) - 0.5).abs() < 1e-15);
        assert!((c.at_time(1.0).unwrap() - 1.0).abs() < 1e-15);
        // Triangle wave 0→1→0 over 2 s: slope ±1 per second, 0 at the peak by symmetry.
        let d = periodic_derivative(&c.pct, &c.values, 2.0);
        assert!((d[1]).abs() < 1e-15);
        assert!((d[0]).abs() < 1e-15);
    }

    #[test]
    fn sd_is_the_sample_sd() {
        let (m, s) = mean_sd(&[1.0, 2.0, 3.0, 4.0]);
        assert!((m - 2.5).abs() < 1e-15);
        assert!((s.unwrap() - (5.0f64 / 3.0).sqrt()).abs() < 1e-15);
        assert_eq!(mean_sd(&[1.0]).1, None);
    }
}
