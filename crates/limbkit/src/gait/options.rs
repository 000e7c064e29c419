//! The options of a gait summary, [`GaitOptions`]: what `limbkit gait summarize` takes as flags
//! and a study file as keys (the knee study's `[gait]` table), typed once.
//!
//! Every option is optional; [`crate::gait::summarize`] fills in the defaults (right leg, no
//! filtering, 0.1 s longest filled gap, 101 points, [`super::summary::DEFAULT_CYCLE_TIME_S`]
//! for a normative table, no subject mass: moments must then be given per kg). Each option's type parses from text (`FromStr`: the CLI's
//! `value_parser`), and [`GaitOptions`] deserializes from a table whose keys are the field names
//! (a study file), its values the same text (quantities as numbers in SI or strings with a unit).
//! Errors name the field (`heel_strike`), see [`super::error`]. No equation of the seed papers is
//! implemented here.

use std::fmt;
use std::str::FromStr;

use serde::Deserialize;
use serde::de::{self, DeserializeSeed, Deserializer, MapAccess, Visitor};

use super::angles::MarkerSpec;
use super::error::OPTION_FIELDS;
use super::events::HeelStrikeSpec;
use super::filter::LowPass;
use super::read::{Format, ReadOptions};
use super::summary::{AnalysisOptions, ColumnSpec};
use super::{GaitError, Side};
use crate::units::{Frequency, Mass, Time};

/// The options of a gait summary (the flags of `limbkit gait summarize`, the keys of a study
/// file's gait table). `None` (or empty) = the default, stated per field.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct GaitOptions {
    /// File type when the name's extension does not say (`csv`, `tsv`, `txt`, `c3d`, `mot`,
    /// `normative`); default: from the extension, else C3D by its header, else text.
    pub input_format: Option<Format>,
    /// Name of the time column; default: `time`, `timestamp`, `t` (unit suffix allowed, bare =
    /// s).
    pub time_column: Option<String>,
    /// Columns for joint angles and moments (`knee=knee_flexion:deg`); default: found by name.
    pub columns: Vec<ColumnSpec>,
    /// Markers to compute the angles from (`leg2d,unit=m`); default: angle columns.
    pub markers: Option<MarkerSpec>,
    /// How to find heel strikes (`force:FP2.ForY>20N`); default: the events stored in the file.
    pub heel_strike: Option<HeelStrikeSpec>,
    /// The leg; default right.
    pub side: Option<Side>,
    /// Zero-phase low-pass (stated cutoff, Hz); default: no filtering.
    pub lowpass: Option<LowPass>,
    /// Longest gap (NaN run) filled by linear interpolation (s); strides touching a longer one
    /// are excluded. Default 0.1 s ([`crate::gait::stride::StrideBounds`]).
    pub max_gap: Option<Time>,
    /// Points of a normalised stride (0–100 %, at least 2); default 101.
    pub points: Option<usize>,
    /// Gait-cycle duration (s) for a normative table's angular speed; default
    /// [`super::summary::DEFAULT_CYCLE_TIME_S`], said in the summary's warnings.
    pub cycle_time: Option<Time>,
    /// Body mass of the recorded subject (kg): moment columns in N·m (an OpenSim `_ID.sto`)
    /// are divided by it to N·m/kg. Default none: a moment column must be per kg.
    pub subject_mass: Option<Mass>,
}

impl GaitOptions {
    /// The field names, as a study file spells them (the keys [`GaitOptions`] deserializes
    /// from).
    pub const FIELDS: [&'static str; 11] = OPTION_FIELDS;

    /// The options that are given (not left to their default), by field name, in
    /// [`GaitOptions::FIELDS`] order.
    pub fn given(&self) -> Vec<&'static str> {
        let given = [
            self.input_format.is_some(),
            self.time_column.is_some(),
            !self.columns.is_empty(),
            self.markers.is_some(),
            self.heel_strike.is_some(),
            self.side.is_some(),
            self.lowpass.is_some(),
            self.max_gap.is_some(),
            self.points.is_some(),
            self.cycle_time.is_some(),
            self.subject_mass.is_some(),
        ];
        Self::FIELDS
            .iter()
            .zip(given)
            .filter(|(_, g)| *g)
            .map(|(n, _)| *n)
            .collect()
    }

