//! The `columns` option: which column of a recording holds a joint angle or moment
//! ([`ColumnSpec`]), and the search by name when none is given (the side's column containing
//! the joint's name, preferably with `flex`/`dorsi`). No equation of the seed papers is
//! implemented here.

use crate::gait::error::GaitError;
use crate::gait::recording::{Channel, Joint, Recording, Side, SignalKind, side_of};
use crate::units::Dimension;

/// What a column option (`columns`) assigns: a joint angle or a joint moment per kg.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ColumnRole {
    /// Joint angle (flexion/dorsiflexion +).
    Angle(Joint),
    /// Joint moment per body mass (N·m/kg, flexion/dorsiflexion +; internal net moment, so the
    /// knee's loading-response extensor moment is negative). A column in N·m is divided by the
    /// `subject_mass` option.
    Moment(Joint),
}

/// One item of the `columns` option, `joint=NAME[:unit]`: a column for a joint angle (`hip`, `knee`, `ankle`) or moment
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
        let err = |r: String| GaitError::option("columns", r);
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
            // A moment in N·m is accepted: the `subject_mass` option divides it.
            let torque =
                kind == SignalKind::MomentPerMass && Dimension::Torque.factor_of(u).is_some();
            if !torque {
                kind.factor(u).map_err(|e| err(format!("{key}: {e}")))?;
            }
        }
        Ok(Self {
            role,
            column: column.to_string(),
            unit,
            negate,
        })
    }
}

/// Picks the column for a joint angle or moment by name when none was given.
pub(super) fn auto_column(
    rec: &Recording,
    side: Side,
    joint: Joint,
    moment: bool,
) -> Result<Option<&Channel>, GaitError> {
    let j = joint.name();
    let excluded = [
        "sd", "std", "vel", "speed", "power", "force", "_x", "_y", "_z", "pos", "beta",
    ];
    let mut cands: Vec<(&Channel, u8)> = Vec::new();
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
        if let Some(s) = side_of(&c.name) {
            if s != side {
                continue;
            }
        }
        let kind = if moment {
            SignalKind::MomentPerMass
        } else {
            SignalKind::Angle
        };
        // A moment in N·m (divided by `subject_mass` later) ranks after one per kg.
        let mut torque = false;
        if let Some(u) = &c.unit {
            torque = moment && Dimension::Torque.factor_of(u).is_some();
            if kind.factor(u).is_err() && !torque {
                continue;
            }
        } else if moment {
            continue;
        }
        let prio = if torque {
            1
        } else if moment || l.contains("flex") || l.contains("dorsi") {
            0
        } else {
            1
        };
        cands.push((c, prio));
    }
    let best = cands.iter().map(|c| c.1).min();
    let top: Vec<&Channel> = cands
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
                "`columns` {j}{}=NAME[:unit]",
                if moment { "_moment" } else { "" }
            ),
        }),
    }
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
        // A moment in N·m is accepted (the `subject_mass` option divides it).
        let c: ColumnSpec = "knee_moment=knee_angle_r_moment:N m".parse().unwrap();
        assert_eq!(c.unit.as_deref(), Some("N m"));
        for bad in [
            "knee",
            "elbow=x",
            "knee=",
            "knee=x:N",
            "knee_moment=x:N",
            "knee=x:N m",
        ] {
            let e = bad.parse::<ColumnSpec>().unwrap_err();
            assert!(e.to_string().starts_with("columns: "), "{bad}: {e}");
            assert_eq!(e.field(), Some("columns"), "{bad}: {e}");
        }
    }
}
