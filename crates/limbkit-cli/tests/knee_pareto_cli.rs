//! End-to-end tests of `limbkit knee pareto`: the output files, a front point's study file
//! re-run to the front's objective values, JSON, and exit code 2 for a bad `[pareto]`.

use std::path::PathBuf;

mod common;
use common::limbkit;

fn tmp(tag: &str) -> PathBuf {
    let d = common::tmp("knee_pareto", tag);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The default study with a small budget, its `[pareto]` edited by `edit`.
fn small_study(dir: &std::path::Path, edit: impl Fn(String) -> String) -> PathBuf {
    let o = limbkit(&["knee", "study", "--print-default"]);
    assert!(o.status.success());
    let s = edit(
        String::from_utf8(o.stdout)
            .unwrap()
            .replace("generations = 100", "generations = 30")
            .replace("repeats = 10", "repeats = 2")
            .replace("population = 40", "population = 12")
            .replace(
                "generations = 30             # 40 x (1 + 100) = 4040 designs",
                "generations = 8 # small; was",
            )
            .replace("belt_ratios = [4, 6, 8, 10, 12]", "belt_ratios = [12]"),
    );
    let p = dir.join("small.toml");
    std::fs::write(&p, s).unwrap();
    p
}

#[test]
fn writes_the_front_and_its_points_rerun_to_the_same_objectives() {
    let dir = tmp("files");
    let study = small_study(&dir, |s| s);
    let out = dir.join("out");
    let o = limbkit(&[
        "knee",
        "pareto",
        study.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--force",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in [
        "front.csv",
        "evaluated.csv",
        "hypervolume.csv",
        "hypervolume.png",
        "scatter_energy_torque_utilisation.png",
        "scatter_energy_torque_utilisation.svg",
        "summary.json",
        "report.html",
        "studies/p01.toml",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let csv = std::fs::read_to_string(out.join("front.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let p01: Vec<&str> = csv.lines().nth(1).unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let energy: f64 = p01[col("energy_j")].parse().unwrap();
    let util: f64 = p01[col("torque_utilisation")].parse().unwrap();
    let o = limbkit(&[
        "knee",
        "pareto",
        out.join("studies/p01.toml").to_str().unwrap(),
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let f = &v["front"][0]["objectives"];
    assert_eq!(f[0].as_f64().unwrap(), energy);
    assert_eq!(f[1].as_f64().unwrap(), util);
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(html.contains("Hypervolume") && html.contains("p01"));
}

#[test]
fn bad_pareto_section_exits_2_naming_the_field() {
    let dir = tmp("bad");
    let study = small_study(&dir, |s| {
        s.replace(
            "objectives = [\"energy\", \"torque_utilisation\"]",
            "objectives = [\"energy\", \"comfort\"]",
        )
    });
    let o = limbkit(&["knee", "pareto", study.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("pareto.objectives[1]"));
}
