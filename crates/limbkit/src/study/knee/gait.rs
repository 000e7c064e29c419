//! The knee study's gait input: the target knee curve (built-in or a user's file, summarised by
//! [`crate::gait::summarize_files`] from bytes the caller supplies) and the knee moment demand
//! over the cycle, scaled by body mass.
//!
//! `[gait]` holds `builtin` or `file` (with, for an OpenSim pair, `moment_file` and
//! `force_file`) and, for a file, the options of `limbkit gait summarize` under their field
//! names ([`GaitOptions`]); the gait module's errors name the field, which this study spells as
//! its key (`gait.heel_strike`, `gait.moment_file`, [`study_key`]). The default built-in is
//! `horst2019-s01` (one adult, knee angle and moment measured together); `schwartz2008-free`
//! is children's data, and says so in its label. No equation of the seed papers is implemented
//! here.

use std::fmt;

use serde::de::{Deserializer, MapAccess, Visitor};
use serde::{Deserialize, Serialize};

use crate::error::InvalidInput;
use crate::gait::builtin;
use crate::gait::options::TableKey;
use crate::gait::summary::{DesignTargets, GaitSummary};
use crate::gait::{self, GaitError, GaitFiles, GaitOptions, NamedBytes};
use crate::study::error::Error;
use crate::units::{Mass, Time};

/// `[gait]` of the knee study file: a built-in target, or a gait file with the options of
/// `limbkit gait summarize`.
#[derive(Debug, Clone, Default)]
pub struct GaitSection {
    /// `"horst2019-s01"` (Horst et al. 2019 subject S01: one adult, 18 overground strides,
    /// OpenSim knee angle and moment), `"schwartz2008-free"` (Schwartz et al. 2008 normative
    /// curves of children, free speed) or `"treadmill"` (the CSU-HMC treadmill recording, with
    /// measured knee moments).
    pub builtin: Option<String>,
    /// A gait file (CSV/TSV/text, C3D, OpenSim .mot/.sto or a normative table). A relative path
    /// is relative to the study file; the caller reads it and passes its bytes.
    pub file: Option<String>,
    /// The joint moments of `file` on its time base (an OpenSim `_ID.sto`; N·m moments need
    /// `subject_mass`), relative to the study file; the caller passes its bytes.
    pub moment_file: Option<String>,
    /// The force plates of `file`'s trial (an OpenSim `_forces.sto`), where `heel_strike`'s
    /// force column is looked up; relative to the study file; the caller passes its bytes.
    pub force_file: Option<String>,
    /// The options of the summary (the other keys of `[gait]`: `markers`, `heel_strike`,
    /// `side`, `lowpass`, `columns`, …; see [`GaitOptions`]). Only `cycle_time` applies to a
    /// built-in target.
    pub options: GaitOptions,
}

/// The keys of `[gait]`: `builtin`, `file`, `moment_file`, `force_file` and the fields of
/// [`GaitOptions`].
const SECTION_KEYS: [&str; 15] = [
    "builtin",
    "file",
    "moment_file",
    "force_file",
    "input_format",
    "time_column",
    "columns",
    "markers",
    "heel_strike",
    "side",
    "lowpass",
    "max_gap",
    "points",
    "cycle_time",
    "subject_mass",
];

impl<'de> Deserialize<'de> for GaitSection {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = GaitSection;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("the [gait] table")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<GaitSection, A::Error> {
                let mut s = GaitSection::default();
                while let Some(key) = map.next_key_seed(TableKey(&SECTION_KEYS))? {
                    match key {
                        "builtin" => s.builtin = Some(map.next_value()?),
                        "file" => s.file = Some(map.next_value()?),
                        "moment_file" => s.moment_file = Some(map.next_value()?),
                        "force_file" => s.force_file = Some(map.next_value()?),
                        option => s.options.read_entry(option, &mut map)?,
                    }
                }
                Ok(s)
            }
        }
        deserializer.deserialize_map(V)
    }
}

/// The contents of the files `[gait]` names (the caller reads them; the library does no I/O).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct GaitBytes<'a> {
    /// The bytes of `gait.file`.
    pub file: Option<&'a [u8]>,
    /// The bytes of `gait.moment_file`.
    pub moment_file: Option<&'a [u8]>,
    /// The bytes of `gait.force_file`.
    pub force_file: Option<&'a [u8]>,
}

