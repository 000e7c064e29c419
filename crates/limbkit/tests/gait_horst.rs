//! The built-in Horst et al. 2019 subject-S01 data (`data/gait/horst2019_s01/`, OpenSim IK + ID
//! of 18 overground trials) against independent values: the trials' files read by a plain
//! split here (not limbkit's reader), the right heel strikes of `Gait_cycle_bounds.csv`
//! (Zeni 2008 marker events of the source repository, trials 0002 and 0003), the subject's
//! mass in `Gait_subject_info_S01.csv`, and the PROVENANCE statements.

use limbkit::gait::builtin::{self, HORST2019_S01_BODY_MASS_KG, HORST2019_S01_TRIALS};
use limbkit::gait::events::{self, HeelStrikeSpec};
use limbkit::gait::summary::{AnalysisOptions, GaitSummary, analyze_trials};
use limbkit::gait::{GaitFiles, GaitOptions, NamedBytes, Trial};

const DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/gait/horst2019_s01");

fn text(rel: &str) -> String {
    std::fs::read_to_string(format!("{DATA}/{rel}")).unwrap_or_else(|e| panic!("{rel}: {e}"))
}

/// Time and the one data column of a shipped OpenSim file, by a plain split after `endheader`.
fn series(text: &str) -> (Vec<f64>, Vec<f64>) {
    let body = text.split("endheader").nth(1).expect("endheader");
    let mut t = Vec::new();
    let mut x = Vec::new();
    for l in body.lines().skip(2).filter(|l| !l.trim().is_empty()) {
        let v: Vec<f64> = l.split_whitespace().map(|c| c.parse().unwrap()).collect();
        t.push(v[0]);
        x.push(v[1]);
    }
    (t, x)
}

/// The first sample above 20 N after one at or below it (the right foot's plate, y up).
fn plate_strike(trial: usize) -> f64 {
    let (t, f) = series(HORST2019_S01_TRIALS[trial].forces);
    (1..t.len())
        .find(|&k| f[k] > 20.0 && f[k - 1] <= 20.0)
        .map(|k| t[k])
        .expect("a plate strike")
}

/// `Gait_cycle_bounds.csv`: (HS1r, HS2r) of a trial, on the source's time axis.
fn bounds(trial: &str) -> (f64, f64) {
    let csv = text("Gait_cycle_bounds.csv");
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let row: Vec<&str> = lines
        .map(|l| l.split(',').collect::<Vec<_>>())
        .find(|r| r[0] == trial)
        .unwrap_or_else(|| panic!("{trial}"));
    let at = |name: &str| {
        row[header.iter().position(|h| *h == name).unwrap()]
            .parse()
            .unwrap()
    };
    (at("HS1r"), at("HS2r"))
}

fn summary() -> GaitSummary {
    builtin::horst2019_s01_summary().unwrap()
}

#[test]
fn eighteen_trials_give_eighteen_strides() {
    let s = summary();
    assert_eq!(s.trials.len(), 18);
    assert_eq!(s.n_strides, 18, "excluded: {:?}", s.excluded_strides);
    let mut per_trial = [0usize; 18];
    for st in &s.strides {
        per_trial[st.trial] += 1;
    }
    assert_eq!(per_trial, [1; 18], "one right stride per trial");
    // The cycle time is the mean stride, carried into the design targets.
    let mean = s.strides.iter().map(|x| x.duration_s).sum::<f64>() / 18.0;
    assert!((s.stride_duration_mean_s - mean).abs() < 1e-12);
    assert_eq!(
        s.design_targets.cycle_time_s(),
        Some(s.stride_duration_mean_s)
    );
    assert!(s.stride_duration_sd_s.is_some());
    // Every stride starts at its trial's plate strike, found here by a plain scan.
    for st in &s.strides {
        let hs = plate_strike(st.trial);
        assert!(
            (st.t_start_s - hs).abs() < 1e-9,
            "{}: {} vs {hs}",
            s.trials[st.trial],
            st.t_start_s
        );
    }
}

