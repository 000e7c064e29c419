//! Heel strikes and toe-offs: from a force threshold, from given times, from events stored in
//! the file, or from kinematics (Zeni et al. 2008).
//!
//! * **Force** ([`force_events`]): the foot is in contact while the force is above (or, with
//!   `<`, below) the threshold. A heel strike is the first sample in contact after a sample not
//!   in contact, a toe-off the first sample out of contact after one in contact. A contact or
//!   swing phase shorter than [`MIN_PHASE_S`] is treated as noise around the threshold and
//!   merged into its neighbours. A record that starts in contact has no heel strike at its
//!   first sample (the true one is before the record).
//! * **Kinematic** ([`zeni_events`]), Zeni, Richards & Higginson 2008 (Gait Posture 27:710),
//!   exactly as `tests/refs/gait_public.json` `stride_detection`: heel strike = a sample where
//!   heel_x − pelvis_x is the strict maximum of the samples within ±30 (the window is cut at
//!   the ends of the record; the first and last samples are never events, as their neighbourhood
//!   is unknown); toe-off = the same for the strict minimum of toe_x − pelvis_x.
//! * **Knee angle** ([`knee_events`]): heel strike = the terminal-swing knee-extension minimum,
//!   the first sample after a swing (a run of samples above [`KNEE_SWING_FRACTION`] of the
//!   record's knee range, above the loading-response flexion, which reaches half the range in
//!   some walkers) that is the smallest within ±[`KNEE_MIN_HALF_WINDOW_S`] (ties: the first);
//!   one whose window runs past the record is not an event. It precedes the foot's contact: by
//!   9–61 ms (mean 36 ms) against the force plate in the 13 of limbkit's 18 built-in Horst et
//!   al. 2019 trials that record it (`tests/gait_horst.rs`). No toe-offs.
//! * **Force, then knee angle** ([`knee_matched_strikes`]): heel strikes from the force
//!   threshold where the foot lands on a plate, and the strikes the plates do not see (an
//!   overground trial with one plate per foot) from the knee angle matched to a plate strike:
//!   the knee over [`KNEE_TEMPLATE_S`] around the plate strike is the template, and the next
//!   strike is the shift (whole samples, refined by a parabola through the three smallest
//!   mismatches) that minimises the squared difference of the knee angle over that window,
//!   among shifts within the stride bounds with exactly one swing between the two strikes.
//!   Strides so found keep the plate's phase origin; their duration is measured by the knee.
//! * **Times** and **stored** events are used as given, in the recording's time base.
//!
//! Event times are sample times for the force, kinematic and knee-minimum detectors. No
//! equation of the seed papers is implemented here; the detectors are those of the
//! gait-analysis literature, except the knee-matched strikes, which are limbkit's (stated).

use super::{EventKind, GaitError, Side};
use crate::units::{Dimension, parse_list, parse_quantity};

/// Shortest contact or swing phase (s) the force detector accepts as real.
pub const MIN_PHASE_S: f64 = 0.05;

/// Half-width (samples) of the Zeni 2008 window.
pub const ZENI_HALF_WINDOW: usize = 30;

/// Half-width (s) of the window in which a terminal-swing knee minimum must be the smallest
/// value ([`knee_events`]).
pub const KNEE_MIN_HALF_WINDOW_S: f64 = 0.03;

/// A swing, for the knee-angle detectors: the knee above this fraction of the record's knee
/// range (0 = its smallest value, 1 = its largest).
pub const KNEE_SWING_FRACTION: f64 = 0.75;

/// The knee-angle template of [`knee_matched_strikes`]: from 50 ms before to 100 ms after the
/// plate strike (s): terminal swing into loading response.
pub const KNEE_TEMPLATE_S: (f64, f64) = (0.05, 0.10);

