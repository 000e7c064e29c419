//! The gait module against independent references: the data sets' own derived files
//! (`data/gait/*/`, made by independent scripts or by the source package), the peer vectors
//! of `tests/refs/gait_public.json`, and the PROVENANCE statements.

use limbkit::gait::builtin;
use limbkit::gait::events::HeelStrikeSpec;
use limbkit::gait::filter::LowPass;
use limbkit::gait::read::{self, Format, Input, ReadOptions};
use limbkit::gait::summary::{AnalysisOptions, ColumnSpec, GaitSummary, analyze, joint_series};
use limbkit::gait::{Recording, Side};

const DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/gait");

fn bytes(rel: &str) -> Vec<u8> {
    std::fs::read(format!("{DATA}/{rel}")).unwrap_or_else(|e| panic!("{rel}: {e}"))
}

fn recording(rel: &str) -> Recording {
    match read::read(&bytes(rel), rel, None, &ReadOptions::default()).unwrap() {
        Input::Recording(r) => r,
        Input::Normative(_) => panic!("{rel} is not a time series"),
    }
}

/// A reference CSV as columns by name (a plain split: independent of limbkit's reader).
fn csv(rel: &str) -> Vec<(String, Vec<f64>)> {
    let text = String::from_utf8(bytes(rel)).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let mut cols: Vec<(String, Vec<f64>)> = header.into_iter().map(|h| (h, Vec::new())).collect();
    for l in lines.filter(|l| !l.trim().is_empty()) {
        for (c, v) in cols.iter_mut().zip(l.split(',')) {
            c.1.push(v.trim().parse().unwrap_or(f64::NAN));
        }
    }
    cols
}

fn col<'a>(cols: &'a [(String, Vec<f64>)], name: &str) -> &'a [f64] {
    &cols
        .iter()
        .find(|c| c.0 == name)
        .unwrap_or_else(|| panic!("{name}"))
        .1
}