#[test]
fn heel_strikes_against_the_gait_cycle_bounds() {
    // Gait_cycle_bounds.csv holds Zeni 2008 events (heel marker − sacrum marker maxima) of the
    // source repository, on a time axis of N samples from 0 to N/250 s (N = the trial's rows):
    // t_csv = frame · N / (250 · (N − 1)). Converted back, they fall on whole frames.
    let s = summary();
    for (trial, name, rows) in [(0, "S01_0002_Gait", 330.0), (1, "S01_0003_Gait", 314.0)] {
        let (t, _) = series(HORST2019_S01_TRIALS[trial].ik);
        assert_eq!(t.len() as f64, rows);
        let (hs1, hs2) = bounds(name);
        let to_frame = |v: f64| v * 250.0 * (rows - 1.0) / rows;
        let (f1, f2) = (to_frame(hs1), to_frame(hs2));
        assert!(
            (f1 - f1.round()).abs() < 1e-6 && (f2 - f2.round()).abs() < 1e-6,
            "{f1} {f2}"
        );
        let (z1, z2) = (f1.round() / 250.0, f2.round() / 250.0);
        let st = s.strides.iter().find(|x| x.trial == trial).unwrap();
        // The stride's duration matches the marker events' within 6 ms: the events are whole
        // frames (±2 ms each, so ±4 ms on their difference), the knee match its own sub-frame
        // estimate.
        assert!(
            ((st.t_end_s - st.t_start_s) - (z2 - z1)).abs() < 0.006,
            "{name}: {} vs {}",
            st.t_end_s - st.t_start_s,
            z2 - z1
        );
        // The plate strike comes 20–35 ms after the marker event (Zeni's heel maximum precedes
        // the contact), and the strike the knee angle finds keeps that offset within 6 ms.
        let lag1 = st.t_start_s - z1;
        let lag2 = st.t_end_s - z2;
        assert!((0.020..0.035).contains(&lag1), "{name}: {lag1}");
        assert!((lag2 - lag1).abs() < 0.006, "{name}: {lag1} {lag2}");
    }
    // The plate strikes found by the independent script on the original files (PROVENANCE.md).
    assert!((plate_strike(0) - 0.094).abs() < 1e-9);
    assert!((plate_strike(1) - 0.049).abs() < 1e-9);
}

#[test]
fn knee_range_of_the_mean_curve() {
    let s = summary();
    let k = s.curves.get("knee").unwrap();
    let lo = k.mean.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = k.mean.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    // PROVENANCE.md: about 8° to 54° over a stride.
    assert!(
        (6.5..9.5).contains(&lo) && (52.0..56.0).contains(&hi),
        "{lo}–{hi}"
    );
    // By hand: the mean over the trials of each file's largest knee flexion (the swing peak;
    // each trial holds one swing). The mean curve's peak cannot exceed it, and the phase
    // jitter of the peaks between strides lowers it by little.
    let peaks: Vec<f64> = HORST2019_S01_TRIALS
        .iter()
        .map(|t| series(t.ik).1.into_iter().fold(f64::NEG_INFINITY, f64::max))
        .collect();
    let mean_peak = peaks.iter().sum::<f64>() / peaks.len() as f64;
    assert!(
        hi <= mean_peak + 1e-9 && hi > mean_peak - 1.5,
        "{hi} vs {mean_peak}"
    );
    // Trials 0002 and 0003 by hand: their peaks (54.01°, 53.97°) bracket the mean peak.
    assert!(
        (peaks[0] - 54.006).abs() < 0.01 && (peaks[1] - 53.97).abs() < 0.01,
        "{peaks:?}"
    );
    // The SD is the spread between strides (sample SD) and is known at every point.
    assert!(k.sd.iter().all(|d| d.is_some_and(|v| v > 0.0 && v < 6.0)));
}