/// How the knee study file names a gait option: `heel_strike` → `gait.heel_strike`.
pub fn study_key(field: &str) -> String {
    format!("gait.{field}")
}

/// A gait error with its options spelled as this study file's keys.
fn gait_error(e: GaitError) -> Error {
    Error::Gait(e.spell_options(study_key))
}

/// Which knee moment curve sets the torque demand.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum MomentChoice {
    /// The gait input's own knee moments if it has them, else the built-in treadmill curve.
    #[default]
    Auto,
    /// The gait input's own knee moments (an error if it has none).
    Gait,
    /// The built-in CSU-HMC treadmill knee moments per kg (Winter 2-D inverse dynamics).
    Treadmill,
}

/// `[demand]` of the knee study file.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct DemandSection {
    /// The user's body mass.
    pub body_mass: Mass,
    /// Which knee moment curve (default `auto`).
    #[serde(default)]
    pub knee_moment: MomentChoice,
}

/// A knee moment curve per kg of body mass over one gait cycle (flexion moment positive).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MomentCurve {
    /// Where it comes from.
    pub source: String,
    /// Gait-cycle percentages 0 … 100.
    pub pct: Vec<f64>,
    /// Moment per kg at each (N·m/kg).
    pub n_m_per_kg: Vec<f64>,
}

impl MomentCurve {
    /// The moment per kg at gait phase `phase` (taken modulo 1), linear between grid points.
    pub fn at_phase(&self, phase: f64) -> f64 {
        let n = self.pct.len().min(self.n_m_per_kg.len());
        if n == 0 {
            return 0.0;
        }
        if n == 1 {
            return self.n_m_per_kg[0];
        }
        let p = phase.rem_euclid(1.0) * 100.0;
        let k = self.pct.partition_point(|&q| q <= p).clamp(1, n - 1);
        let (a, b) = (self.pct[k - 1], self.pct[k]);
        if b <= a {
            return self.n_m_per_kg[k - 1];
        }
        let f = ((p - a) / (b - a)).clamp(0.0, 1.0);
        self.n_m_per_kg[k - 1] + f * (self.n_m_per_kg[k] - self.n_m_per_kg[k - 1])
    }

    /// Largest |moment| per kg (N·m/kg).
    pub fn peak_abs(&self) -> f64 {
        self.n_m_per_kg.iter().fold(0.0, |m: f64, v| m.max(v.abs()))
    }
}

/// The gait input as used by the study.
#[derive(Debug, Clone)]
pub struct GaitInput {
    /// The design targets (knee curve, speed, moment demand per kg).
    pub targets: DesignTargets,
    /// The input's own knee moment curve, if it has one.
    pub own_moments: Option<MomentCurve>,
    /// The gait summary, for a recording.
    pub summary: Option<GaitSummary>,
    /// What was read (`built-in Horst et al. 2019 …`, a file name).
    pub label: String,
}

fn moment_curve(s: &GaitSummary, source: &str) -> Option<MomentCurve> {
    let c = s.curves.get("knee_moment")?;
    Some(MomentCurve {
        source: source.to_string(),
        pct: s.curves.pct.clone(),
        n_m_per_kg: c.mean.clone(),
    })
}

/// The built-in treadmill knee moment curve per kg (CSU-HMC data, 2 strides, the package's
/// inverse dynamics).
///
/// # Errors
/// Only if the compiled-in data were corrupt (tested not to be).
pub fn treadmill_moments() -> Result<MomentCurve, Error> {
    let s = builtin::treadmill_summary().map_err(gait_error)?;
    moment_curve(
        &s,
        &format!(
            "built-in CSU-HMC treadmill recording ({} strides, one adult, measured knee moments per kg)",
            s.n_strides
        ),
    )
    .ok_or_else(|| Error::Internal("built-in treadmill data lacks knee moments".into()))
}

/// The bytes of the file `path` of key `gait.{key}`, or an error if the caller did not supply
/// them.
fn supplied<'a>(key: &str, path: &str, bytes: Option<&'a [u8]>) -> Result<&'a [u8], Error> {
    bytes.ok_or_else(|| {
        Error::Invalid(InvalidInput::new(
            format!("gait.{key}"),
            path,
            "the file's contents were not supplied (the caller reads the file)",
        ))
    })
}

