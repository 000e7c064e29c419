//! `chain export-mjcf`, `knee export-mjcf` and the `.sto` files of `leg simulate --out`: bad
//! models and flags exit 2 naming the field; the storage files read back through limbkit's own
//! `.mot/.sto` reader to exactly the values of the run's trace (`trace.csv`, written by another
//! path: the CSV table).

mod common;

use common::{limbkit, stderr, stdout, tmp};
use limbkit::gait::read::{ReadOptions, mot};

fn assert_input_error(args: &[&str], names: &[&str]) {
    let o = limbkit(args);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
    let e = stderr(&o);
    for n in names {
        assert!(e.contains(n), "{args:?}: stderr does not name {n}: {e}");
    }
}

#[test]
fn export_mjcf_writes_every_joint_and_motor() {
    let puma = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/mujoco/data/puma560_physical.toml"
    );
    let o = limbkit(&["chain", "export-mjcf", "--model", puma]);
    assert!(o.status.success(), "{}", stderr(&o));
    let xml = stdout(&o);
    assert_eq!(xml.matches("<joint ").count(), 6);
    assert_eq!(xml.matches("<motor ").count(), 6);
    assert!(xml.contains("angle=\"radian\""));
    // Puma 560's link 1 has inertia but no mass: padded, and said so.
    assert!(xml.contains("padded"), "{xml}");
    // Corke's own link 3 is no rigid body: refused, naming it.
    assert_input_error(
        &["chain", "export-mjcf", "--model", "builtin:puma560"],
        &["joint3", "inertia"],
    );
}