#[test]
fn loading_response_extensor_moment_is_negative_and_about_one_n_m_per_kg() {
    let s = summary();
    let m = s.curves.get("knee_moment").unwrap();
    // Loading response (0–20 % of the cycle): an extensor moment, negative in limbkit's sign
    // (flexion +), as the treadmill built-in's.
    let lr = |v: &[f64]| v[..=20].iter().copied().fold(f64::INFINITY, f64::min);
    let horst = lr(&m.mean);
    let tm = builtin::treadmill_summary().unwrap();
    let tread = lr(&tm.curves.get("knee_moment").unwrap().mean);
    assert!(horst < -0.8 && tread < -0.4, "{horst} {tread}");
    // By hand, trials 0002 and 0003: the most negative knee_angle_r_moment over each stride,
    // from the ID file, ÷ 68.9 kg (−79.86 N·m → −1.159; −71.69 N·m → −1.041 N·m/kg).
    for trial in [0, 1] {
        let st = s.strides.iter().find(|x| x.trial == trial).unwrap();
        let (t, mo) = series(HORST2019_S01_TRIALS[trial].id);
        let hand = (0..t.len())
            .filter(|&i| t[i] >= st.t_start_s - 1e-9 && t[i] <= st.t_end_s + 1e-9)
            .map(|i| mo[i])
            .fold(f64::INFINITY, f64::min)
            / 68.9;
        let got = st.knee_moment_min_n_m_per_kg.unwrap();
        assert!((got - hand).abs() < 1e-12, "{got} vs {hand}");
    }
    // The design demand: the mean of the per-stride peaks |M|, about 1.0 N·m/kg
    // (PROVENANCE.md), measured.
    let d = s.design_targets.knee_moment_demand();
    assert!(
        (0.9..1.1).contains(&d.peak_n_m_per_kg),
        "{}",
        d.peak_n_m_per_kg
    );
    assert!(
        d.source.describe().contains("18 strides"),
        "{}",
        d.source.describe()
    );
}

#[test]
fn mean_of_the_per_trial_curves_is_the_mean_over_strides() {
    // Each trial alone (one stride: its own curve), then the mean and sample SD of those 18
    // curves by hand: the same as the summary over all strides.
    let trials = builtin::horst2019_s01().unwrap();
    let opts = builtin::horst2019_s01_options();
    let each: Vec<GaitSummary> = trials
        .iter()
        .map(|t| analyze_trials(std::slice::from_ref(t), "one", &opts).unwrap())
        .collect();
    let all = summary();
    for key in ["knee", "knee_speed", "knee_moment"] {
        let c = all.curves.get(key).unwrap();
        for i in (0..c.mean.len()).step_by(7) {
            let v: Vec<f64> = each
                .iter()
                .map(|s| s.curves.get(key).unwrap().mean[i])
                .collect();
            let n = v.len() as f64;
            let mean = v.iter().sum::<f64>() / n;
            let sd = (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
            assert!((c.mean[i] - mean).abs() < 1e-9, "{key}[{i}]");
            assert!((c.sd[i].unwrap() - sd).abs() < 1e-9, "{key}[{i}]");
        }
    }
}

#[test]
fn the_knee_minimum_comes_before_the_plate_strike() {
    // The knee-only detector (events::knee_events) against the plate: its strike before each
    // trial's plate strike leads it by tens of ms (the figures the events module states).
    let trials = builtin::horst2019_s01().unwrap();
    let mut lags = Vec::new();
    for (j, t) in trials.iter().enumerate() {
        let r = &t.recording;
        let knee = &r.channel("knee_angle_r").unwrap().values;
        let ev = events::knee_events(&r.time_s, knee);
        let hs = plate_strike(j);
        if let Some(k) = ev
            .heel_strikes
            .iter()
            .rev()
            .find(|&&k| k <= hs && k > hs - 0.1)
        {
            lags.push(hs - k);
        }
    }
    // 13 of the 18 records start early enough to hold it; 9–61 ms, mean 36 ms.
    assert_eq!(lags.len(), 13, "{lags:?}");
    let (lo, hi) = lags
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &x| (a.min(x), b.max(x)));
    let mean = lags.iter().sum::<f64>() / lags.len() as f64;
    assert!(
        (lo - 0.009).abs() < 1e-6 && (hi - 0.061).abs() < 1e-6,
        "{lags:?}"
    );
    assert!((mean - 0.036).abs() < 0.001, "{mean}");
}

