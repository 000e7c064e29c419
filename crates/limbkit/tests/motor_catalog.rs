//! The built-in motor catalog: every file loads, every value has a source, every catalog motor
//! passes its consistency checks (or says which values are missing), a motor whose Kt was taken
//! from a Kv in the wrong unit is flagged, seed 000's outrunner cannot be checked, and bad files
//! name the field and the line.

use std::f64::consts::PI;

use limbkit::actuator::catalog::{
    self, CATALOG_FILES, Check, ConsistencyStatus, Field, FindingStatus, MotorError, MotorSpec,
};

fn motor(id: &str) -> MotorSpec {
    catalog::by_name(id).unwrap_or_else(|e| panic!("{id}: {e}"))
}

fn text(id: &str) -> &'static str {
    CATALOG_FILES.iter().find(|(n, _)| *n == id).unwrap().1
}

#[test]
fn every_catalog_file_loads_with_a_source_for_every_value() {
    let all = catalog::catalog().unwrap();
    assert_eq!(all.len(), CATALOG_FILES.len());
    for (m, (name, _)) in all.iter().zip(CATALOG_FILES) {
        assert_eq!(m.id, name);
        assert!(
            !m.source.document.is_empty() && !m.source.edition.is_empty(),
            "{}",
            m.id
        );
        for v in m.values() {
            let src = m.source_of(v.field).unwrap();
            assert!(!src.is_empty(), "{} {}", m.id, v.field);
        }
    }
    // At least four real motors, each with Kt, R, voltage, continuous and stall torque.
    let full: Vec<_> = all
        .iter()
        .filter(|m| m.id.starts_with("maxon_"))
        .filter(|m| {
            m.missing(&[
                Field::NominalVoltage,
                Field::TorqueConstant,
                Field::SpeedConstant,
                Field::TerminalResistance,
                Field::StallTorque,
                Field::ContinuousTorque,
                Field::MaxWindingTemperature,
                Field::ThermalResistanceWindingHousing,
                Field::ThermalResistanceHousingAmbient,
            ])
            .is_empty()
        })
        .collect();
    assert!(full.len() >= 4, "{}", full.len());
}

#[test]
fn every_catalog_motor_passes_every_check_it_can_run() {
    for m in catalog::catalog().unwrap() {
        let c = m.consistency();
        if m.id == "ege_kucuk_2023_printed" {
            // Seed 001 Table 5 as printed: Kb = 11.8e-3 V·s/rad ≠ Km = 29.3e-3 N·m/A, so
            // Kt = 1/Kv fails by 29.3/11.8 − 1 = +148 % (ERRATA.md); nothing else can fail.
            let failed = c.failed();
            assert_eq!(failed.len(), 1, "{failed:#?}");
            assert_eq!(failed[0].check, Check::TorqueConstant);
            assert_eq!(c.status, ConsistencyStatus::Inconsistent);
            continue;
        }
        assert!(c.failed().is_empty(), "{}: {:#?}", m.id, c.failed());
        assert_ne!(c.status, ConsistencyStatus::Inconsistent, "{}", m.id);
        // Findings come in Check::ALL order (a check may give two, one per thermal node).
        let mut order: Vec<Check> = c.findings.iter().map(|f| f.check).collect();
        order.dedup();
        assert_eq!(order, Check::ALL.to_vec(), "{}", m.id);
    }
    // The EC-4pole 30 datasheets are complete: every check runs and passes.
    for id in ["maxon_ec4pole30_305014", "maxon_ec4pole30_305013"] {
        let c = motor(id).consistency();
        assert_eq!(
            c.status,
            ConsistencyStatus::Consistent,
            "{id}: {:#?}",
            c.findings
        );
        assert!(c.findings.iter().all(|f| f.status == FindingStatus::Pass));
    }
    // The EC 45 flat pages give no mass and no heat capacities: only the time-constant check
    // cannot run, and it says what it needs.
    for id in ["maxon_ec45flat_70w_24v", "maxon_ec45flat_50w_24v"] {
        let c = motor(id).consistency();
        for f in &c.findings {
            if f.check == Check::ThermalTimeConstant {
                assert_eq!(f.status, FindingStatus::CannotCheck, "{id}");
                assert!(f.missing.contains(&Field::Mass), "{id}: {:?}", f.missing);
            } else {
                assert_eq!(f.status, FindingStatus::Pass, "{id} {:?}", f.check);
            }
        }
    }
}

