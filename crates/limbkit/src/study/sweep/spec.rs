//! The sweep file: a base study (knee or leg), fixed settings, axes of dotted-path fields, and
//! the sampling (full grid or a seeded Latin hypercube); expanded into case study files.
//!
//! ```toml
//! study = "knee"                  # or "leg"; `base = "my_knee.toml"` to start from a file
//! seed = 1                        # master seed: each case's seed derives from it and the case
//! [set]                           # fixed values for every case (dotted paths)
//! "fourbar.pso.particles" = 8
//! [[axis]]
//! field = "demand.body_mass"
//! values = ["80 kg", "100 kg", "120 kg"]
//! [[axis]]
//! field = "belt.ratio"
//! range = [3, 5]                  # for "lhs" (or with `steps = n` on a grid)
//! [sampling]
//! kind = "grid"                   # or "lhs" with n (and seed, default the master seed)
//! [output]
//! metrics = ["drive.energy.battery_with_regen_j"]   # dotted paths into the study's JSON outcome
//! [pareto]
//! minimize = ["drive.energy.battery_with_regen_j"]
//! maximize = []
//! ```
//!
//! A range end is a number or a quantity string (`"80 kg"`); both ends carry the same unit
//! text, and sampled values are written back with it (`"93.25 kg"`), so the study's own unit
//! parser converts them. Integer ends give integer samples.
//!
//! Latin hypercube (McKay, Beckman & Conover 1979): for n samples, each axis is cut into n
//! equal strata; sample i takes stratum π_a(i) of axis a (π_a an independent seeded random
//! permutation, Fisher–Yates) at a uniform offset within it: u = (π_a(i) + U) / n. A `values`
//! axis maps u to the list index ⌊u · len⌋.

use std::collections::BTreeMap;

use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{Rng, SeedableRng};
use serde::{Deserialize, Serialize};

use crate::config::parse_toml;
use crate::error::InvalidInput;
use crate::study::StudySource;
use crate::study::error::Error;

/// The largest number of cases a sweep may plan.
pub const MAX_CASES: usize = 1_000_000;

/// Which study a sweep runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SweepStudy {
    /// `limbkit knee study`.
    Knee,
    /// `limbkit leg simulate`.
    Leg,
}

impl SweepStudy {
    /// The study's name (`knee`, `leg`).
    pub fn name(self) -> &'static str {
        match self {
            Self::Knee => "knee",
            Self::Leg => "leg",
        }
    }

    /// The embedded default study file.
    pub fn default_text(self) -> &'static str {
        match self {
            Self::Knee => crate::study::knee::DEFAULT_STUDY,
            Self::Leg => crate::study::leg::DEFAULT_STUDY,
        }
    }

    /// Default metrics: dotted paths into the study's JSON outcome.
    pub fn default_metrics(self) -> Vec<String> {
        let m: &[&str] = match self {
            Self::Knee => &[
                "drive.energy.battery_with_regen_j",
                "drive.energy.strides_per_charge",
                "drive.thermal.winding_max_c",
                "drive.verdict.can_walk",
            ],
            Self::Leg => &[
                "total_energy_j",
                "total_avg_power_w",
                "battery_design.with_regeneration.steps",
            ],
        };
        m.iter().map(|s| s.to_string()).collect()
    }

    /// The key paths a case's seed is written to (none: the study is deterministic).
    pub fn seed_fields(self) -> &'static [&'static str] {
        match self {
            Self::Knee => &["fourbar.pso.seed", "fourbar.drive_pso.seed"],
            Self::Leg => &[],
        }
    }
}

/// One axis: a field and its values or range.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxisSpec {
    /// Dotted path into the study file (`demand.body_mass`; array items by index,
    /// `controller.coupled_joint.0.kp`).
    pub field: String,
    /// The values, as the study file would write them.
    #[serde(default)]
    pub values: Vec<toml::Value>,
    /// `[lo, hi]`: sampled by LHS, or `steps` evenly spaced values on a grid.
    pub range: Option<[toml::Value; 2]>,
    /// Grid points of a `range` axis (≥ 2).
    pub steps: Option<usize>,
}