#[test]
fn a_trial_through_summarize_files_is_the_built_in_stride() {
    // The shipped trial 0002 as a user's OpenSim pair + force file, with the options a study
    // file would give: the same stride as the built-in's.
    let t = &HORST2019_S01_TRIALS[0];
    let options = GaitOptions {
        columns: vec![
            "knee=knee_angle_r".parse().unwrap(),
            "knee_moment=knee_angle_r_moment".parse().unwrap(),
        ],
        heel_strike: Some("force:ground_force_1_v_2>20N+knee".parse().unwrap()),
        subject_mass: Some(limbkit::units::Mass::from_si(HORST2019_S01_BODY_MASS_KG)),
        ..GaitOptions::default()
    };
    let files = |id: &'static str| GaitFiles {
        file: NamedBytes {
            name: "S01_0002_IK.mot",
            bytes: t.ik.as_bytes(),
        },
        moment_file: Some(NamedBytes {
            name: "x_ID.sto",
            bytes: id.as_bytes(),
        }),
        force_file: Some(NamedBytes {
            name: "S01_0002_Gait_forces.sto",
            bytes: t.forces.as_bytes(),
        }),
    };
    let s = limbkit::gait::summarize_files(&files(t.id), &options).unwrap();
    let b = summary();
    assert_eq!(s.n_strides, 1);
    assert_eq!(s.strides[0].t_start_s, b.strides[0].t_start_s);
    assert_eq!(s.strides[0].t_end_s, b.strides[0].t_end_s);
    // The moment file of another trial is on another time base: refused, naming the field.
    let e =
        limbkit::gait::summarize_files(&files(HORST2019_S01_TRIALS[1].id), &options).unwrap_err();
    assert_eq!(e.field(), Some("moment_file"), "{e}");
    assert!(e.to_string().contains("time base"), "{e}");
    // Without the subject's mass the N·m moments cannot be made per kg.
    let e = limbkit::gait::summarize_files(
        &files(t.id),
        &GaitOptions {
            subject_mass: None,
            ..options.clone()
        },
    )
    .unwrap_err();
    assert_eq!(e.field(), Some("subject_mass"), "{e}");
    // The plate alone sees one right strike per trial: no stride.
    let e = limbkit::gait::summarize_files(
        &files(t.id),
        &GaitOptions {
            heel_strike: Some("force:ground_force_1_v_2>20N".parse().unwrap()),
            ..options
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("too few strides"), "{e}");
}

#[test]
fn the_trials_and_mass_are_the_ones_provenance_states() {
    let info = text("Gait_subject_info_S01.csv");
    assert!(info.lines().nth(1).unwrap().contains(";68,9;"), "{info}");
    assert_eq!(HORST2019_S01_BODY_MASS_KG, 68.9);
    let p = text("PROVENANCE.md");
    assert!(
        p.contains("68.9 kg") && p.contains("Apache"),
        "PROVENANCE.md"
    );
    // The options the built-in uses: the right foot's plate, its knee angle and moment.
    let o: AnalysisOptions = builtin::horst2019_s01_options();
    assert!(matches!(
        o.heel_strike,
        Some(HeelStrikeSpec::ForceKnee { ref column, .. }) if column == "ground_force_1_v_2"
    ));
    let trials: Vec<Trial> = builtin::horst2019_s01().unwrap();
    assert!(trials.iter().all(|t| t.forces.is_some()));
}