#[test]
fn kt_against_kv_by_hand() {
    // maxon 305014: Kt = 20.6 mN·m/A, Kv = 465 rpm/V → 1/Kv = 60/(2π·465) = 20.5363 mN·m/A.
    let c = motor("maxon_ec4pole30_305014").consistency();
    let f = c
        .findings
        .iter()
        .find(|f| f.check == Check::TorqueConstant)
        .unwrap();
    let reference = 60.0 / (2.0 * PI * 465.0);
    assert!((f.reference.as_ref().unwrap().si - reference).abs() < 1e-12);
    let rel = (0.0206 - reference) / reference;
    assert!((f.relative_difference.unwrap() - rel).abs() < 1e-12);
    assert!((rel - 0.0031).abs() < 1e-4, "{rel}");
    // Stall torque: Kt·V/R = 0.0206 × 36 / 0.21 = 3.5314 N·m against 3.52 N·m printed.
    let s = c
        .findings
        .iter()
        .find(|f| f.check == Check::StallTorque)
        .unwrap();
    assert!((s.reference.as_ref().unwrap().si - 0.0206 * 36.0 / 0.21).abs() < 1e-12);
    // No-load speed: Kv·(V − I0·R) = 465 rpm/V × (36 − 0.482 × 0.21) V = 16 693.9 rpm.
    let n = c
        .findings
        .iter()
        .find(|f| f.check == Check::NoLoadSpeed)
        .unwrap();
    let want = 465.0 * (36.0 - 0.482 * 0.21);
    assert!((n.reference.as_ref().unwrap().value - want).abs() < 1e-9);
    // Continuous loss: 5.06² × 0.21 × (1 + 0.00393 × 130) W against 130/(0.21 + 7.4) W.
    let l = c
        .findings
        .iter()
        .find(|f| f.check == Check::ContinuousLoss)
        .unwrap();
    let loss = 5.06f64.powi(2) * 0.21 * (1.0 + 0.00393 * 130.0);
    assert!((l.value.as_ref().unwrap().si - loss).abs() < 1e-9);
    assert!((l.reference.as_ref().unwrap().si - 130.0 / 7.61).abs() < 1e-9);
}

#[test]
fn kt_taken_from_a_kv_in_the_wrong_unit_is_flagged() {
    // A Kv of 465 read as rad/(s·V) instead of rpm/V gives Kt = 1/465 = 2.15 mN·m/A.
    let good = text("maxon_ec4pole30_305014");
    let bad = good.replace(
        "torque_constant = \"20.6 mN m/A\"",
        "torque_constant = \"2.15 mN m/A\"",
    );
    assert_ne!(good, bad);
    let m = MotorSpec::from_toml(&bad, "wrong_kv.toml").unwrap();
    let c = m.consistency();
    assert_eq!(c.status, ConsistencyStatus::Inconsistent);
    let f = c
        .findings
        .iter()
        .find(|f| f.check == Check::TorqueConstant)
        .unwrap();
    assert_eq!(f.status, FindingStatus::Fail);
    assert!(
        f.relative_difference.unwrap() < -0.85,
        "{:?}",
        f.relative_difference
    );
    // The stall torque computed with the wrong Kt fails too.
    let s = c
        .findings
        .iter()
        .find(|f| f.check == Check::StallTorque)
        .unwrap();
    assert_eq!(s.status, FindingStatus::Fail);
}

#[test]
fn seed_000_outrunner_cannot_be_checked_and_says_why() {
    let m = motor("al_kouzbary_2022_outrunner");
    // Independent check against the paper's text (seed 000, Section 3: "the motor maximum
    // output torque is 0.94 N.m").
    assert!((m.get(Field::PeakTorque).unwrap() - 0.94).abs() < 1e-12);
    assert_eq!(m.values().len(), 1);
    let c = m.consistency();
    assert_eq!(c.status, ConsistencyStatus::Incomplete);
    for f in &c.findings {
        assert_eq!(f.status, FindingStatus::CannotCheck, "{:?}", f.check);
        assert!(f.summary().starts_with("cannot check: "), "{}", f.summary());
        assert!(!f.missing.is_empty());
    }
    let stall = c
        .findings
        .iter()
        .find(|f| f.check == Check::StallTorque)
        .unwrap();
    assert!(stall.missing.contains(&Field::StallTorque));
    assert!(stall.missing.contains(&Field::NominalVoltage));
}

#[test]
fn per_value_sources_override_the_file_source() {
    let m = motor("dephy_actpack41_direct_drive");
    let t = m.source_of(Field::MaxWindingTemperature).unwrap();
    assert!(t.contains("opensourceleg"), "{t}");
    let k = m.source_of(Field::TorqueConstant).unwrap();
    assert!(k.contains("Dephy ActPack 4.1 datasheet"), "{k}");
    assert!((m.get(Field::MaxWindingTemperature).unwrap() - 383.15).abs() < 1e-9);
    // Kt × peak current = 0.140 × 22 = 3.08 N·m is the torque limit (no peak torque printed).
    assert!((m.torque_limit().unwrap() - 3.08).abs() < 1e-12);
}