/// How heel strikes (and toe-offs) are found: the `heel_strike` option.
///
/// Syntax: `force:COLUMN>20N` (or `<` for a force that is negative in contact, e.g.
/// `force:Fz1<-20N`; the unit is optional, bare = N), `times:t1,t2,..[;toe-off:t1,t2,..]`
/// (units optional, bare = s), `kinematic` (Zeni 2008, needs `markers` with heel, toe and
/// hip or pelvis), `events` (the foot-strike/foot-off events stored in a C3D file), `knee`
/// (the terminal-swing knee minimum), `force:COLUMN>20N+knee` (the force plate where the foot
/// lands on one, the knee angle matched to a plate strike elsewhere).
#[derive(Debug, Clone, PartialEq)]
pub enum HeelStrikeSpec {
    /// Vertical-force threshold on a column.
    Force {
        /// Column name.
        column: String,
        /// Threshold (N).
        threshold_n: f64,
        /// `true` for `>` (contact while above), `false` for `<`.
        above: bool,
    },
    /// Times given by the user (s).
    Times {
        /// Heel strikes (s), increasing.
        heel_strikes: Vec<f64>,
        /// Toe-offs (s), possibly empty.
        toe_offs: Vec<f64>,
    },
    /// Zeni et al. 2008 from heel, toe and pelvis markers.
    Kinematic,
    /// Events stored in the file.
    Stored,
    /// The terminal-swing knee-extension minimum ([`knee_events`]).
    Knee,
    /// Vertical-force threshold on a column, and the strikes the plates miss from the knee
    /// angle matched to a plate strike ([`knee_matched_strikes`]).
    ForceKnee {
        /// Column name.
        column: String,
        /// Threshold (N).
        threshold_n: f64,
        /// `true` for `>` (contact while above), `false` for `<`.
        above: bool,
    },
}

impl HeelStrikeSpec {
    /// A short description for reports: `force FP2.ForY > 20 N`, `Zeni 2008 kinematic`.
    pub fn describe(&self) -> String {
        match self {
            HeelStrikeSpec::Force {
                column,
                threshold_n,
                above,
            } => format!(
                "force {column} {} {threshold_n} N",
                if *above { ">" } else { "<" }
            ),
            HeelStrikeSpec::Times { .. } => "times given by the user".into(),
            HeelStrikeSpec::Kinematic => {
                "kinematic (Zeni et al. 2008, heel and toe relative to the pelvis)".into()
            }
            HeelStrikeSpec::Stored => "events stored in the file".into(),
            HeelStrikeSpec::Knee => "knee angle (terminal-swing extension minimum)".into(),
            HeelStrikeSpec::ForceKnee {
                column,
                threshold_n,
                above,
            } => format!(
                "force {column} {} {threshold_n} N, strikes off the plates from the knee angle matched to a plate strike",
                if *above { ">" } else { "<" }
            ),
        }
    }
}

impl std::str::FromStr for HeelStrikeSpec {
    type Err = GaitError;

    fn from_str(text: &str) -> Result<Self, GaitError> {
        let opt = "heel_strike";
        let err = |reason: String| GaitError::option(opt, reason);
        let t = text.trim();
        let usage = "use force:COLUMN>20N[+knee], times:t1,t2,..[;toe-off:t1,..], kinematic, knee or events";
        if t == "kinematic" {
            return Ok(HeelStrikeSpec::Kinematic);
        }
        if t == "events" {
            return Ok(HeelStrikeSpec::Stored);
        }
        if t == "knee" {
            return Ok(HeelStrikeSpec::Knee);
        }
        if let Some(rest) = t.strip_prefix("force:") {
            let (rest, knee) = match rest.trim_end().strip_suffix("+knee") {
                Some(r) => (r, true),
                None => (rest, false),
            };
            let (k, above) = match (rest.rfind('>'), rest.rfind('<')) {
                (Some(k), None) => (k, true),
                (None, Some(k)) => (k, false),
                _ => {
                    return Err(err(format!(
                        "'{t}': write force:COLUMN>THRESHOLD (or <), e.g. force:FP2.ForY>20N"
                    )));
                }
            };
            let column = rest[..k].trim();
            if column.is_empty() {
                return Err(err(format!("'{t}': no force column named")));
            }
            let threshold_n = parse_quantity(&rest[k + 1..], Dimension::Force)
                .map_err(|e| err(format!("threshold: {e}")))?;
            let column = column.to_string();
            return Ok(if knee {
                HeelStrikeSpec::ForceKnee {
                    column,
                    threshold_n,
                    above,
                }
            } else {
                HeelStrikeSpec::Force {
                    column,
                    threshold_n,
                    above,
                }
            });
        }
        if let Some(rest) = t.strip_prefix("times:") {
            let (hs, to) = match rest.split_once(';') {
                Some((a, b)) => {
                    let b = b.trim();
                    let b = b
                        .strip_prefix("toe-off:")
                        .or_else(|| b.strip_prefix("toe_off:"))
                        .ok_or_else(|| err(format!("'{b}': after ';' write toe-off:t1,t2,..")))?;
                    (a, Some(b))
                }
                None => (rest, None),
            };
            let list = |s: &str| {
                let v = parse_list(s, Dimension::Time).map_err(|e| err(e.to_string()))?;
                if v.windows(2).any(|w| w[1] <= w[0]) {
                    return Err(err(format!("times '{s}' must increase")));
                }
                Ok(v)
            };
            let heel_strikes = list(hs)?;
            let toe_offs = match to {
                Some(s) => list(s)?,
                None => Vec::new(),
            };
            return Ok(HeelStrikeSpec::Times {
                heel_strikes,
                toe_offs,
            });
        }
        Err(err(format!("'{t}' is not a method; {usage}")))
    }
}