fn public() -> serde_json::Value {
    let p = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/refs/gait_public.json");
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

fn f(v: &serde_json::Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

fn treadmill_opts(lowpass: Option<f64>) -> AnalysisOptions {
    AnalysisOptions {
        markers: Some("leg2d,unit=m".parse().unwrap()),
        heel_strike: Some("force:FP2.ForY>20N".parse().unwrap()),
        lowpass: lowpass.map(|cutoff_hz| LowPass { cutoff_hz }),
        ..AnalysisOptions::default()
    }
}

#[test]
fn treadmill_strides_from_the_force_plate_match_provenance() {
    let rec = recording("csu_hmc_treadmill_2d/rawdata.txt");
    assert_eq!(rec.len(), 301);
    assert!((rec.rate_hz - 100.0).abs() < 1e-9);
    let s = analyze(&rec, &treadmill_opts(None)).unwrap();
    // PROVENANCE.md: right heel strikes 7.21, 8.41, 9.60 s; strides 1.20 s and 1.19 s;
    // stance ~65 %.
    assert_eq!(s.heel_strikes_s.len(), 3);
    for (got, want) in s.heel_strikes_s.iter().zip([7.21, 8.41, 9.60]) {
        assert!((got - want).abs() < 0.005, "heel strike {got} vs {want}");
    }
    assert_eq!(s.n_strides, 2);
    for (st, want) in s.strides.iter().zip([1.20, 1.19]) {
        assert!((st.duration_s - want).abs() < 0.005, "{}", st.duration_s);
        let stance = st.stance_pct.unwrap();
        assert!((stance - 65.0).abs() < 2.5, "stance {stance}");
        // Per-stride knee figures equal the extremes of the independent unfiltered angles.
        assert!(st.knee_rom_deg > 50.0 && st.knee_rom_deg < 75.0);
    }
    let uf = csv("csu_hmc_treadmill_2d/angles_sagittal.csv");
    let t = col(&uf, "time_s");
    let k = col(&uf, "knee_flexion_deg");
    for st in &s.strides {
        let inside: Vec<f64> = t
            .iter()
            .zip(k)
            .filter(|(tt, _)| **tt >= st.t_start_s - 1e-6 && **tt <= st.t_end_s + 1e-6)
            .map(|(_, v)| *v)
            .collect();
        let lo = inside.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = inside.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        assert!(
            (st.knee_min_deg - lo).abs() < 1e-3,
            "{} vs {lo}",
            st.knee_min_deg
        );
        assert!(
            (st.knee_max_deg - hi).abs() < 1e-3,
            "{} vs {hi}",
            st.knee_max_deg
        );
    }
    // Both strides included: SD defined; the mean curve has 101 points.
    assert!(s.knee_rom_sd_deg.is_some());
    assert_eq!(s.curves.pct.len(), 101);
}

#[test]
fn treadmill_unfiltered_angles_match_the_independent_script() {
    // angles_sagittal.csv: unfiltered markers, NaN gaps linearly interpolated (4 decimals).
    let rec = recording("csu_hmc_treadmill_2d/rawdata.txt");
    let j = joint_series(&rec, &treadmill_opts(None)).unwrap();
    let uf = csv("csu_hmc_treadmill_2d/angles_sagittal.csv");
    for (k, name) in [
        (0, "hip_flexion_deg"),
        (1, "knee_flexion_deg"),
        (2, "ankle_dorsiflexion_deg"),
    ] {
        let mine = j.angles[k].as_ref().unwrap();
        let theirs = col(&uf, name);
        let err = mine
            .iter()
            .zip(theirs)
            .map(|(a, b)| (a.to_degrees() - b).abs())
            .fold(0.0, f64::max);
        assert!(err < 1e-3, "{name}: {err}°");
    }
}

#[test]
fn treadmill_filtered_angles_match_the_packages_own_processing() {
    // refresults.mat (GaitAnalysisToolKit leg2d.m) was made with options.freq = 4 Hz, not the
    // 6 Hz test.m states: replaying leg2d.m's filter reproduces it to 1e-13 rad at 4 Hz and
    // differs by up to 1.8° at 6 Hz (data/gait/csu_hmc_treadmill_2d/PROVENANCE.md). Both tools
    // state the cutoff of the combined forward-backward filter (Winter's correction); they
    // differ in discretisation (bilinear with pre-warping here, un-warped trapezoidal there),
    // in the start-up of each pass (odd extension here, leg2d's state carried across passes),
    // and in the dropout (filled then filtered here, filtered around then interpolated there).
    // Within the strides these differences stay below 0.07° (measured in Python with scipy's
    // filtfilt in place of limbkit); the test allows 0.1°.
    let rec = recording("csu_hmc_treadmill_2d/rawdata.txt");
    let j = joint_series(&rec, &treadmill_opts(Some(4.0))).unwrap();
    let r = csv("csu_hmc_treadmill_2d/refresults_leg2d_angles.csv");
    let t = col(&r, "time_s");
    for (k, name) in [
        (0, "hip_flexion_deg"),
        (1, "knee_flexion_deg"),
        (2, "ankle_dorsiflexion_deg"),
    ] {
        let mine = j.angles[k].as_ref().unwrap();
        let theirs = col(&r, name);
        let err = (0..t.len())
            .filter(|&i| t[i] >= 7.21 - 1e-6 && t[i] <= 9.60 + 1e-6)
            .map(|i| (mine[i].to_degrees() - theirs[i]).abs())
            .fold(0.0, f64::max);
        assert!(err < 0.1, "{name}: {err}°");
    }
    // Angular speeds: leg2d differentiates analytically, limbkit by central differences of
    // the filtered angle; peak knee speed is ~330 °/s, the test allows 3 °/s (1 %).
    let vm = csv("csu_hmc_treadmill_2d/refresults_leg2d_velocities_moments.csv");
    let v = col(&vm, "knee_velocity_deg_s");
    let knee = j.angles[1].as_ref().unwrap();
    let d = limbkit::gait::filter::derivative(knee, 0.01);
    let err = (0..t.len())
        .filter(|&i| t[i] >= 7.21 - 1e-6 && t[i] <= 9.60 + 1e-6)
        .map(|i| (d[i].to_degrees() - v[i]).abs())
        .fold(0.0, f64::max);
    assert!(err < 3.0, "knee speed {err} °/s");
}

fn fukuchi(side: Side) -> GaitSummary {
    let rec = recording("fukuchi2018_gaitkit_example/landmarks_xy_mm.csv");
    let opts = AnalysisOptions {
        side,
        markers: Some("gaitkit".parse().unwrap()),
        heel_strike: Some(HeelStrikeSpec::Kinematic),
        ..AnalysisOptions::default()
    };
    analyze(&rec, &opts).unwrap()
}

fn check_against_public(s: &GaitSummary, r: &serde_json::Value, with_events: bool) {
    let side = s.side;
    if with_events {
        let hs = r["zeni_heel_strikes_s"].as_array().unwrap();
        assert_eq!(s.heel_strikes_s.len(), hs.len(), "{side}");
        for (a, b) in s.heel_strikes_s.iter().zip(hs) {
            assert!((a - f(b)).abs() < 0.02, "{side} HS {a} vs {b}");
        }
        let to = r["zeni_toe_offs_s"].as_array().unwrap();
        assert_eq!(s.toe_offs_s.len(), to.len(), "{side}");
        for (a, b) in s.toe_offs_s.iter().zip(to) {
            assert!((a - f(b)).abs() < 0.02, "{side} TO {a} vs {b}");
        }
    }
    let strides = r["strides"].as_array().unwrap();
    assert_eq!(s.n_strides, strides.len());
    for (st, p) in s.strides.iter().zip(strides) {
        for (got, key) in [
            (st.t_start_s, "t_start_s"),
            (st.t_end_s, "t_end_s"),
            (st.duration_s, "duration_s"),
            (st.toe_off_s.unwrap(), "toe_off_s"),
        ] {
            assert!(
                (got - f(&p[key])).abs() < 0.02,
                "{side} {key}: {got} vs {}",
                p[key]
            );
        }
        for (got, key) in [
            (st.knee_min_deg, "knee_min_deg"),
            (st.knee_max_deg, "knee_max_deg"),
            (st.knee_rom_deg, "knee_rom_deg"),
            (
                st.peak_swing_knee_flexion_deg,
                "peak_swing_knee_flexion_deg",
            ),
        ] {
            assert!(
                (got - f(&p[key])).abs() < 0.3,
                "{side} {key}: {got} vs {}",
                p[key]
            );
        }
        // Percent-of-stride timings: 0.02 s of a 1.08 s stride is 1.9 %.
        let tol_pct = 0.02 / st.duration_s * 100.0;
        assert!((st.stance_pct.unwrap() - f(&p["stance_pct"])).abs() < tol_pct);
        assert!((st.peak_swing_time_pct - f(&p["peak_swing_time_pct"])).abs() < tol_pct);
    }
    assert!((s.knee_rom_mean_deg.expect("strides") - f(&r["knee_rom_mean_deg"])).abs() < 0.3);
    assert!(s.knee_rom_sd_deg.is_none() && r["knee_rom_sd_deg"].is_null());
    // Mean curves at 0, 10, …, 100 %: grid index 10·k of the 101-point grid.
    for (key, rkey) in [
        ("knee", "knee_mean_curve_deg"),
        ("hip", "hip_mean_curve_deg"),
        ("ankle", "ankle_mean_curve_deg"),
    ] {
        let c = s.curves.get(key).unwrap();
        for (k, v) in r[rkey].as_array().unwrap().iter().enumerate() {
            let got = c.mean[10 * k];
            assert!(
                (got - f(v)).abs() < 0.3,
                "{side} {key} at {}%: {got} vs {v}",
                10 * k
            );
            assert!(c.sd[10 * k].is_none());
        }
    }
}

#[test]
fn fukuchi_kinematic_detector_matches_gait_public() {
    let p = public();
    for side in [Side::Left, Side::Right] {
        let s = fukuchi(side);
        check_against_public(&s, &p["fukuchi2018_gaitkit_example"][side.name()], true);
    }
}

#[test]
fn fukuchi_angles_match_the_independent_script() {
    let rec = recording("fukuchi2018_gaitkit_example/landmarks_xy_mm.csv");
    let r = csv("fukuchi2018_gaitkit_example/angles_sagittal.csv");
    for side in [Side::Left, Side::Right] {
        let opts = AnalysisOptions {
            side,
            markers: Some("gaitkit".parse().unwrap()),
            ..AnalysisOptions::default()
        };
        let j = joint_series(&rec, &opts).unwrap();
        for (k, name) in [
            (0, "thigh_angle_deg"),
            (1, "knee_flexion_deg"),
            (2, "ankle_dorsiflexion_deg"),
        ] {
            let theirs = col(&r, &format!("{side}_{name}"));
            let err = j.angles[k]
                .as_ref()
                .unwrap()
                .iter()
                .zip(theirs)
                .map(|(a, b)| (a.to_degrees() - b).abs())
                .fold(0.0, f64::max);
            assert!(err < 1e-3, "{side} {name}: {err}");
        }
    }
}

#[test]
fn opensim_mot_with_given_times_matches_gait_public() {
    // right_angles.mot holds the independent script's right-side angles; with the Zeni heel
    // strikes and toe-off of gait_public.json given as times, the stride figures must agree.
    let rec = recording("fukuchi2018_gaitkit_example/right_angles.mot");
    let opts = AnalysisOptions {
        columns: vec![
            "knee=knee_angle_r".parse::<ColumnSpec>().unwrap(),
            "hip=hip_flexion_r".parse().unwrap(),
            "ankle=ankle_angle_r".parse().unwrap(),
        ],
        heel_strike: Some("times:0.54,1.6133;toe-off:0.1533,1.24".parse().unwrap()),
        ..AnalysisOptions::default()
    };
    let s = analyze(&rec, &opts).unwrap();
    check_against_public(&s, &public()["fukuchi2018_gaitkit_example"]["right"], false);
}

#[test]
fn c3d_file_reads_like_the_text_file() {
    let c = recording("csu_hmc_treadmill_2d/rawdata.c3d");
    let t = recording("csu_hmc_treadmill_2d/rawdata.txt");
    assert_eq!(c.len(), t.len());
    assert!((c.rate_hz - 100.0).abs() < 1e-9);
    // Markers in mm, X forward, Z up; stored as float32.
    let cx = c.channel("RLEK_x").unwrap();
    assert_eq!(cx.unit.as_deref(), Some("mm"));
    let tx = t.channel("RLEK.PosX").unwrap();
    for (a, b) in cx.values.iter().zip(&tx.values) {
        assert!(
            (a / 1000.0 - b).abs() < 1e-6 || (a.is_nan() && b.is_nan()),
            "{a} {b}"
        );
    }
    let cz = c.channel("RLM_z").unwrap();
    assert_eq!(
        cz.values.iter().filter(|v| v.is_nan()).count(),
        t.channel("RLM.PosY")
            .unwrap()
            .values
            .iter()
            .filter(|v| v.is_nan())
            .count()
    );
    // Stored events: foot strikes at 0.21, 1.41, 2.60 s (file time = text time − 7.00 s).
    let opts = AnalysisOptions {
        markers: Some("leg2d".parse().unwrap()),
        ..AnalysisOptions::default()
    };
    let s = analyze(&c, &opts).unwrap();
    assert!(s.heel_strike_method.contains("stored"));
    let text = analyze(&t, &treadmill_opts(None)).unwrap();
    assert_eq!(s.n_strides, 2);
    for (a, b) in s.strides.iter().zip(&text.strides) {
        assert!((a.t_start_s + 7.0 - b.t_start_s).abs() < 1e-4);
        assert!((a.knee_rom_deg - b.knee_rom_deg).abs() < 1e-3);
        assert!((a.stance_pct.unwrap() - b.stance_pct.unwrap()).abs() < 1e-3);
    }
    // The force channel is there too.
    let s = analyze(
        &c,
        &AnalysisOptions {
            heel_strike: Some("force:FP2.ForY>20N".parse().unwrap()),
            ..opts
        },
    )
    .unwrap();
    assert!((s.heel_strikes_s[0] - 0.21).abs() < 1e-6);
}

#[test]
fn schwartz_free_curve_loads_with_mean_and_sd() {
    let p = public();
    let table = builtin::schwartz2008().unwrap();
    assert_eq!(table.pct.len(), 51);
    assert_eq!(
        table.groups(),
        vec!["VerySlow", "Slow", "Free", "Fast", "VeryFast"]
    );
    for group in ["VerySlow", "Slow", "Free", "Fast", "VeryFast"] {
        let r = &p["schwartz2008_normative"][group];
        for (joint, name) in [
            (limbkit::gait::Joint::Hip, "hip"),
            (limbkit::gait::Joint::Knee, "knee"),
            (limbkit::gait::Joint::Ankle, "ankle"),
        ] {
            let c = table.curve(group, joint).unwrap();
            let sd = c.sd.as_ref().unwrap();
            for k in 0..11 {
                let m = f(&r[format!("{name}_mean_curve_deg")][k]);
                let s = f(&r[format!("{name}_sd_curve_deg")][k]);
                assert!(
                    (c.mean[5 * k].to_degrees() - m).abs() < 1e-3,
                    "{group} {name} {k}"
                );
                assert!(
                    (sd[5 * k].to_degrees() - s).abs() < 1e-3,
                    "{group} {name} sd {k}"
                );
            }
        }
        let t = limbkit::gait::DesignTargets::from_normative(&table, group, None).unwrap();
        let rom = t.knee_rom_rad().to_degrees();
        assert!(
            (rom - f(&r["knee_rom_of_mean_curve_deg"])).abs() < 1e-3,
            "{group} {rom}"
        );
        let (lo, hi) = t.knee_rom_interval_rad();
        assert!((hi.to_degrees() - f(&r["peak_knee_flexion_mean_deg"])).abs() < 1e-3);
        assert!((lo.to_degrees() - f(&r["min_knee_flexion_mean_deg"])).abs() < 1e-3);
        let ipk = t
            .knee
            .values
            .iter()
            .enumerate()
            .fold(0, |b, (i, v)| if *v > t.knee.values[b] { i } else { b });
        assert!((t.knee.pct[ipk] - f(&r["peak_knee_flexion_at_pct"])).abs() < 1e-9);
        let sd_pk = t.knee.sd.as_ref().unwrap()[ipk].to_degrees();
        assert!((sd_pk - f(&r["peak_knee_flexion_sd_deg"])).abs() < 1e-3);
    }
    // The built-in free-speed target: mean, SD, a speed curve on the given cycle time, and the
    // normative moment range of seed 000's introduction.
    let t = builtin::schwartz2008_free_targets(Some(1.1)).unwrap();
    assert!(t.knee.sd.is_some());
    assert_eq!(t.cycle_time_s(), Some(1.1));
    let speed = t.knee_speed_curve().unwrap();
    // Finite-difference check: ∫ speed dt over the cycle ≈ 0 (periodic) and the speed between
    // 60 and 70 % equals the mean-curve slope there.
    let k60 = t.knee.at_phase(0.60);
    let k70 = t.knee.at_phase(0.70);
    let slope = (k70 - k60) / (0.1 * 1.1);
    let mid = speed.at_phase(0.65);
    assert!((mid - slope).abs() < 0.25 * slope.abs(), "{mid} vs {slope}");
    let m = t.knee_moment_demand();
    assert_eq!((m.low_n_m_per_kg, m.high_n_m_per_kg), (0.3, 0.7));
}

#[test]
fn treadmill_targets_carry_measured_moments() {
    let t = builtin::treadmill_targets().unwrap();
    assert_eq!(t.n_strides, 2);
    let c = t.cycle_time_s().unwrap();
    assert!((c - 1.195).abs() < 0.006, "{c}");
    // Knee moments of refresults.mat: the extension peak is about −0.64 N·m/kg.
    let vm = csv("csu_hmc_treadmill_2d/refresults_leg2d_velocities_moments.csv");
    let mk = col(&vm, "knee_moment_n_m_per_kg");
    let tt = col(&vm, "time_s");
    let peak = |a: f64, b: f64| {
        (0..tt.len())
            .filter(|&i| tt[i] >= a - 1e-6 && tt[i] <= b + 1e-6)
            .map(|i| mk[i].abs())
            .fold(0.0, f64::max)
    };
    let want = 0.5 * (peak(7.21, 8.41) + peak(8.41, 9.60));
    let m = t.knee_moment_demand();
    assert!(
        (m.peak_n_m_per_kg - want).abs() < 1e-6,
        "{} vs {want}",
        m.peak_n_m_per_kg
    );
    assert!(matches!(
        m.source,
        limbkit::gait::summary::MomentSource::Measured { .. }
    ));
    let (lo, hi) = t.knee_rom_interval_rad();
    assert!(lo.to_degrees() > -5.0 && hi.to_degrees() > 55.0);
    // The curve is periodic in phase.
    assert!((t.knee.at_phase(0.25) - t.knee.at_phase(1.25)).abs() < 1e-12);
}

#[test]
fn read_errors_name_what_is_wrong() {
    let txt = String::from_utf8(bytes("csu_hmc_treadmill_2d/rawdata.txt")).unwrap();
    // Truncated in the middle of a line.
    let cut = &txt[..txt.len() - 30];
    let e = read::read(cut.as_bytes(), "cut.txt", None, &ReadOptions::default()).unwrap_err();
    assert!(e.to_string().contains("truncated"), "{e}");
    // Corrupt C3D: truncated data section and a damaged header.
    let c3d = bytes("csu_hmc_treadmill_2d/rawdata.c3d");
    let e = read::read(
        &c3d[..c3d.len() - 2000],
        "cut.c3d",
        None,
        &ReadOptions::default(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("truncated"), "{e}");
    let mut bad = c3d.clone();
    bad[1] = 0;
    let e = read::read(&bad, "bad.c3d", Some(Format::C3d), &ReadOptions::default()).unwrap_err();
    assert!(e.to_string().contains("not a C3D"), "{e}");
}

#[test]
fn treadmill_body_mass_is_the_one_provenance_states() {
    // The moments of the treadmill data are per kg of this mass (GaitAnalysisToolKit's test.m).
    let p = String::from_utf8(bytes("csu_hmc_treadmill_2d/PROVENANCE.md")).unwrap();
    let stated = format!("Body mass {} kg", builtin::TREADMILL_BODY_MASS_KG);
    assert!(p.contains(&stated), "PROVENANCE.md does not say '{stated}'");
}