fn head(values: &str) -> String {
    format!(
        "name = \"x\"\nkind = \"brushed\"\n[source]\ndocument = \"d\"\nedition = \"e\"\n[values]\n{values}"
    )
}

fn value_error(text: &str) -> (String, Option<usize>, String) {
    match MotorSpec::from_toml(text, "bad.toml").unwrap_err() {
        e @ MotorError::Value { .. } => {
            assert!(e.is_input_error());
            let msg = e.to_string();
            let MotorError::Value { line, error, .. } = e else {
                unreachable!()
            };
            (error.field, line, msg)
        }
        e => panic!("expected a value error, got {e}"),
    }
}

#[test]
fn out_of_range_values_name_the_field_and_the_line() {
    let (field, line, msg) = value_error(&head(
        "nominal_voltage = \"24 V\"\nterminal_resistance = \"-0.3 ohm\"\n",
    ));
    assert_eq!(field, "values.terminal_resistance");
    assert_eq!(line, Some(8));
    assert!(msg.starts_with("bad.toml:8: "), "{msg}");
    let (field, _, _) = value_error(&head("torque_constant = \"0 mN m/A\"\n"));
    assert_eq!(field, "values.torque_constant");
    let (field, line, msg) = value_error(&head("max_winding_temperature = \"20 °C\"\n"));
    assert_eq!(field, "values.max_winding_temperature");
    assert_eq!(line, Some(7));
    assert!(msg.contains("25 °C"), "{msg}");
    let (field, _, _) = value_error(&head(
        "continuous_torque = \"2 N m\"\nstall_torque = \"1 N m\"\n",
    ));
    assert_eq!(field, "values.continuous_torque");
}

#[test]
fn malformed_files_name_the_key_and_the_line() {
    let e =
        MotorSpec::from_toml(&head("terminal_resistnce = \"0.3 ohm\"\n"), "bad.toml").unwrap_err();
    let MotorError::File(f) = &e else {
        panic!("{e}")
    };
    assert_eq!(f.line, Some(7), "{e}");
    assert!(f.message.contains("terminal_resistnce"), "{e}");
    let e =
        MotorSpec::from_toml(&head("terminal_resistance = \"0.3 kg\"\n"), "bad.toml").unwrap_err();
    let MotorError::File(f) = &e else {
        panic!("{e}")
    };
    assert_eq!(f.key.as_deref(), Some("values.terminal_resistance"), "{e}");
    assert!(
        e.to_string().contains("mass") && e.to_string().contains("resistance"),
        "{e}"
    );
    let e = MotorSpec::from_toml(
        &head("mass = { value = \"300 g\", sauce = \"x\" }\n"),
        "bad.toml",
    )
    .unwrap_err();
    assert!(e.to_string().contains("sauce"), "{e}");
    assert!(e.is_input_error());
    let e = MotorSpec::from_toml("name = \"x\"\nkind = \"steam\"\n", "bad.toml").unwrap_err();
    assert!(e.to_string().contains("kind"), "{e}");
}

#[test]
fn unknown_names_list_the_catalog() {
    let e = catalog::by_name("maxon_ec90").unwrap_err();
    assert!(e.is_input_error());
    assert!(e.to_string().contains("maxon_ec4pole30_305014"), "{e}");
    assert_eq!(
        catalog::by_name("MAXON-EC4POLE30-305014").unwrap().id,
        "maxon_ec4pole30_305014"
    );
}

#[test]
fn json_lists_every_value_with_unit_si_and_source() {
    let m = motor("maxon_ec4pole30_305014");
    let j = serde_json::to_value(&m).unwrap();
    let values = j["values"].as_array().unwrap();
    assert_eq!(values.len(), m.values().len());
    let kt = values
        .iter()
        .find(|v| v["field"] == "torque_constant")
        .unwrap();
    assert_eq!(kt["unit"], "mN m/A");
    assert!((kt["value"].as_f64().unwrap() - 20.6).abs() < 1e-9);
    assert!((kt["si"].as_f64().unwrap() - 0.0206).abs() < 1e-12);
    assert!(kt["source"].as_str().unwrap().contains("March 2021"));
    let t = values
        .iter()
        .find(|v| v["field"] == "max_winding_temperature")
        .unwrap();
    assert!((t["value"].as_f64().unwrap() - 155.0).abs() < 1e-9);
    assert_eq!(t["si_unit"], "K");
    let c = serde_json::to_value(m.consistency()).unwrap();
    assert_eq!(c["status"], "consistent");
    assert_eq!(c["findings"][0]["check"], "torque_constant");
}