/// Heel strikes and toe-offs of one side, in time order.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct GaitEvents {
    /// Heel strikes (s).
    pub heel_strikes: Vec<f64>,
    /// Toe-offs (s).
    pub toe_offs: Vec<f64>,
}

/// Contact phases from a force signal (see the module doc). `time_s` and `force_n` have equal
/// length; NaN force samples count as "not in contact" only if both neighbours are out of
/// contact, otherwise they keep the previous state.
pub fn force_events(time_s: &[f64], force_n: &[f64], threshold_n: f64, above: bool) -> GaitEvents {
    let n = force_n.len().min(time_s.len());
    if n == 0 {
        return GaitEvents::default();
    }
    let mut contact: Vec<bool> = Vec::with_capacity(n);
    for &f in &force_n[..n] {
        let c = if f.is_finite() {
            if above {
                f > threshold_n
            } else {
                f < threshold_n
            }
        } else {
            contact.last().copied().unwrap_or(false)
        };
        contact.push(c);
    }
    let dt = if n > 1 {
        (time_s[n - 1] - time_s[0]) / (n - 1) as f64
    } else {
        1.0
    };
    let min_len = ((MIN_PHASE_S / dt).ceil() as usize).max(1);
    // Merge phases shorter than min_len into their neighbours (interior runs only).
    let mut runs: Vec<(bool, usize, usize)> = Vec::new();
    for (k, &c) in contact.iter().enumerate() {
        match runs.last_mut() {
            Some(r) if r.0 == c => r.2 = k + 1,
            _ => runs.push((c, k, k + 1)),
        }
    }
    let mut changed = true;
    while changed {
        changed = false;
        for i in 1..runs.len().saturating_sub(1) {
            if runs[i].2 - runs[i].1 < min_len {
                let (prev_state, start) = (runs[i - 1].0, runs[i - 1].1);
                let end = runs[i + 1].2;
                runs.splice(i - 1..=i + 1, [(prev_state, start, end)]);
                changed = true;
                break;
            }
        }
    }
    let mut ev = GaitEvents::default();
    for w in runs.windows(2) {
        let (a, b) = (w[0], w[1]);
        if !a.0 && b.0 {
            ev.heel_strikes.push(time_s[b.1]);
        } else if a.0 && !b.0 {
            ev.toe_offs.push(time_s[b.1]);
        }
    }
    ev
}

/// Indices of strict maxima of `s` within ±`half` samples (window cut at the ends; the first
/// and last sample excluded). NaN samples are never extrema and a NaN in the window prevents
/// one (the neighbourhood is unknown).
pub fn strict_maxima(s: &[f64], half: usize) -> Vec<usize> {
    let n = s.len();
    let mut out = Vec::new();
    if n < 3 {
        return out;
    }
    for i in 1..n - 1 {
        let v = s[i];
        if !v.is_finite() {
            continue;
        }
        let lo = i.saturating_sub(half);
        let hi = (i + half).min(n - 1);
        let is_max = (lo..=hi).all(|j| j == i || s[j] < v);
        if is_max {
            out.push(i);
        }
    }
    out
}

