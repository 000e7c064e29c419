//! The pipeline on one side of a recording, [`analyze`], or of several trials of one walker,
//! [`analyze_trials`], as a list of named steps (see [`super`] for what each does), per trial:
//! joint series → signals with derivatives → heel strikes and toe-offs → strides; then over
//! the strides of every trial: mean ± SD curves (seed000.fig6) → design targets. No equation of
//! the seed papers is implemented here.

use super::curves::{self, StrideFigures};
use super::heel_strikes;
use super::series::{JointSeries, joint_series};
use super::strides::{self, Signal, Split};
use super::{AnalysisOptions, GaitSummary};
use crate::gait::angles::HipReference;
use crate::gait::error::GaitError;
use crate::gait::events::HeelStrikeSpec;
use crate::gait::filter;
use crate::gait::recording::{Joint, Recording, Trial};

/// Runs the gait pipeline (see the module doc of [`super`]) on one side of `rec`.
///
/// # Errors
/// [`GaitError`] for missing, ambiguous or badly-united columns, a malformed option, no way to
/// find heel strikes, or fewer than `min_strides` strides passing every check.
pub fn analyze(rec: &Recording, opts: &AnalysisOptions) -> Result<GaitSummary, GaitError> {
    run(&[(rec, None)], &rec.source, opts)
}

/// Runs the gait pipeline on one side of each of `trials` (one walker, the same columns in
/// every trial) and summarises the strides of all of them together: mean ± SD over every
/// included stride, whichever trial it comes from. A trial's force recording, if any, is where
/// the `heel_strike` option's force column is looked up. `source` names the whole.
///
/// # Errors
/// As [`analyze`], for any trial; [`GaitError::MissingColumn`] if a trial lacks a signal the
/// first one has (or has one more); [`GaitError::TooFewStrides`] counts the strides of all.
pub fn analyze_trials(
    trials: &[Trial],
    source: &str,
    opts: &AnalysisOptions,
) -> Result<GaitSummary, GaitError> {
    let refs: Vec<(&Recording, Option<&Recording>)> = trials
        .iter()
        .map(|t| (&t.recording, t.forces.as_ref()))
        .collect();
    run(&refs, source, opts)
}

/// Steps 1–5a of one trial: its signals, events and strides.
struct TrialPart {
    signals: Vec<Signal>,
    split: Split,
    heel_strikes: Vec<f64>,
    toe_offs: Vec<f64>,
    method: HeelStrikeSpec,
    channels: Vec<(String, String)>,
    hip_reference: Option<HipReference>,
    warnings: Vec<String>,
}

fn run(
    trials: &[(&Recording, Option<&Recording>)],
    source: &str,
    opts: &AnalysisOptions,
) -> Result<GaitSummary, GaitError> {
    if !(2..=crate::limits::MAX_STRIDE_POINTS).contains(&opts.n_points) {
        return Err(GaitError::option(
            "points",
            format!(
                "{}: a normalised stride needs 2 to {} points",
                opts.n_points,
                crate::limits::thousands(crate::limits::MAX_STRIDE_POINTS as u64)
            ),
        ));
    }
    let Some(&(first_rec, _)) = trials.first() else {
        return Err(GaitError::TooFewStrides {
            found: 0,
            needed: opts.min_strides.max(1),
            detail: "no trial given".into(),
        });
    };
    let mut parts = Vec::with_capacity(trials.len());
    for &(rec, forces) in trials {
        parts.push(trial(rec, forces, opts)?);
    }
    let several = parts.len() > 1;
    let keys = |p: &TrialPart| p.signals.iter().map(|s| s.key.clone()).collect::<Vec<_>>();
    for (p, &(rec, _)) in parts.iter().zip(trials).skip(1) {
        if keys(p) != keys(&parts[0]) {
            return Err(GaitError::MissingColumn {
                source_name: rec.source.clone(),
                column: keys(&parts[0]).join(", "),
                wanted: format!(
                    "the signals of the first trial ({}), to average strides over trials; this one has {}",
                    first_rec.source,
                    keys(p).join(", ")
                ),
                available: rec.column_list(),
            });
        }
    }

    // The strides of every trial together.
    let mut all = Split {
        strides: Vec::new(),
        excluded: Vec::new(),
        normalized: vec![Vec::new(); parts[0].signals.len()],
    };
    let (mut hs, mut to) = (Vec::new(), Vec::new());
    // Each warning once, with the trials it is about.
    let mut noted: Vec<(String, Vec<&str>)> = Vec::new();
    for (ti, (p, &(rec, _))) in parts.iter_mut().zip(trials).enumerate() {
        for mut s in p.split.strides.drain(..) {
            s.trial = ti;
            all.strides.push(s);
        }
        all.excluded.append(&mut p.split.excluded);
        for (a, b) in all.normalized.iter_mut().zip(p.split.normalized.drain(..)) {
            a.extend(b);
        }
        hs.extend_from_slice(&p.heel_strikes);
        to.extend_from_slice(&p.toe_offs);
        for w in p.warnings.drain(..) {
            match noted.iter_mut().find(|(x, _)| *x == w) {
                Some((_, of)) => of.push(&rec.source),
                None => noted.push((w, vec![&rec.source])),
            }
        }
    }
    let mut warnings: Vec<String> = noted
        .into_iter()
        .map(|(w, of)| match (several, of.len() == trials.len()) {
            (false, _) => w,
            (true, true) => format!("{w} (each of the {} trials)", of.len()),
            (true, false) => format!("{w} ({})", of.join(", ")),
        })
        .collect();
    let first = &parts[0];
    if all.strides.len() < opts.min_strides.max(1) {
        return Err(strides::too_few(&all, opts, &first.method, &hs));
    }

    // 5b. Mean ± SD curves over all strides, the figures and the design targets.
    let curves = curves::mean_curves(&first.signals, &all.normalized, opts.n_points);
    let figures = StrideFigures::of(&all.strides);
    let design_targets = curves::design_targets(
        source,
        opts.side,
        &curves,
        &all.strides,
        &first.channels,
        figures.duration.0,
    );
    if all.strides.len() < 2 {
        warnings.push("one stride: no SD between strides".into());
    }
    Ok(GaitSummary {
        source: source.to_string(),
        trials: trials.iter().map(|(r, _)| r.source.clone()).collect(),
        side: opts.side,
        sample_rate_hz: Some(first_rec.rate_hz),
        lowpass_hz: opts.lowpass.map(|l| l.cutoff_hz),
        max_gap_s: opts.bounds.max_gap_s,
        heel_strike_method: first.method.describe(),
        channels: first.channels.clone(),
        hip_reference: first.hip_reference,
        heel_strikes_s: hs,
        toe_offs_s: to,
        n_strides: all.strides.len(),
        strides: all.strides,
        excluded_strides: all.excluded,
        knee_rom_mean_deg: Some(figures.knee_rom.0).filter(|v| v.is_finite()),
        knee_rom_sd_deg: figures.knee_rom.1,
        peak_swing_knee_flexion_mean_deg: Some(figures.peak_swing.0).filter(|v| v.is_finite()),
        peak_swing_knee_flexion_sd_deg: figures.peak_swing.1,
        stride_duration_mean_s: figures.duration.0,
        stride_duration_sd_s: figures.duration.1,
        stance_mean_pct: figures.stance_mean_pct,
        curves,
        design_targets,
        warnings,
    })
}