    /// The options of the reader.
    pub fn read_options(&self) -> ReadOptions {
        ReadOptions {
            time_column: self.time_column.clone(),
        }
    }

    /// The options of the pipeline on a recording, with the defaults filled in.
    pub fn analysis(&self) -> AnalysisOptions {
        let mut opts = AnalysisOptions {
            side: self.side.unwrap_or_default(),
            columns: self.columns.clone(),
            markers: self.markers.clone(),
            heel_strike: self.heel_strike.clone(),
            lowpass: self.lowpass,
            subject_mass_kg: self.subject_mass.map(Mass::si),
            ..AnalysisOptions::default()
        };
        if let Some(p) = self.points {
            opts.n_points = p;
        }
        if let Some(g) = self.max_gap {
            opts.bounds.max_gap_s = g.si();
        }
        opts
    }

    /// Checks what can be checked before reading a file: stride points within
    /// [`crate::limits::MAX_STRIDE_POINTS`], a longest gap that is not negative, a subject mass
    /// that is positive.
    ///
    /// # Errors
    /// [`GaitError::Option`] (`points`, `max_gap`, `subject_mass`).
    pub fn check(&self) -> Result<(), GaitError> {
        if let Some(p) = self.points
            && !(2..=crate::limits::MAX_STRIDE_POINTS).contains(&p)
        {
            return Err(GaitError::option(
                "points",
                format!(
                    "{p}: a normalised stride needs 2 to {} points",
                    crate::limits::thousands(crate::limits::MAX_STRIDE_POINTS as u64)
                ),
            ));
        }
        if let Some(g) = self.max_gap.map(Time::si) {
            if g < 0.0 {
                return Err(GaitError::option("max_gap", format!("{g} s is negative")));
            }
        }
        match self.subject_mass.map(Mass::si) {
            Some(m) if !(m.is_finite() && m > 0.0) => Err(GaitError::option(
                "subject_mass",
                format!("{m} kg is not a positive mass"),
            )),
            _ => Ok(()),
        }
    }

    /// Reads the value of option `key` (one of [`GaitOptions::FIELDS`]) from a serde map into
    /// `self`: for [`GaitOptions`]'s own `Deserialize`, and for a study table that holds the
    /// options among keys of its own (the knee study's `[gait]`, with [`TableKey`]).
    ///
    /// # Errors
    /// The map's error for a malformed value (an option's message without its field, which the
    /// map's key path names) or for a key that is not an option.
    pub fn read_entry<'de, A: MapAccess<'de>>(
        &mut self,
        key: &str,
        map: &mut A,
    ) -> Result<(), A::Error> {
        match key {
            "input_format" => self.input_format = Some(map.next_value::<Text<Format>>()?.0),
            "time_column" => self.time_column = Some(map.next_value()?),
            "columns" => {
                let v: Vec<Text<ColumnSpec>> = map.next_value()?;
                self.columns = v.into_iter().map(|c| c.0).collect();
            }
            "markers" => self.markers = Some(map.next_value::<Text<MarkerSpec>>()?.0),
            "heel_strike" => self.heel_strike = Some(map.next_value::<Text<HeelStrikeSpec>>()?.0),
            "side" => self.side = Some(map.next_value::<Text<Side>>()?.0),
            "lowpass" => {
                let f: Frequency = map.next_value()?;
                self.lowpass = Some(LowPass { cutoff_hz: f.si() });
            }
            "max_gap" => self.max_gap = Some(map.next_value()?),
            "points" => self.points = Some(map.next_value()?),
            "cycle_time" => self.cycle_time = Some(map.next_value()?),
            "subject_mass" => self.subject_mass = Some(map.next_value()?),
            other => return Err(de::Error::unknown_field(other, &Self::FIELDS)),
        }
        Ok(())
    }
}

impl<'de> Deserialize<'de> for GaitOptions {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = GaitOptions;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a table of gait options")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<GaitOptions, A::Error> {
                let mut opts = GaitOptions::default();
                while let Some(key) = map.next_key_seed(TableKey(&GaitOptions::FIELDS))? {
                    opts.read_entry(key, &mut map)?;
                }
                Ok(opts)
            }
        }
        deserializer.deserialize_map(V)
    }
}