/// A companion file of `gait.file` (key `gait.{key}`) with its bytes, if the study names one.
fn companion<'a>(
    key: &str,
    path: &'a Option<String>,
    bytes: Option<&'a [u8]>,
) -> Result<Option<NamedBytes<'a>>, Error> {
    path.as_deref()
        .map(|p| {
            Ok(NamedBytes {
                name: p,
                bytes: supplied(key, p, bytes)?,
            })
        })
        .transpose()
}

impl GaitSection {
    /// Loads the gait input. `bytes` are the contents of [`GaitSection::file`],
    /// [`GaitSection::moment_file`] and [`GaitSection::force_file`] (the caller reads the
    /// files; the library does no I/O).
    ///
    /// # Errors
    /// [`Error::Invalid`] for neither or both of `builtin` and `file`, an unknown built-in,
    /// file options or companion files with a built-in, or a file without its bytes;
    /// [`Error::Gait`] for anything the gait pipeline refuses, its options named as keys of this
    /// file (`gait.heel_strike`, `gait.moment_file`).
    pub fn load(&self, bytes: GaitBytes<'_>) -> Result<GaitInput, Error> {
        let bad = |field: &str, value: &str, reason: &str| {
            Error::Invalid(InvalidInput::new(format!("gait.{field}"), value, reason))
        };
        match (&self.builtin, &self.file) {
            (Some(_), Some(_)) | (None, None) => Err(bad(
                "builtin",
                self.builtin.as_deref().unwrap_or("(none)"),
                "give exactly one of gait.builtin (\"horst2019-s01\", \"schwartz2008-free\" or \"treadmill\") and gait.file",
            )),
            (Some(name), None) => {
                let companion = [
                    ("moment_file", &self.moment_file),
                    ("force_file", &self.force_file),
                ];
                if let Some((key, Some(v))) = companion.iter().find(|(_, v)| v.is_some()) {
                    return Err(bad(
                        key,
                        v,
                        "applies to gait.file only, not to a built-in target",
                    ));
                }
                if let Some(opt) = self.options.given().iter().find(|f| **f != "cycle_time") {
                    return Err(bad(
                        opt,
                        "(given)",
                        "applies to gait.file only, not to a built-in target",
                    ));
                }
                self.load_builtin(name)
            }
            (None, Some(path)) => {
                let files = GaitFiles {
                    file: NamedBytes {
                        name: path,
                        bytes: supplied("file", path, bytes.file)?,
                    },
                    moment_file: companion("moment_file", &self.moment_file, bytes.moment_file)?,
                    force_file: companion("force_file", &self.force_file, bytes.force_file)?,
                };
                self.load_file(&files)
            }
        }
    }

    /// A built-in target by name (only `cycle_time` may be given, and only for Schwartz 2008).
    fn load_builtin(&self, name: &str) -> Result<GaitInput, Error> {
        let bad = |field: &str, value: &str, reason: &str| {
            Error::Invalid(InvalidInput::new(format!("gait.{field}"), value, reason))
        };
        let own_time = |what: &str| {
            if self.options.cycle_time.is_some() {
                return Err(bad(
                    "cycle_time",
                    "(given)",
                    &format!("the {what} has its own stride time"),
                ));
            }
            Ok(())
        };
        let recorded = |s: GaitSummary, label: &str| {
            let own = moment_curve(&s, &s.source);
            GaitInput {
                targets: s.design_targets.clone(),
                own_moments: own,
                summary: Some(s),
                label: label.into(),
            }
        };
        match name {
            "horst2019-s01" => {
                own_time("Horst et al. 2019 recording")?;
                let s = builtin::horst2019_s01_summary().map_err(gait_error)?;
                let label = format!(
                    "built-in Horst et al. 2019 subject S01 (one adult, {} kg; {} overground strides, OpenSim knee angle and moment)",
                    builtin::HORST2019_S01_BODY_MASS_KG,
                    s.n_strides
                );
                Ok(recorded(s, &label))
            }
            "schwartz2008-free" => Ok(GaitInput {
                targets: builtin::schwartz2008_free_targets(self.options.cycle_time.map(Time::si))
                    .map_err(gait_error)?,
                own_moments: None,
                summary: None,
                label: "built-in Schwartz et al. 2008 normative knee curve, free speed (children's data: 83 typically developing children, not adults)".into(),
            }),
            "treadmill" => {
                own_time("treadmill recording")?;
                let s = builtin::treadmill_summary().map_err(gait_error)?;
                Ok(recorded(s, "built-in CSU-HMC treadmill recording"))
            }
            other => Err(bad(
                "builtin",
                other,
                "unknown built-in target; use \"horst2019-s01\", \"schwartz2008-free\" or \"treadmill\"",
            )),
        }
    }