/// Zeni 2008 events for one side from forward coordinates (same unit for all three).
pub fn zeni_events(time_s: &[f64], heel_x: &[f64], toe_x: &[f64], pelvis_x: &[f64]) -> GaitEvents {
    let heel: Vec<f64> = heel_x.iter().zip(pelvis_x).map(|(h, p)| h - p).collect();
    let toe: Vec<f64> = toe_x.iter().zip(pelvis_x).map(|(t, p)| -(t - p)).collect();
    GaitEvents {
        heel_strikes: strict_maxima(&heel, ZENI_HALF_WINDOW)
            .into_iter()
            .map(|k| time_s[k])
            .collect(),
        toe_offs: strict_maxima(&toe, ZENI_HALF_WINDOW)
            .into_iter()
            .map(|k| time_s[k])
            .collect(),
    }
}

/// The swing level of a knee record: [`KNEE_SWING_FRACTION`] of its finite values' range (NaN
/// for none).
fn swing_level(v: &[f64]) -> f64 {
    let (lo, hi) = v
        .iter()
        .filter(|x| x.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    lo + KNEE_SWING_FRACTION * (hi - lo)
}

/// Heel strikes from the knee flexion angle alone (see the module doc): the terminal-swing
/// knee-extension minimum after each swing; before the record's first swing, the last but one
/// window minimum (the last is mid-stance's), if there are two. `knee` in any angle unit
/// (flexion positive), one value per time stamp.
pub fn knee_events(time_s: &[f64], knee: &[f64]) -> GaitEvents {
    let n = time_s.len().min(knee.len());
    let mut ev = GaitEvents::default();
    if n < 3 {
        return ev;
    }
    let dt = (time_s[n - 1] - time_s[0]) / (n - 1) as f64;
    let h = ((KNEE_MIN_HALF_WINDOW_S / dt).ceil() as usize).max(1);
    let level = swing_level(&knee[..n]);
    let above = |k: usize| knee[k].is_finite() && knee[k] > level;
    // Window minima below the swing level whose whole window lies in the record.
    let minima: Vec<usize> = (h..n.saturating_sub(h))
        .filter(|&k| {
            let v = knee[k];
            v.is_finite()
                && v < level
                && (k - h..=k + h).all(|j| {
                    j == k || knee[j].is_nan() || (j < k && knee[j] > v) || (j > k && knee[j] >= v)
                })
        })
        .collect();
    // Swings: runs of samples above the swing level, as (start, end) with end exclusive.
    let mut swings: Vec<(usize, usize)> = Vec::new();
    for k in (0..n).filter(|&k| above(k)) {
        match swings.last_mut() {
            Some(s) if s.1 == k => s.1 = k + 1,
            _ => swings.push((k, k + 1)),
        }
    }
    let Some(&(first_start, _)) = swings.first() else {
        return ev;
    };
    let before: Vec<usize> = minima
        .iter()
        .copied()
        .filter(|&k| k < first_start)
        .collect();
    if before.len() >= 2 {
        ev.heel_strikes.push(time_s[before[before.len() - 2]]);
    }
    for (j, &(_, end)) in swings.iter().enumerate() {
        let next = swings.get(j + 1).map_or(n, |s| s.0);
        if let Some(&k) = minima.iter().find(|&&k| k >= end && k < next) {
            ev.heel_strikes.push(time_s[k]);
        }
    }
    ev
}

/// The heel strikes the force plates did not see, found from the knee angle matched to the
/// plate strikes `anchors` (see the module doc), in time order, without the anchors. Each
/// anchor's template searches forward up to the next anchor, the first one also backward to the
/// record's start; a stride found lies within `min_stride_s`–`max_stride_s`. `knee` in any angle
/// unit, one value per (uniform) time stamp.
pub fn knee_matched_strikes(
    time_s: &[f64],
    knee: &[f64],
    anchors: &[f64],
    min_stride_s: f64,
    max_stride_s: f64,
) -> Vec<f64> {
    let n = time_s.len().min(knee.len());
    let mut out = Vec::new();
    if n < 3 {
        return out;
    }
    let m = Matcher {
        t: &time_s[..n],
        q: &knee[..n],
        dt: (time_s[n - 1] - time_s[0]) / (n - 1) as f64,
        level: swing_level(&knee[..n]),
        stride: (min_stride_s, max_stride_s),
    };
    for (j, &a) in anchors.iter().enumerate() {
        let Some(template) = m.template(a) else {
            continue;
        };
        let limit = anchors.get(j + 1).copied().unwrap_or(f64::INFINITY);
        let mut cur = a;
        while let Some(next) = m.next(&template, a, cur, 1.0) {
            if next >= limit - 0.5 * min_stride_s {
                break;
            }
            out.push(next);
            cur = next;
        }
        if j == 0 {
            let mut cur = a;
            while let Some(prev) = m.next(&template, a, cur, -1.0) {
                out.push(prev);
                cur = prev;
            }
        }
    }
    out.sort_by(f64::total_cmp);
    out
}

/// The record [`knee_matched_strikes`] searches.
struct Matcher<'a> {
    t: &'a [f64],
    q: &'a [f64],
    dt: f64,
    /// The swing level ([`KNEE_SWING_FRACTION`] of the knee range).
    level: f64,
    stride: (f64, f64),
}