/// A key of a table with the given allowed `keys`: deserializes to the key, or fails as an
/// unknown field naming them (so the error points at the key, as `deny_unknown_fields` does).
#[derive(Debug, Clone, Copy)]
pub struct TableKey(pub &'static [&'static str]);

impl<'de> DeserializeSeed<'de> for TableKey {
    type Value = &'static str;

    fn deserialize<D: Deserializer<'de>>(self, deserializer: D) -> Result<&'static str, D::Error> {
        struct V(&'static [&'static str]);
        impl Visitor<'_> for V {
            type Value = &'static str;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                write!(f, "one of the keys {}", self.0.join(", "))
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<&'static str, E> {
                self.0
                    .iter()
                    .copied()
                    .find(|k| *k == v)
                    .ok_or_else(|| E::unknown_field(v, self.0))
            }
        }
        deserializer.deserialize_identifier(V(self.0))
    }
}

/// A value written as text and parsed by its `FromStr` (a gait option's syntax); the error is
/// the option's message without its field (the study file's key path names it).
struct Text<T>(T);

impl<'de, T: FromStr<Err = GaitError>> Deserialize<'de> for Text<T> {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let s = String::deserialize(deserializer)?;
        s.parse()
            .map(Text)
            .map_err(|e: GaitError| de::Error::custom(e.reason()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields)]
    struct File {
        gait: GaitOptions,
    }

    #[test]
    fn a_study_table_maps_onto_the_options() {
        let text = "[gait]\nmarkers = \"leg2d,unit=m\"\nheel_strike = \"force:FP2.ForY>20N\"\n\
                    side = \"left\"\nlowpass = \"6 Hz\"\nmax_gap = \"50 ms\"\npoints = 51\n\
                    columns = [\"knee_moment=knee_moment_n_m_per_kg\"]\ninput_format = \"txt\"\n\
                    time_column = \"TimeStamp\"\ncycle_time = 1.1\nsubject_mass = \"68.9 kg\"\n";
        let o = crate::config::parse_toml::<File>(text, "t.toml")
            .unwrap()
            .gait;
        assert_eq!(o.given(), GaitOptions::FIELDS.to_vec());
        assert_eq!(o.markers, Some("leg2d,unit=m".parse().unwrap()));
        assert_eq!(o.side, Some(Side::Left));
        assert_eq!(o.lowpass, Some(LowPass { cutoff_hz: 6.0 }));
        assert_eq!(o.input_format, Some(Format::Text));
        let a = o.analysis();
        assert_eq!((a.side, a.n_points), (Side::Left, 51));
        assert!((a.bounds.max_gap_s - 0.05).abs() < 1e-15);
        assert_eq!(a.subject_mass_kg, Some(68.9));
        assert_eq!(o.read_options().time_column.as_deref(), Some("TimeStamp"));
        assert_eq!(GaitOptions::default().given(), Vec::<&str>::new());
        assert_eq!(
            GaitOptions::default().analysis(),
            AnalysisOptions::default()
        );
    }

    #[test]
    fn study_errors_name_the_key_and_its_line() {
        let e =
            crate::config::parse_toml::<File>("[gait]\nside = \"middle\"\n", "t.toml").unwrap_err();
        assert_eq!(e.key.as_deref(), Some("gait.side"), "{e}");
        assert_eq!(e.line, Some(2), "{e}");
        assert!(e.message.starts_with("'middle' is not a side"), "{e}");
        let e = crate::config::parse_toml::<File>("[gait]\n\ncolour = 1\n", "t.toml").unwrap_err();
        assert_eq!(e.line, Some(3), "{e}");
        assert!(
            e.message.contains("colour") && e.message.contains("heel_strike"),
            "{e}"
        );
        let e = GaitOptions {
            max_gap: Some(Time::from_si(-0.1)),
            ..GaitOptions::default()
        }
        .check()
        .unwrap_err();
        assert_eq!(e.to_string(), "max_gap: -0.1 s is negative");
        let e = GaitOptions {
            subject_mass: Some(Mass::from_si(0.0)),
            ..GaitOptions::default()
        }
        .check()
        .unwrap_err();
        assert_eq!(e.field(), Some("subject_mass"), "{e}");
    }
}