    fn load_file(&self, files: &GaitFiles<'_>) -> Result<GaitInput, Error> {
        let path = files.file.name;
        let s = gait::summarize_files(files, &self.options).map_err(gait_error)?;
        let own = moment_curve(&s, &format!("{path} (knee moments in the file)"));
        Ok(GaitInput {
            targets: s.design_targets.clone(),
            own_moments: own,
            summary: Some(s),
            label: path.to_string(),
        })
    }
}

impl DemandSection {
    /// The knee moment curve per kg this section asks for.
    ///
    /// # Errors
    /// [`Error::Invalid`] for `knee_moment = "gait"` with a gait input without moments, or a
    /// body mass that is not positive.
    pub fn moment_curve(&self, gait: &GaitInput) -> Result<MomentCurve, Error> {
        let m = self.body_mass.si();
        if !(m.is_finite() && m > 0.0) {
            return Err(Error::Invalid(InvalidInput::new(
                "demand.body_mass",
                format!("{m} kg"),
                "must be positive",
            )));
        }
        match (self.knee_moment, &gait.own_moments) {
            (MomentChoice::Treadmill, _) | (MomentChoice::Auto, None) => treadmill_moments(),
            (MomentChoice::Gait | MomentChoice::Auto, Some(c)) => Ok(c.clone()),
            (MomentChoice::Gait, None) => Err(Error::Invalid(InvalidInput::new(
                "demand.knee_moment",
                "gait",
                format!(
                    "{} has no knee moments; give a knee_moment column (gait.columns) or use \"treadmill\" or \"auto\"",
                    gait.label
                ),
            ))),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn file_bytes(b: &[u8]) -> GaitBytes<'_> {
        GaitBytes {
            file: Some(b),
            ..GaitBytes::default()
        }
    }

    #[test]
    fn builtin_targets_and_moments() {
        let s = GaitSection {
            builtin: Some("schwartz2008-free".into()),
            ..GaitSection::default()
        };
        let g = s.load(GaitBytes::default()).unwrap();
        assert!(g.own_moments.is_none());
        assert_eq!(
            g.targets.cycle_time_s(),
            Some(builtin::DEFAULT_CYCLE_TIME_S)
        );
        let d = DemandSection {
            body_mass: Mass::from_si(120.0),
            knee_moment: MomentChoice::Auto,
        };
        let c = d.moment_curve(&g).unwrap();
        assert!(c.source.contains("treadmill"));
        // The shipped moment table (refresults_leg2d_velocities_moments.csv) peaks at
        // −0.637 N·m/kg over its samples; the stride mean cannot exceed that.
        assert!(
            c.peak_abs() > 0.3 && c.peak_abs() <= 0.637,
            "{}",
            c.peak_abs()
        );
        let err = DemandSection {
            knee_moment: MomentChoice::Gait,
            ..d.clone()
        }
        .moment_curve(&g)
        .unwrap_err();
        assert!(err.is_input_error() && err.to_string().contains("no knee moments"));
        // Periodic interpolation: phase 1 is phase 0.
        assert_eq!(c.at_phase(1.0), c.at_phase(0.0));
    }

    #[test]
    fn own_moments_are_preferred_under_auto() {
        let s = GaitSection {
            builtin: Some("treadmill".into()),
            ..GaitSection::default()
        };
        let g = s.load(GaitBytes::default()).unwrap();
        let own = g.own_moments.clone().unwrap();
        let d = DemandSection {
            body_mass: Mass::from_si(67.2),
            knee_moment: MomentChoice::Auto,
        };
        assert_eq!(d.moment_curve(&g).unwrap(), own);
        // The measured per-stride peaks bracket the mean curve's peak.
        let m = g.targets.knee_moment_demand();
        assert!(own.peak_abs() <= m.high_n_m_per_kg + 1e-12);
        let e = GaitSection {
            options: GaitOptions {
                cycle_time: Some(Time::from_si(1.0)),
                ..GaitOptions::default()
            },
            ..s
        }
        .load(GaitBytes::default())
        .unwrap_err();
        assert!(e.to_string().contains("own stride time"));
    }

    #[test]
    fn horst_is_the_adult_built_in_with_its_own_moments() {
        let s = GaitSection {
            builtin: Some("horst2019-s01".into()),
            ..GaitSection::default()
        };
        let g = s.load(GaitBytes::default()).unwrap();
        assert!(g.label.contains("one adult") && g.label.contains("18 overground strides"));
        assert_eq!(g.targets.n_strides, 18);
        // knee_moment = "auto" takes the data set's own moments, not the treadmill's.
        let own = g.own_moments.clone().unwrap();
        let d = DemandSection {
            body_mass: Mass::from_si(120.0),
            knee_moment: MomentChoice::Auto,
        };
        assert_eq!(d.moment_curve(&g).unwrap(), own);
        assert!(own.source.contains("Horst"), "{}", own.source);
        // Loading response: an extensor (negative) moment of about 1 N·m/kg.
        let lr = (0..=20)
            .map(|p| own.at_phase(f64::from(p) / 100.0))
            .fold(f64::INFINITY, f64::min);
        assert!((-1.1..-0.8).contains(&lr), "{lr}");
        // Its cycle time is measured: a given one is refused, as are companion files.
        let e = GaitSection {
            options: GaitOptions {
                cycle_time: Some(Time::from_si(1.0)),
                ..GaitOptions::default()
            },
            ..s.clone()
        }
        .load(GaitBytes::default())
        .unwrap_err();
        assert!(e.to_string().contains("own stride time"), "{e}");
        let e = GaitSection {
            moment_file: Some("x_ID.sto".into()),
            ..s
        }
        .load(GaitBytes::default())
        .unwrap_err();
        assert!(
            e.is_input_error() && e.to_string().contains("gait.moment_file"),
            "{e}"
        );
    }

    #[test]
    fn schwartz_is_named_as_childrens_data() {
        let g = GaitSection {
            builtin: Some("schwartz2008-free".into()),
            ..GaitSection::default()
        }
        .load(GaitBytes::default())
        .unwrap();
        assert!(g.label.contains("children"), "{}", g.label);
        assert!(
            g.targets.source.contains("children"),
            "{}",
            g.targets.source
        );
    }

    #[test]
    fn an_opensim_trial_through_the_study_keys() {
        let w: Wrapper = crate::config::parse_toml(
            "[gait]\nfile = \"t_IK.mot\"\nmoment_file = \"t_ID.sto\"\nforce_file = \"t_forces.sto\"\n\
             subject_mass = \"68.9 kg\"\nheel_strike = \"force:ground_force_1_v_2>20N+knee\"\n\
             columns = [\"knee=knee_angle_r\", \"knee_moment=knee_angle_r_moment\"]\n",
            "k.toml",
        )
        .unwrap();
        let [t, other, ..] = builtin::HORST2019_S01_TRIALS;
        let bytes = GaitBytes {
            file: Some(t.ik.as_bytes()),
            moment_file: Some(t.id.as_bytes()),
            force_file: Some(t.forces.as_bytes()),
        };
        let g = w.gait.load(bytes).unwrap();
        assert_eq!((g.label.as_str(), g.targets.n_strides), ("t_IK.mot", 1));
        assert!(g.own_moments.is_some());
        // The moment file of another trial: another time base, named as the study key.
        let e = w
            .gait
            .load(GaitBytes {
                moment_file: Some(other.id.as_bytes()),
                ..bytes
            })
            .unwrap_err();
        assert!(e.is_input_error());
        assert!(e.to_string().starts_with("gait.moment_file: "), "{e}");
        // Its bytes not supplied.
        let e = w
            .gait
            .load(GaitBytes {
                force_file: None,
                ..bytes
            })
            .unwrap_err();
        assert!(
            e.to_string().contains("gait.force_file") && e.to_string().contains("not supplied"),
            "{e}"
        );
    }

    #[test]
    fn a_users_file_replaces_the_target() {
        let s = GaitSection {
            file: Some("schwartz.csv".into()),
            options: GaitOptions {
                input_format: Some("normative".parse().unwrap()),
                cycle_time: Some(Time::from_si(1.0)),
                ..GaitOptions::default()
            },
            ..GaitSection::default()
        };
        let g = s
            .load(file_bytes(builtin::SCHWARTZ2008_CSV.as_bytes()))
            .unwrap();
        assert_eq!(g.label, "schwartz.csv");
        assert_eq!(g.targets.cycle_time_s(), Some(1.0));
        let e = s.load(GaitBytes::default()).unwrap_err();
        assert!(e.is_input_error() && e.to_string().contains("not supplied"));
    }

    #[test]
    fn section_errors() {
        let e = GaitSection::default()
            .load(GaitBytes::default())
            .unwrap_err();
        assert!(e.to_string().contains("exactly one"));
        let e = GaitSection {
            builtin: Some("moon".into()),
            ..GaitSection::default()
        }
        .load(GaitBytes::default())
        .unwrap_err();
        assert!(e.is_input_error() && e.to_string().contains("moon"));
        let e = GaitSection {
            builtin: Some("treadmill".into()),
            options: GaitOptions {
                markers: Some("leg2d".parse().unwrap()),
                ..GaitOptions::default()
            },
            ..GaitSection::default()
        }
        .load(GaitBytes::default())
        .unwrap_err();
        assert!(e.to_string().contains("gait.markers"));
        // A malformed option is refused when the study file is read, naming the key and line.
        let e = crate::config::parse_toml::<Wrapper>(
            "[gait]\nfile = \"x.csv\"\nside = \"middle\"\n",
            "k.toml",
        )
        .unwrap_err();
        let e = Error::from(e);
        assert!(e.is_input_error());
        assert!(
            e.to_string().contains("k.toml:3") && e.to_string().contains("`gait.side`"),
            "{e}"
        );
    }

    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Wrapper {
        gait: GaitSection,
    }

    #[test]
    fn section_keys_are_builtin_file_and_the_options() {
        let mut keys = vec!["builtin", "file", "moment_file", "force_file"];
        keys.extend(GaitOptions::FIELDS);
        assert_eq!(SECTION_KEYS.to_vec(), keys);
        let w: Wrapper = crate::config::parse_toml(
            "[gait]\nfile = \"w.csv\"\nheel_strike = \"kinematic\"\nmax_gap = \"50 ms\"\n",
            "k.toml",
        )
        .unwrap();
        assert_eq!(w.gait.file.as_deref(), Some("w.csv"));
        assert_eq!(w.gait.options.given(), vec!["heel_strike", "max_gap"]);
        let e =
            crate::config::parse_toml::<Wrapper>("[gait]\nbuiltin = \"x\"\nmarker = 1\n", "k.toml")
                .unwrap_err();
        assert_eq!(e.line, Some(3), "{e}");
        assert!(
            e.message.contains("marker") && e.message.contains("file"),
            "{e}"
        );
    }

    #[test]
    fn gait_errors_name_the_study_key_not_the_flag() {
        // Kinematic heel strikes without markers: the message names gait.heel_strike and
        // gait.markers, as the user wrote them in the study file.
        let s = GaitSection {
            file: Some("walk.csv".into()),
            options: GaitOptions {
                heel_strike: Some("kinematic".parse().unwrap()),
                columns: vec!["knee=knee:deg".parse().unwrap()],
                ..GaitOptions::default()
            },
            ..GaitSection::default()
        };
        let walk = "time,knee\n0,5\n0.01,6\n0.02,7\n";
        let e = s.load(file_bytes(walk.as_bytes())).unwrap_err();
        let m = e.to_string();
        assert!(e.is_input_error(), "{m}");
        assert!(m.starts_with("gait.heel_strike: "), "{m}");
        assert!(m.contains("gait.markers") && !m.contains("--"), "{m}");
        // A negative longest gap: named as the study key.
        let e = GaitSection {
            options: GaitOptions {
                max_gap: Some(Time::from_si(-1.0)),
                ..GaitOptions::default()
            },
            ..s
        }
        .load(file_bytes(walk.as_bytes()))
        .unwrap_err();
        assert_eq!(e.to_string(), "gait.max_gap: -1 s is negative");
    }
}