impl Matcher<'_> {
    /// Indices of the samples within [`KNEE_TEMPLATE_S`] of `anchor` (at least 3, all finite).
    fn template(&self, anchor: f64) -> Option<Vec<usize>> {
        let (before, after) = KNEE_TEMPLATE_S;
        let w: Vec<usize> = (0..self.t.len())
            .filter(|&i| self.t[i] >= anchor - before - 1e-9 && self.t[i] <= anchor + after + 1e-9)
            .collect();
        (w.len() >= 3 && w.iter().all(|&i| self.q[i].is_finite())).then_some(w)
    }

    /// Sample index nearest time `t`.
    fn index(&self, t: f64) -> isize {
        ((t - self.t[0]) / self.dt).round() as isize
    }

    /// Upward crossings of the swing level strictly between sample indices `a` < `b`.
    fn swings_between(&self, a: isize, b: isize) -> usize {
        let (a, b) = (a.max(0) as usize, (b.max(0) as usize).min(self.t.len()));
        (a + 1..b)
            .filter(|&k| self.q[k] > self.level && self.q[k - 1] <= self.level)
            .count()
    }

    /// Squared mismatch of the template shifted by `k` samples, if it fits in the record.
    fn cost(&self, w: &[usize], k: isize) -> Option<f64> {
        let mut c = 0.0;
        for &i in w {
            let j = i as isize + k;
            let v = *self.q.get(usize::try_from(j).ok()?)?;
            if !v.is_finite() {
                return None;
            }
            c += (v - self.q[i]).powi(2);
        }
        Some(c)
    }

    /// The strike one stride from `cur` in direction `dir` (+1 later, −1 earlier): the best
    /// shift of the template of `anchor` with exactly one swing between `cur` and it.
    fn next(&self, w: &[usize], anchor: f64, cur: f64, dir: f64) -> Option<f64> {
        let (lo, hi) = self.stride;
        let k_cur = ((cur - anchor) / self.dt).round() as isize;
        let k_lo = (lo / self.dt).ceil() as isize;
        let k_hi = (hi / self.dt).floor() as isize;
        let i_cur = self.index(cur);
        let mut costs: Vec<(isize, f64)> = Vec::new();
        for step in k_lo..=k_hi {
            let k = k_cur + if dir > 0.0 { step } else { -step };
            let i = self.index(anchor) + k;
            let swings = if dir > 0.0 {
                self.swings_between(i_cur, i)
            } else {
                self.swings_between(i, i_cur)
            };
            if swings > 1 {
                break;
            }
            if swings == 1 {
                if let Some(c) = self.cost(w, k) {
                    costs.push((k, c));
                }
            }
        }
        costs.sort_by_key(|c| c.0);
        let b = (0..costs.len()).min_by(|&x, &y| costs[x].1.total_cmp(&costs[y].1))?;
        // The minimum must have a fitted neighbour on both sides (else it may lie beyond).
        let (l, r) = (costs.get(b.checked_sub(1)?)?, costs.get(b + 1)?);
        let (k, c) = costs[b];
        if l.0 != k - 1 || r.0 != k + 1 {
            return None;
        }
        let den = l.1 - 2.0 * c + r.1;
        let delta = if den > 0.0 {
            (0.5 * (l.1 - r.1) / den).clamp(-0.5, 0.5)
        } else {
            0.0
        };
        Some(anchor + (k as f64 + delta) * self.dt)
    }
}