/// Grid or Latin hypercube.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum SamplingKind {
    /// Every combination, last axis fastest.
    #[default]
    Grid,
    /// A seeded Latin hypercube of `n` cases.
    Lhs,
}

/// The `[sampling]` table.
#[derive(Debug, Clone, PartialEq, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct SamplingSpec {
    /// Grid (default) or LHS.
    #[serde(default)]
    pub kind: SamplingKind,
    /// LHS: number of cases.
    pub n: Option<usize>,
    /// LHS: the seed of the permutations and offsets (default: the sweep's `seed`).
    pub seed: Option<u64>,
}

/// The `[output]` table.
#[derive(Debug, Clone, PartialEq, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// Dotted paths into the study's JSON outcome; the study's defaults when empty.
    #[serde(default)]
    pub metrics: Vec<String>,
}

/// The `[pareto]` table: which metrics the front over the cases trades off.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, Default)]
#[serde(deny_unknown_fields)]
pub struct ParetoSpec {
    /// Metrics to minimise.
    #[serde(default)]
    pub minimize: Vec<String>,
    /// Metrics to maximise.
    #[serde(default)]
    pub maximize: Vec<String>,
}

/// A sweep file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// The base study.
    pub study: SweepStudy,
    /// A study file to start from (relative to the sweep file) instead of the default.
    pub base: Option<String>,
    /// Master seed (default 0).
    #[serde(default)]
    pub seed: u64,
    /// Fixed values for every case, by dotted path.
    #[serde(default)]
    pub set: BTreeMap<String, toml::Value>,
    /// The axes.
    #[serde(default)]
    pub axis: Vec<AxisSpec>,
    /// Sampling.
    #[serde(default)]
    pub sampling: SamplingSpec,
    /// Metrics.
    #[serde(default)]
    pub output: OutputSpec,
    /// The front over cases.
    #[serde(default)]
    pub pareto: ParetoSpec,
}

/// Parses a sweep file.
///
/// # Errors
/// [`Error::StudyFile`] for syntax, unknown keys and missing fields.
pub fn load(src: &StudySource) -> Result<SweepSpec, Error> {
    Ok(parse_toml(&src.text, &src.name)?)
}

fn invalid(field: &str, value: impl ToString, reason: &str) -> Error {
    InvalidInput::new(field, value, reason).into()
}

/// Writes `value` at dotted `path` of `doc`, creating missing tables; numeric segments index
/// arrays.
///
/// # Errors
/// [`Error::Invalid`] when a segment crosses a value that is not a table or array, or an index
/// is out of range.
pub fn set_path(doc: &mut toml::Table, path: &str, value: toml::Value) -> Result<(), Error> {
    let segs: Vec<&str> = path.split('.').collect();
    if segs.iter().any(|s| s.is_empty()) {
        return Err(invalid(
            "axis.field",
            path,
            "a dotted path of non-empty keys",
        ));
    }
    let mut cur = doc
        .entry(segs[0].to_string())
        .or_insert_with(|| toml::Value::Table(toml::Table::new()));
    for seg in &segs[1..] {
        cur = match cur {
            toml::Value::Table(t) => t
                .entry(seg.to_string())
                .or_insert_with(|| toml::Value::Table(toml::Table::new())),
            toml::Value::Array(a) => {
                let i: usize = seg
                    .parse()
                    .map_err(|_| invalid("axis.field", path, "an array is indexed by a number"))?;
                let len = a.len();
                a.get_mut(i).ok_or_else(|| {
                    invalid(
                        "axis.field",
                        path,
                        &format!("index {i} beyond the array's {len}"),
                    )
                })?
            }
            _ => {
                return Err(invalid(
                    "axis.field",
                    path,
                    "crosses a value that is not a table",
                ));
            }
        };
    }
    *cur = value;
    Ok(())
}