#[test]
fn malformed_models_exit_2_naming_the_field() {
    let dir = tmp("export", "models");
    std::fs::create_dir_all(&dir).unwrap();
    // A rigid body's principal moments meet A + B >= C; these do not.
    let urdf = dir.join("bad_inertia.urdf");
    std::fs::write(
        &urdf,
        r#"<robot name="r"><link name="base"/>
<link name="l1"><inertial><origin xyz="0 0 0"/><mass value="1"/>
<inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
<joint name="shoulder" type="revolute"><parent link="base"/><child link="l1"/>
<axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
<link name="l2"><inertial><origin xyz="0 0 0"/><mass value="1"/>
<inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.5"/></inertial></link>
<joint name="hinge" type="revolute"><parent link="l1"/><child link="l2"/>
<origin xyz="0.3 0 0"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"#,
    )
    .unwrap();
    assert_input_error(
        &["chain", "export-mjcf", "--model", urdf.to_str().unwrap()],
        &["hinge", "inertia", "triangle"],
    );
    // A DH joint without its type.
    let toml = dir.join("incomplete.toml");
    let builtin = limbkit(&[
        "chain",
        "show",
        "--model",
        "builtin:prosthesis3",
        "--print-model",
    ]);
    let text = stdout(&builtin).replacen("type = \"revolute\"", "", 1);
    std::fs::write(&toml, text).unwrap();
    assert_input_error(
        &["chain", "export-mjcf", "--model", toml.to_str().unwrap()],
        &["type"],
    );
    // A URDF that is not XML.
    let broken = dir.join("broken.urdf");
    std::fs::write(&broken, "<robot name=\"r\"><link name=\"base\">").unwrap();
    assert_input_error(
        &["chain", "export-mjcf", "--model", broken.to_str().unwrap()],
        &["URDF"],
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_motor_flags_exit_2_naming_the_flag() {
    let m = "maxon_ec4pole30_305014";
    assert_input_error(
        &[
            "chain",
            "export-mjcf",
            "--motor",
            "no_such_motor",
            "--ratio",
            "10",
        ],
        &["no_such_motor"],
    );
    assert_input_error(
        &["chain", "export-mjcf", "--motor", m, "--ratio", "-10"],
        &["ratio", "positive"],
    );
    assert_input_error(
        &["chain", "export-mjcf", "--motor", m, "--ratio", "ten"],
        &["--ratio", "ten"],
    );
    assert_input_error(
        &[
            "chain",
            "export-mjcf",
            "--motor",
            &format!("{m},{m}"),
            "--ratio",
            "10",
        ],
        &["motor", "one per joint"],
    );
    // --motor without --ratio: clap's usage error, also 2.
    assert_input_error(&["chain", "export-mjcf", "--motor", m], &["--ratio"]);
}

#[test]
fn knee_export_refuses_a_bad_study_file() {
    let dir = tmp("export", "knee");
    std::fs::create_dir_all(&dir).unwrap();
    let study = dir.join("bad.toml");
    std::fs::write(&study, "[fourbar]\nbranch = \"sideways\"\n").unwrap();
    assert_input_error(
        &["knee", "export-mjcf", study.to_str().unwrap()],
        &["branch"],
    );
    assert_input_error(
        &["knee", "export-mjcf", "--motor", "no_such_motor"],
        &["no_such_motor"],
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// The `.sto` files of `leg simulate --out` follow OpenSim's header and read back through
/// limbkit's reader to the trace's values (`trace.csv`, parsed here as plain CSV).
#[test]
fn leg_simulate_sto_reads_back_to_the_trace() {
    let dir = tmp("export", "leg-sto");
    let o = limbkit(&["leg", "simulate", "--out", dir.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let trace = std::fs::read_to_string(dir.join("trace.csv")).unwrap();
    let mut lines = trace.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    let csv_col = |name: &str| -> Vec<f64> {
        let k = header.iter().position(|h| *h == name).unwrap();
        rows.iter().map(|r| r[k]).collect()
    };
    for (file, column, csv_name, unit) in [
        ("angles.sto", "joint2", "joint2_theta_rad", "rad"),
        ("angles.sto", "joint1_desired", "joint1_theta_d_rad", "rad"),
        ("torques.sto", "joint3_moment", "joint3_torque_nm", "N m"),
        ("torques.sto", "joint1_load_moment", "joint1_load_nm", "N m"),
        ("motors.sto", "joint2_current", "joint2_current_a", "rad"),
        ("motors.sto", "joint3_voltage", "joint3_voltage_v", "rad"),
    ] {
        let bytes = std::fs::read(dir.join(file)).unwrap();
        let text = String::from_utf8(bytes.clone()).unwrap();
        let head: Vec<&str> = text.lines().take(6).collect();
        assert_eq!(head[1], "version=1", "{file}");
        assert_eq!(head[2], format!("nRows={}", rows.len()), "{file}");
        let ncols = text.lines().nth(6).unwrap().split('\t').count();
        assert_eq!(head[3], format!("nColumns={ncols}"), "{file}");
        assert_eq!(head[4], "inDegrees=no", "{file}");
        assert_eq!(head[5], "endheader", "{file}");
        let rec = mot::read(&bytes, file, &ReadOptions::default()).unwrap();
        assert_eq!(rec.time_s, csv_col("t_s"), "{file}: time");
        let ch = rec
            .channel(column)
            .unwrap_or_else(|| panic!("{file}: {column}"));
        assert_eq!(ch.values, csv_col(csv_name), "{file}: {column}");
        assert_eq!(ch.unit.as_deref(), Some(unit), "{file}: {column}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The `.sto` files of `knee study --out` read back through limbkit's reader to the drive
/// cycle the same run prints as JSON (`drive.cycle`: degrees and rpm there, SI in the files).
#[test]
fn knee_study_sto_reads_back_to_the_drive_cycle() {
    let dir = tmp("export", "knee-sto");
    let o = limbkit(&[
        "knee",
        "study",
        "--out",
        dir.to_str().unwrap(),
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let doc: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let cycle = doc["drive"]["cycle"].as_array().unwrap();
    let t_cycle = doc["gait"]["cycle_time_s"].as_f64().unwrap();
    let field = |k: &str| -> Vec<f64> { cycle.iter().map(|r| r[k].as_f64().unwrap()).collect() };
    // serde_json's default float parser may be 1 ulp off the shortest round-trip text the
    // JSON holds, so the comparison allows a few ulps (the files themselves are exact: see
    // leg_simulate_sto_reads_back_to_the_trace).
    let close = |a: &[f64], b: &[f64]| {
        assert_eq!(a.len(), b.len());
        for (x, y) in a.iter().zip(b) {
            assert!(
                (x - y).abs() <= 4.0 * f64::EPSILON * x.abs().max(y.abs()),
                "{x} vs {y}"
            );
        }
    };
    let read = |file: &str| {
        let bytes = std::fs::read(dir.join(file)).unwrap();
        mot::read(&bytes, file, &ReadOptions::default()).unwrap()
    };
    let angles = read("angles.sto");
    let t: Vec<f64> = field("phase_pct")
        .iter()
        .map(|p| p / 100.0 * t_cycle)
        .collect();
    // Times agree to rounding (the reader and the JSON take different paths to them).
    assert_eq!(angles.time_s.len(), t.len());
    for (a, b) in angles.time_s.iter().zip(&t) {
        assert!((a - b).abs() <= 1e-12, "{a} vs {b}");
    }
    let deg = |v: Vec<f64>| -> Vec<f64> { v.into_iter().map(f64::to_radians).collect() };
    close(
        &angles.channel("knee_angle").unwrap().values,
        &deg(field("knee_deg")),
    );
    close(
        &angles.channel("crank_angle").unwrap().values,
        &field("crank_rad"),
    );
    let torques = read("torques.sto");
    let ch = torques.channel("motor_torque").unwrap();
    close(&ch.values, &field("motor_torque_nm"));
    assert_eq!(ch.unit.as_deref(), Some("N m"));
    let motors = read("motors.sto");
    close(
        &motors.channel("motor_current").unwrap().values,
        &field("current_a"),
    );
    let _ = std::fs::remove_dir_all(&dir);
}