/// The stored events of `side` (events without a side count for every side).
pub fn stored_events(events: &[super::Event], side: Side) -> GaitEvents {
    let mut ev = GaitEvents::default();
    for e in events {
        if e.side.is_some_and(|s| s != side) {
            continue;
        }
        match e.kind {
            EventKind::HeelStrike => ev.heel_strikes.push(e.time_s),
            EventKind::ToeOff => ev.toe_offs.push(e.time_s),
        }
    }
    ev
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spec_parses_every_form() {
        let s: HeelStrikeSpec = "force:FP2.ForY>20N".parse().unwrap();
        assert_eq!(
            s,
            HeelStrikeSpec::Force {
                column: "FP2.ForY".into(),
                threshold_n: 20.0,
                above: true
            }
        );
        let s: HeelStrikeSpec = "force:Fz1<-0.02 kN".parse().unwrap();
        assert!(
            matches!(s, HeelStrikeSpec::Force { threshold_n, above: false, .. } if (threshold_n + 20.0).abs() < 1e-12)
        );
        let s: HeelStrikeSpec = "times:7.21,8.41 s,9600ms;toe-off:7.99".parse().unwrap();
        assert_eq!(
            s,
            HeelStrikeSpec::Times {
                heel_strikes: vec![7.21, 8.41, 9.6],
                toe_offs: vec![7.99]
            }
        );
        assert_eq!(
            "kinematic".parse::<HeelStrikeSpec>().unwrap(),
            HeelStrikeSpec::Kinematic
        );
        assert_eq!(
            "events".parse::<HeelStrikeSpec>().unwrap(),
            HeelStrikeSpec::Stored
        );
        for bad in [
            "force:Fz",
            "force:>20N",
            "force:Fz>20 deg",
            "times:2,1",
            "times:",
            "zeni",
            "times:1,2;3",
        ] {
            let e = bad.parse::<HeelStrikeSpec>().unwrap_err();
            assert!(e.to_string().starts_with("heel_strike: "), "{bad}: {e}");
        }
    }

    #[test]
    fn force_threshold_with_noise() {
        // 100 Hz: swing 0..0.2 s, stance 0.2..0.8 s with one noisy dip, swing after.
        let t: Vec<f64> = (0..120).map(|k| k as f64 * 0.01).collect();
        let mut f: Vec<f64> = t
            .iter()
            .map(|&t| if (0.2..0.8).contains(&t) { 600.0 } else { 1.0 })
            .collect();
        f[50] = 5.0; // a 10 ms dip below threshold inside stance
        f[95] = 30.0; // a 10 ms spike in swing
        let ev = force_events(&t, &f, 20.0, true);
        assert_eq!(ev.heel_strikes.len(), 1);
        assert!((ev.heel_strikes[0] - 0.2).abs() < 1e-12);
        assert_eq!(ev.toe_offs.len(), 1);
        assert!((ev.toe_offs[0] - 0.8).abs() < 1e-12);
        // Starting in contact: no heel strike at sample 0.
        let ev = force_events(&t[20..], &f[20..], 20.0, true);
        assert!(ev.heel_strikes.is_empty());
        // Negative force convention.
        let g: Vec<f64> = f.iter().map(|v| -v).collect();
        let ev = force_events(&t, &g, -20.0, false);
        assert!((ev.heel_strikes[0] - 0.2).abs() < 1e-12);
    }

    #[test]
    fn strict_maxima_excludes_ends_and_ties() {
        let s = [5.0, 1.0, 2.0, 3.0, 2.0, 1.0, 1.0, 4.0, 4.0, 0.0, 9.0];
        assert_eq!(strict_maxima(&s, 2), vec![3]);
        assert_eq!(strict_maxima(&s, 1), vec![3]);
    }
}