/// A range end: its number, the unit text after it, and whether it was a TOML integer.
fn range_end(v: &toml::Value, field: &str) -> Result<(f64, String, bool), Error> {
    match v {
        toml::Value::Integer(i) => Ok((*i as f64, String::new(), true)),
        toml::Value::Float(f) if f.is_finite() => Ok((*f, String::new(), false)),
        toml::Value::String(s) => {
            let s = s.trim();
            let cut = s
                .char_indices()
                .map(|(i, _)| i)
                .chain([s.len()])
                .rfind(|&i| s[..i].parse::<f64>().is_ok())
                .ok_or_else(|| {
                    invalid(field, s, "a range end is a number with an optional unit")
                })?;
            let x: f64 = s[..cut].parse().unwrap_or(f64::NAN);
            if !x.is_finite() {
                return Err(invalid(field, s, "a range end must be finite"));
            }
            Ok((x, s[cut..].trim().to_string(), false))
        }
        _ => Err(invalid(
            field,
            v,
            "a range end is a number or a quantity string",
        )),
    }
}

/// An axis resolved to a map from u ∈ [0, 1) to a value.
enum Resolved {
    List(Vec<toml::Value>),
    Range {
        lo: f64,
        hi: f64,
        unit: String,
        integer: bool,
    },
}

impl Resolved {
    fn at(&self, u: f64) -> toml::Value {
        match self {
            Self::List(v) => v[((u * v.len() as f64) as usize).min(v.len() - 1)].clone(),
            Self::Range {
                lo,
                hi,
                unit,
                integer,
            } => {
                let x = lo + u * (hi - lo);
                if *integer {
                    toml::Value::Integer(x.round() as i64)
                } else if unit.is_empty() {
                    toml::Value::Float(x)
                } else {
                    toml::Value::String(format!("{x} {unit}"))
                }
            }
        }
    }
}

fn resolve(a: &AxisSpec, kind: SamplingKind) -> Result<(Resolved, Option<usize>), Error> {
    let field = format!("axis[{}]", a.field);
    match (&a.range, a.values.is_empty()) {
        (None, false) => Ok((Resolved::List(a.values.clone()), Some(a.values.len()))),
        (Some([l, h]), true) => {
            let (lo, ul, il) = range_end(l, &field)?;
            let (hi, uh, ih) = range_end(h, &field)?;
            if ul != uh {
                return Err(invalid(
                    &field,
                    format!("{ul:?} vs {uh:?}"),
                    "both range ends need the same unit",
                ));
            }
            if lo >= hi {
                return Err(invalid(&field, format!("[{lo}, {hi}]"), "needs lo < hi"));
            }
            let steps = match kind {
                SamplingKind::Grid => Some(a.steps.filter(|s| *s >= 2).ok_or_else(|| {
                    invalid(&field, "range", "a grid over a range needs steps >= 2")
                })?),
                SamplingKind::Lhs => None,
            };
            Ok((
                Resolved::Range {
                    lo,
                    hi,
                    unit: ul,
                    integer: il && ih,
                },
                steps,
            ))
        }
        _ => Err(invalid(
            &field,
            "",
            "give either values = [...] or range = [lo, hi]",
        )),
    }
}