/// Steps 1–5a on one trial: joint series, signals, events (heel strikes from `forces` when
/// the method names a force column and a force recording is given), strides.
fn trial(
    rec: &Recording,
    forces: Option<&Recording>,
    opts: &AnalysisOptions,
) -> Result<TrialPart, GaitError> {
    let side = opts.side;
    let JointSeries {
        angles: angle_sig,
        moments: moment_sig,
        channels,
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
            wanted: "the knee flexion angle: name it with `columns` knee=NAME[:unit] or give `markers` SPEC".into(),
            available: rec.column_list(),
        });
    };

    // 3. Signals with derivatives.
    let signals = signals(&angle_sig, &moment_sig, 1.0 / rec.rate_hz);

    // 4. Events.
    let method = heel_strikes::method(rec, opts)?;
    let ev = heel_strikes::detect(
        &heel_strikes::Sources {
            rec,
            forces,
            tracks: tracks.as_ref(),
            knee: &knee,
        },
        opts,
        &method,
        &mut warnings,
    )?;
    let hs = heel_strikes::within_recording(rec, &ev.heel_strikes, &mut warnings);
    let to = ev.toe_offs.clone();

    // 5a. Strides.
    let split = strides::split(
        &strides::Inputs {
            rec,
            bounds: &opts.bounds,
            n_points: opts.n_points,
            signals: &signals,
            knee: &knee,
            long_gaps: &long_gaps,
            toe_offs: &to,
        },
        &hs,
    );
    Ok(TrialPart {
        signals,
        split,
        heel_strikes: hs,
        toe_offs: to,
        method,
        channels,
        hip_reference,
        warnings,
    })
}

/// Step 3: the signals the strides are cut from, in output order (knee, hip, ankle; angle,
/// angular speed by central differences, moment), each with its output unit.
fn signals(
    angles: &[Option<Vec<f64>>; 3],
    moments: &[Option<Vec<f64>>; 3],
    dt: f64,
) -> Vec<Signal> {
    let mut signals: Vec<Signal> = Vec::new();
    let deg = 180.0 / std::f64::consts::PI;
    for joint in [Joint::Knee, Joint::Hip, Joint::Ankle] {
        let idx = match joint {
            Joint::Hip => 0,
            Joint::Knee => 1,
            Joint::Ankle => 2,
        };
        if let Some(a) = &angles[idx] {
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
        if let Some(m) = &moments[idx] {
            signals.push(Signal {
                key: format!("{}_moment", joint.name()),
                what: format!("{} moment", joint.name()),
                unit_out: "n_m_per_kg",
                to_out: 1.0,
                values: m.clone(),
            });
        }
    }
    signals
}