/// The cases of a sweep: for each, its axis values in axis order.
///
/// # Errors
/// [`Error::Invalid`] for an axis with neither or both of values/range, a bad range, an LHS
/// without `n`, or more than [`MAX_CASES`] cases.
pub fn samples(spec: &SweepSpec) -> Result<Vec<Vec<toml::Value>>, Error> {
    let kind = spec.sampling.kind;
    let axes: Vec<(Resolved, Option<usize>)> = spec
        .axis
        .iter()
        .map(|a| resolve(a, kind))
        .collect::<Result<_, _>>()?;
    match kind {
        SamplingKind::Grid => {
            let mut total = 1usize;
            for (_, s) in &axes {
                total = total
                    .checked_mul(s.unwrap_or(1))
                    .filter(|t| *t <= MAX_CASES)
                    .ok_or_else(|| {
                        invalid("sampling", "grid", &format!("more than {MAX_CASES} cases"))
                    })?;
            }
            Ok((0..total)
                .map(|mut k| {
                    let mut row = vec![toml::Value::Integer(0); axes.len()];
                    for (a, (r, s)) in axes.iter().enumerate().rev() {
                        let s = s.unwrap_or(1);
                        let i = k % s;
                        k /= s;
                        row[a] = match r {
                            Resolved::List(v) => v[i].clone(),
                            Resolved::Range { .. } => r.at(i as f64 / (s - 1) as f64),
                        };
                    }
                    row
                })
                .collect())
        }
        SamplingKind::Lhs => {
            let n = spec
                .sampling
                .n
                .filter(|n| (1..=MAX_CASES).contains(n))
                .ok_or_else(|| {
                    invalid("sampling.n", "", &format!("LHS needs n in 1..={MAX_CASES}"))
                })?;
            let mut rng = ChaCha8Rng::seed_from_u64(spec.sampling.seed.unwrap_or(spec.seed));
            let mut uniform = || (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
            let mut cols = Vec::with_capacity(axes.len());
            for (r, _) in &axes {
                let mut perm: Vec<usize> = (0..n).collect();
                for i in (1..n).rev() {
                    let j = ((uniform() * (i + 1) as f64) as usize).min(i);
                    perm.swap(i, j);
                }
                cols.push(
                    perm.iter()
                        .map(|&p| r.at((p as f64 + uniform()) / n as f64))
                        .collect::<Vec<_>>(),
                );
            }
            Ok((0..n)
                .map(|i| cols.iter().map(|c| c[i].clone()).collect())
                .collect())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(text: &str) -> SweepSpec {
        load(&StudySource::new("t.toml", text)).unwrap()
    }

    #[test]
    fn grid_is_every_combination_last_axis_fastest() {
        let s = spec(
            "study = \"knee\"\n[[axis]]\nfield = \"a\"\nvalues = [1, 2]\n[[axis]]\nfield = \"b\"\nrange = [\"80 kg\", \"120 kg\"]\nsteps = 3\n",
        );
        let c = samples(&s).unwrap();
        assert_eq!(c.len(), 6);
        assert_eq!(
            c[1],
            vec![
                toml::Value::Integer(1),
                toml::Value::String("100 kg".into())
            ]
        );
        assert_eq!(
            c[5],
            vec![
                toml::Value::Integer(2),
                toml::Value::String("120 kg".into())
            ]
        );
    }

    #[test]
    fn lhs_puts_one_sample_in_every_stratum() {
        let s = spec(
            "study = \"leg\"\n[[axis]]\nfield = \"a\"\nrange = [0.0, 1.0]\n[[axis]]\nfield = \"b\"\nrange = [10, 20]\n[sampling]\nkind = \"lhs\"\nn = 10\nseed = 5\n",
        );
        let c = samples(&s).unwrap();
        let mut strata: Vec<usize> = c
            .iter()
            .map(|r| (r[0].as_float().unwrap() * 10.0) as usize)
            .collect();
        strata.sort();
        assert_eq!(strata, (0..10).collect::<Vec<_>>());
        assert!(
            c.iter()
                .all(|r| (10..=20).contains(&r[1].as_integer().unwrap()))
        );
        assert_eq!(samples(&s).unwrap(), c, "seeded");
    }

    #[test]
    fn dotted_paths_create_tables_and_index_arrays() {
        let mut t: toml::Table = toml::from_str("[x]\nv = [{ k = 1 }, { k = 2 }]\n").unwrap();
        set_path(&mut t, "x.v.1.k", toml::Value::Integer(9)).unwrap();
        set_path(&mut t, "y.z", toml::Value::Integer(3)).unwrap();
        assert_eq!(t["x"]["v"][1]["k"].as_integer(), Some(9));
        assert_eq!(t["y"]["z"].as_integer(), Some(3));
        assert!(set_path(&mut t, "y.z.w", toml::Value::Integer(3)).is_err());
        assert!(set_path(&mut t, "x.v.5.k", toml::Value::Integer(3)).is_err());
    }
}
