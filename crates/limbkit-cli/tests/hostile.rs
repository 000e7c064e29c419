//! The catalog of hostile inputs of issue 19, generated here and run against the built binary.
//!
//! Every case is built by this file (study files, gait tables, URDF, mutated C3D headers) in a
//! scratch directory and run under `ulimit -v` (2 GiB of address space) with a 10 s deadline.
//! Each must exit 2 (bad input) naming the culprit field, or 0 where the input is valid, and
//! print no `inf`, `NaN` or `null` result. Then the output-directory cases: two concurrent
//! runs on one `--out` without `--force` (50 times, exactly one success each), `--force` over
//! an input, a symlinked `--out`, a full disk and a closed stdout.

mod common;

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

use common::tmp;

/// Address-space limit of every run (KiB): 2 GiB.
const MEMORY_KIB: u64 = 2 * 1024 * 1024;
/// Deadline of every run.
const DEADLINE: Duration = Duration::from_secs(10);

/// `limbkit args…` under the memory limit, stdout and stderr captured.
fn spawn(args: &[String], stdout: Stdio) -> Child {
    Command::new("sh")
        .arg("-c")
        .arg(format!("ulimit -v {MEMORY_KIB} && exec \"$0\" \"$@\""))
        .arg(env!("CARGO_BIN_EXE_limbkit"))
        .args(args)
        .stdin(Stdio::null())
        .stdout(stdout)
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn limbkit")
}

/// Waits for `child` at most [`DEADLINE`] (killing it then); returns its output and the time.
fn finish(mut child: Child) -> (Output, Duration) {
    let t0 = Instant::now();
    // Read the pipes on threads so a chatty child cannot block on a full pipe.
    let out = child.stdout.take().map(|mut s| {
        std::thread::spawn(move || {
            let mut v = Vec::new();
            let _ = s.read_to_end(&mut v);
            v
        })
    });
    let mut err = child.stderr.take().expect("stderr piped");
    let err = std::thread::spawn(move || {
        let mut v = Vec::new();
        let _ = err.read_to_end(&mut v);
        v
    });
    let status = loop {
        if let Some(s) = child.try_wait().expect("wait") {
            break s;
        }
        if t0.elapsed() > DEADLINE {
            let _ = child.kill();
            break child.wait().expect("wait after kill");
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    let elapsed = t0.elapsed();
    let stdout = out
        .map(|h| h.join().unwrap_or_default())
        .unwrap_or_default();
    let stderr = err.join().unwrap_or_default();
    (
        Output {
            status,
            stdout,
            stderr,
        },
        elapsed,
    )
}

/// One hostile input: the arguments, the exit code it must give, and the text its message
/// must contain (the field, flag or file location it names).
struct Case {
    name: &'static str,
    args: Vec<String>,
    code: i32,
    names: &'static str,
}

fn case(name: &'static str, args: &[&str], code: i32, names: &'static str) -> Case {
    Case {
        name,
        args: args.iter().map(|s| s.to_string()).collect(),
        code,
        names,
    }
}

/// Runs `c` and returns what is wrong with it, if anything.
fn check(c: &Case) -> Option<String> {
    let (o, t) = finish(spawn(&c.args, Stdio::piped()));
    let out = String::from_utf8_lossy(&o.stdout);
    let err = String::from_utf8_lossy(&o.stderr);
    let mut wrong = Vec::new();
    if t > DEADLINE {
        wrong.push(format!("took more than {DEADLINE:?}"));
    }
    if o.status.code() != Some(c.code) {
        wrong.push(format!("exit {:?}, expected {}", o.status.code(), c.code));
    }
    if !err.contains(c.names) && !out.contains(c.names) {
        wrong.push(format!("message does not name {:?}", c.names));
    }
    if err.contains("internal error") || err.contains("panicked") {
        wrong.push("panicked".into());
    }
    let bad_number = out
        .split(|ch: char| !ch.is_ascii_alphanumeric())
        .any(|w| matches!(w, "inf" | "NaN" | "nan" | "null" | "Infinity"));
    if bad_number {
        wrong.push("prints inf, NaN or null".into());
    }
    (!wrong.is_empty()).then(|| {
        format!(
            "{}: {} [{:.2} s]\n  args: {:?}\n  stderr: {}",
            c.name,
            wrong.join("; "),
            t.as_secs_f64(),
            c.args,
            err.chars().take(400).collect::<String>()
        )
    })
}

/// The built-in study file of `command` (`battery`, `knee`, `leg simulate`, …).
fn default_study(command: &[&str]) -> String {
    let mut args: Vec<String> = command.iter().map(|s| s.to_string()).collect();
    args.push("--print-default".into());
    let (o, _) = finish(spawn(&args, Stdio::piped()));
    assert!(o.status.success(), "{command:?} --print-default");
    String::from_utf8(o.stdout).expect("UTF-8 study")
}

/// `text` with `from` replaced by `to`, which must occur.
fn edit(text: &str, from: &str, to: &str) -> String {
    assert!(text.contains(from), "{from:?} not in the study");
    text.replacen(from, to, 1)
}

/// Writes `bytes` to `dir/name` and returns the path as text.
fn put(dir: &Path, name: &str, bytes: impl AsRef<[u8]>) -> String {
    let p = dir.join(name);
    std::fs::write(&p, bytes).expect("write case file");
    p.display().to_string()
}

const C3D: &[u8] = include_bytes!("../../../fuzz/seeds/c3d_reader/rawdata.c3d");

/// The seed C3D (Intel, 6 points, 1 analog channel, frames 1–301 at 100 Hz, 2 parameter
/// blocks from block 2, data from block 4) with `f` applied.
fn c3d_with(f: impl Fn(&mut Vec<u8>)) -> Vec<u8> {
    let mut b = C3D.to_vec();
    f(&mut b);
    b
}

fn word(b: &mut [u8], word: usize, v: u16) {
    b[2 * (word - 1)..2 * word].copy_from_slice(&v.to_le_bytes());
}

fn rate(b: &mut [u8], v: f32) {
    b[20..24].copy_from_slice(&v.to_le_bytes());
}

/// A URDF serial chain of `n` links joined by fixed joints.
fn long_urdf(n: usize) -> String {
    let mut s = String::from("<robot name=\"long\">\n");
    for k in 0..n {
        s.push_str(&format!("<link name=\"l{k}\"/>\n"));
        if k > 0 {
            s.push_str(&format!(
                "<joint name=\"j{k}\" type=\"fixed\"><parent link=\"l{}\"/><child link=\"l{k}\"/></joint>\n",
                k - 1
            ));
        }
    }
    s.push_str("</robot>\n");
    s
}

fn files_cases(d: &Path) -> Vec<Case> {
    let mut v = Vec::new();
    let normative = |rows: &str| format!("pct,knee_mean_deg,knee_sd_deg\n{rows}");
    let n_ok = put(d, "ok.csv", normative("0,5,1\n50,60,3\n100,5,1\n"));
    v.push(case(
        "normative table (valid)",
        &["gait", "summarize", &n_ok],
        0,
        "design targets",
    ));
    let one = put(d, "one.csv", normative("0,5,1\n"));
    v.push(case(
        "one-row normative table",
        &["gait", "summarize", &one],
        2,
        "at least 2 rows",
    ));
    let huge = put(d, "huge.csv", normative("0,1e308,1\n50,60,3\n100,5,1\n"));
    v.push(case(
        "knee mean of 1e308 deg",
        &["gait", "summarize", &huge],
        2,
        "knee_mean_deg",
    ));
    let neg = put(d, "neg.csv", normative("0,5,-1\n50,60,3\n100,5,1\n"));
    v.push(case(
        "negative SD",
        &["gait", "summarize", &neg],
        2,
        "knee_sd_deg",
    ));
    v.push(case(
        "--points 10000000",
        &["gait", "summarize", &n_ok, "--points", "10000000"],
        2,
        "--points",
    ));
    v.push(case(
        "--cycle-time 0 s",
        &["gait", "summarize", &n_ok, "--cycle-time", "0 s"],
        2,
        "--cycle-time",
    ));
    // A CSV with one 100 MB line, and one with 100,000 columns.
    let long_line = put(
        d,
        "line.csv",
        [b"time,knee_deg\n".as_slice(), &vec![b'1'; 100 << 20]].concat(),
    );
    v.push(case(
        "CSV with a 100 MB line",
        &["gait", "summarize", &long_line],
        2,
        "line 2",
    ));
    let wide_header: Vec<String> = (0..100_000).map(|k| format!("c{k}")).collect();
    let wide = put(
        d,
        "wide.csv",
        format!(
            "{}\n{}\n",
            wide_header.join(","),
            vec!["1"; 100_000].join(",")
        ),
    );
    v.push(case(
        "CSV with 100,000 columns",
        &["gait", "summarize", &wide],
        2,
        "columns",
    ));
    let mot = put(
        d,
        "perhaps.mot",
        "walk\ninDegrees=perhaps\nendheader\ntime\tknee_angle_r\n0\t1\n0.01\t2\n",
    );
    v.push(case(
        "inDegrees=perhaps",
        &["gait", "summarize", &mot],
        2,
        "inDegrees",
    ));
    v.push(case(
        "gait file /dev/zero",
        &["gait", "summarize", "/dev/zero", "--input-format", "csv"],
        2,
        "/dev/zero",
    ));
    v.push(case(
        "battery study /dev/zero",
        &["battery", "/dev/zero"],
        2,
        "/dev/zero",
    ));
    // C3D headers that lie.
    let c3d = |name: &str, f: &dyn Fn(&mut Vec<u8>)| put(d, name, c3d_with(f));
    let gait = |p: String| -> Vec<String> {
        [
            "gait",
            "summarize",
            &p,
            "--markers",
            "leg2d",
            "--heel-strike",
            "knee",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect()
    };
    let mut c3d_case = |name: &'static str, p: String, code: i32, names: &'static str| {
        v.push(Case {
            name,
            args: gait(p),
            code,
            names,
        });
    };
    c3d_case("C3D (valid)", c3d("ok.c3d", &|_| {}), 0, "strides");
    c3d_case(
        "C3D frame rate 0",
        c3d("r0.c3d", &|b| rate(b, 0.0)),
        2,
        "frame rate",
    );
    c3d_case(
        "C3D frame rate NaN",
        c3d("rnan.c3d", &|b| rate(b, f32::NAN)),
        2,
        "frame rate",
    );
    c3d_case(
        "C3D frame rate -100",
        c3d("rneg.c3d", &|b| rate(b, -100.0)),
        2,
        "frame rate",
    );
    c3d_case(
        "C3D first frame after last",
        c3d("fl.c3d", &|b| word(b, 4, 400)),
        2,
        "last frame",
    );
    c3d_case(
        "C3D last frame 0",
        c3d("l0.c3d", &|b| word(b, 5, 0)),
        2,
        "last frame",
    );
    c3d_case(
        "C3D point count above the data",
        c3d("pts.c3d", &|b| word(b, 2, 60)),
        2,
        "point count",
    );
    c3d_case(
        "C3D zero parameter blocks",
        c3d("pb0.c3d", &|b| b[512 + 2] = 0),
        2,
        "parameter block",
    );
    c3d_case(
        "C3D truncated mid-data",
        c3d("trunc.c3d", &|b| b.truncate(20_000)),
        2,
        "truncated",
    );
    v
}

fn study_cases(d: &Path) -> Vec<Case> {
    let mut v = Vec::new();
    let fourbar = default_study(&["fourbar", "synthesize"]);
    let mut synth = |name: &'static str, from: &str, to: &str, names: &'static str| {
        let p = put(
            d,
            &format!("fourbar-{}.toml", v.len()),
            edit(&fourbar, from, to),
        );
        v.push(case(name, &["fourbar", "synthesize", &p], 2, names));
    };
    synth(
        "1e9 particles",
        "particles = 40",
        "particles = 1000000000",
        "pso.particles",
    );
    synth(
        "1e9 generations",
        "generations = 100",
        "generations = 1000000000",
        "pso.generations",
    );
    synth(
        "1e9 repeats",
        "repeats = 10",
        "repeats = 1000000000",
        "pso.repeats",
    );
    synth(
        "particles = 1",
        "particles = 40",
        "particles = 1",
        "pso.particles",
    );
    synth(
        "generations = 0",
        "generations = 100",
        "generations = 0",
        "pso.generations",
    );
    synth(
        "bound NaN",
        "r2 = [\"20 mm\", \"150 mm\"]",
        "r2 = [nan, \"150 mm\"]",
        "bounds.r2",
    );
    synth(
        "bound inf",
        "r2 = [\"20 mm\", \"150 mm\"]",
        "r2 = [\"20 mm\", inf]",
        "bounds.r2",
    );
    synth(
        "bound in kg",
        "r2 = [\"20 mm\", \"150 mm\"]",
        "r2 = [\"20 kg\", \"150 mm\"]",
        "bounds.r2",
    );
    synth(
        "bound of three",
        "r2 = [\"20 mm\", \"150 mm\"]",
        "r2 = [\"20 mm\", \"150 mm\", \"1 m\"]",
        "bounds.r2",
    );

    let knee = default_study(&["knee", "study"]);
    let mut knee_case = |name: &'static str, from: &str, to: &str, names: &'static str| {
        let p = put(d, &format!("knee-{}.toml", v.len()), edit(&knee, from, to));
        v.push(case(name, &["knee", "study", &p], 2, names));
    };
    knee_case(
        "knee: 1e9 particles",
        "particles = 40",
        "particles = 1000000000",
        "fourbar.pso.particles",
    );
    knee_case(
        "knee: 1e9 repeats",
        "repeats = 10",
        "repeats = 1000000000",
        "fourbar.pso.repeats",
    );
    knee_case(
        "knee: negative belt ratio",
        "ratio = 4 ",
        "ratio = -4 ",
        "belt.ratio",
    );

    let leg = default_study(&["leg", "simulate"]);
    let mut leg_case =
        |name: &'static str, cmd: &'static str, text: String, names: &'static str| {
            let p = put(d, &format!("leg-{}.toml", v.len()), text);
            v.push(case(name, &["leg", cmd, &p], 2, names));
        };
    let micro = edit(
        &edit(&leg, "sample_time = \"1 ms\"", "sample_time = \"1 us\""),
        "substeps = 10 ",
        "substeps = 1000 ",
    );
    leg_case(
        "leg: 1 us × 1000 substeps",
        "simulate",
        micro,
        "sample_time",
    );
    leg_case(
        "leg: 1e9 particles",
        "optimize",
        edit(&leg, "repeats = 10", "repeats = 10\nparticles = 1000000000"),
        "optimize.particles",
    );
    leg_case(
        "leg: 1e9 generations",
        "optimize",
        edit(
            &leg,
            "repeats = 10",
            "repeats = 10\ngenerations = 1000000000",
        ),
        "optimize.generations",
    );
    leg_case(
        "leg: 1e9 repeats",
        "optimize",
        edit(&leg, "repeats = 10", "repeats = 1000000000"),
        "optimize.repeats",
    );
    leg_case(
        "leg: cycle_time 0 s",
        "simulate",
        edit(&leg, "cycle_time = \"2.52 s\"", "cycle_time = \"0 s\""),
        "cycle_time",
    );
    leg_case(
        "leg: zero derivative filter",
        "simulate",
        edit(
            &leg,
            "# derivative_filter = \"0.5 ms\"",
            "derivative_filter = \"0 s\"",
        ),
        "derivative_filter",
    );
    let broken = put(
        d,
        "broken.urdf",
        "<robot name=\"x\"><link name=\"a\"></robot>",
    );
    leg_case(
        "leg: broken URDF names the file",
        "simulate",
        edit(
            &leg,
            "model = \"builtin:prosthesis3\"",
            &format!("model = \"{broken}\""),
        ),
        "broken.urdf",
    );

    let battery = default_study(&["battery"]);
    let load = "[[load]]\nname = \"x\"\naverage_power = \"30 W\"\nsource = \"hostile\"\n\n";
    let mut battery_case = |name: &'static str, text: String, names: &'static str| {
        let p = put(d, &format!("battery-{}.toml", v.len()), text);
        v.push(case(name, &["battery", &p], 2, names));
    };
    battery_case(
        "battery: 100,000 loads",
        format!("{battery}\n{}", load.repeat(100_000)),
        "load",
    );
    battery_case(
        "battery: subnormal cycle time",
        edit(&battery, "cycle_time = \"2.52 s\"", "cycle_time = 1e-320"),
        "cycle_time",
    );
    battery_case(
        "battery: subnormal power",
        edit(
            &battery,
            "average_power = \"32.07 W\"",
            "average_power = 1e-320",
        ),
        "average_power",
    );
    v
}

fn flag_cases(d: &Path) -> Vec<Case> {
    let disc = [
        "cycloid",
        "design",
        "--lobes",
        "12",
        "--pin-circle-diameter",
        "54.6mm",
        "--eccentricity",
        "1.4mm",
        "--pin-radius",
        "3.175mm",
    ];
    let with = |extra: &[&str]| -> Vec<String> {
        disc.iter().chain(extra).map(|s| s.to_string()).collect()
    };
    let mut v = vec![
        case(
            "--sweep 1e9",
            &["fourbar", "analyze", "--sweep", "1000000000"],
            2,
            "--sweep = 1000000000: at most 1,000,000 points",
        ),
        case(
            "--r1 30 m m",
            &["fourbar", "analyze", "--r1", "30 m m"],
            2,
            "--r1",
        ),
        case(
            "mu_min = 90 deg",
            &["fourbar", "analyze", "--mu-min", "90deg"],
            2,
            "--mu-min",
        ),
        case(
            "negative input torque",
            &["fourbar", "analyze", "--input-torque", "-5Nm"],
            2,
            "--input-torque",
        ),
        case(
            "--output-pins 1e9",
            &["cycloid", "design", "--output-pins", "1000000000"],
            2,
            "output_pins",
        ),
        case(
            "D = 1e308 m",
            &["cycloid", "design", "--pin-circle-diameter", "1e308 m"],
            2,
            "pin_circle_diameter",
        ),
        case(
            "D = 1e308m",
            &["cycloid", "design", "--pin-circle-diameter", "1e308m"],
            2,
            "pin_circle_diameter",
        ),
        case(
            "e beyond the pin circle",
            &["cycloid", "design", "--eccentricity", "30mm"],
            2,
            "eccentricity",
        ),
        case(
            "--seeds 1e9",
            &["optimize", "bench", "--seeds", "1000000000"],
            2,
            "--seeds",
        ),
        case(
            "--particles 1",
            &["optimize", "bench", "--particles", "1"],
            2,
            "--particles",
        ),
        case(
            "--generations 0",
            &["optimize", "bench", "--generations", "0"],
            2,
            "--generations",
        ),
        case(
            "ik 1e155",
            &["chain", "ik", "--target", "1e155,0,0"],
            2,
            "unreachable",
        ),
        case(
            "fk q 1e308 (valid: finite)",
            &["chain", "fk", "--q", "1e308,0,0"],
            0,
            "T_end",
        ),
        case(
            "dynamics qd 1e308",
            &["chain", "dynamics", "--q", "0,0,0", "--qd", "1e308,0,0"],
            2,
            "--qd",
        ),
        case(
            "dynamics qdd 1e308 on every joint",
            &[
                "chain",
                "dynamics",
                "--q",
                "0,0,0",
                "--qdd",
                "1e308,1e308,1e308",
            ],
            2,
            "--qdd",
        ),
        case(
            "dynamics qdd 1e308 on one joint (valid: finite)",
            &["chain", "dynamics", "--q", "0,0,0", "--qdd", "1e308,0,0"],
            0,
            "tau",
        ),
        case(
            "compliance force 1e308 (valid: finite)",
            &[
                "chain",
                "compliance",
                "--q",
                "0,0,0",
                "--stiffness",
                "1e5,1e5,1e5",
                "--force",
                "1e308,1e308,1e308",
            ],
            0,
            "deflection",
        ),
        case(
            "dynamics qdd 1e-320",
            &["chain", "dynamics", "--q", "0,0,0", "--qdd", "1e-320,0,0"],
            0,
            "tau",
        ),
        case(
            "gravity 1e308",
            &[
                "chain",
                "dynamics",
                "--q",
                "0,0,0",
                "--gravity",
                "1e308,0,0",
            ],
            2,
            "gravity",
        ),
        case(
            "stiffness 1e-320",
            &[
                "chain",
                "compliance",
                "--q",
                "0,0,0",
                "--stiffness",
                "1e-320,1,1",
            ],
            2,
            "--stiffness",
        ),
        case(
            "force 1e308",
            &[
                "chain",
                "compliance",
                "--q",
                "0,0,0",
                "--stiffness",
                "1e-290,1,1",
                "--force",
                "1e308,1e308,1e308",
            ],
            2,
            "--force",
        ),
    ];
    v.push(Case {
        name: "output pin radius that cannot fit",
        args: with(&["--output-pin-radius", "20mm"]),
        code: 2,
        names: "output_pin_radius",
    });
    v.push(Case {
        name: "hole circle beyond the disc",
        args: with(&["--output-hole-circle-diameter", "200mm"]),
        code: 2,
        names: "output_hole_circle_diameter",
    });
    v.push(Case {
        name: "unknown pin material",
        args: with(&["--output-torque", "5Nm", "--pin-material", "unobtainium"]),
        code: 2,
        names: "pin_material",
    });
    v.push(case(
        "unknown material on the invalid Table 4 disc",
        &[
            "cycloid",
            "design",
            "--output-torque",
            "5Nm",
            "--pin-material",
            "unobtainium",
        ],
        2,
        "pin_material",
    ));
    v.push(Case {
        name: "negative output torque",
        args: with(&["--output-torque", "-5Nm"]),
        code: 2,
        names: "output_torque",
    });
    // Chain models: limits min = max and swapped, lengths and masses of 1e300, a deep URDF.
    let model = include_str!("../../limbkit/models/prosthesis3.toml").to_string();
    let mut model_case = |name: &'static str, text: String, names: &'static str| {
        let p = put(d, &format!("model-{}.toml", v.len()), text);
        v.push(case(
            name,
            &["chain", "fk", "--model", &p, "--q", "0.1,0,0"],
            2,
            names,
        ));
    };
    let pos = "position = [\"0 rad\", \"0.58 rad\"]";
    model_case(
        "joint limits min = max",
        edit(&model, pos, "position = [\"0.5 rad\", \"0.5 rad\"]"),
        "limits",
    );
    model_case(
        "joint limits swapped",
        edit(&model, pos, "position = [\"0.58 rad\", \"0 rad\"]"),
        "limits",
    );
    model_case(
        "link length 1e300",
        edit(&model, "a = \"0.42 m\"", "a = \"1e300 m\""),
        "joint[1]",
    );
    model_case(
        "link mass 1e300",
        edit(&model, "mass = \"2.91 kg\"", "mass = \"1e300 kg\""),
        "mass",
    );
    let deep = put(d, "long.urdf", long_urdf(20_000));
    v.push(case(
        "URDF 20,000 links",
        &["chain", "show", "--model", &deep],
        2,
        "links",
    ));
    let nested = format!(
        "<robot name=\"n\">{}{}</robot>",
        "<a>".repeat(100_000),
        "</a>".repeat(100_000)
    );
    let nested = put(d, "nested.urdf", nested);
    v.push(case(
        "URDF nested 100,000 deep",
        &["chain", "show", "--model", &nested],
        2,
        "nest",
    ));
    v
}

#[test]
fn every_hostile_input_is_refused_or_valid_within_bounds() {
    let d = tmp("hostile", "catalog");
    std::fs::create_dir_all(&d).unwrap();
    let mut cases = files_cases(&d);
    cases.extend(study_cases(&d));
    cases.extend(flag_cases(&d));
    assert!(cases.len() >= 70, "{} cases", cases.len());
    // Two at a time: the CI machine has two cores.
    let failures: Vec<String> = std::thread::scope(|s| {
        let (a, b) = cases.split_at(cases.len() / 2);
        let ha = s.spawn(|| a.iter().filter_map(check).collect::<Vec<_>>());
        let hb = s.spawn(|| b.iter().filter_map(check).collect::<Vec<_>>());
        let mut f = ha.join().unwrap();
        f.extend(hb.join().unwrap());
        f
    });
    let _ = std::fs::remove_dir_all(&d);
    assert!(
        failures.is_empty(),
        "{} of {} cases fail:\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n")
    );
}

fn battery_out(out: &Path, force: bool) -> Vec<String> {
    let mut a = vec![
        "battery".to_string(),
        "--out".into(),
        out.display().to_string(),
    ];
    if force {
        a.push("--force".into());
    }
    a
}

#[test]
fn of_two_runs_on_one_out_exactly_one_succeeds() {
    let base = tmp("hostile", "race");
    std::fs::create_dir_all(&base).unwrap();
    for round in 0..50 {
        let out = base.join(format!("out{round}"));
        let a = spawn(&battery_out(&out, false), Stdio::null());
        let b = spawn(&battery_out(&out, false), Stdio::null());
        let (oa, _) = finish(a);
        let (ob, _) = finish(b);
        let codes = [oa.status.code(), ob.status.code()];
        let wins = codes.iter().filter(|c| **c == Some(0)).count();
        let refused = codes.iter().filter(|c| **c == Some(2)).count();
        assert!(
            wins == 1 && refused == 1,
            "round {round}: exit codes {codes:?}\n{}\n{}",
            String::from_utf8_lossy(&oa.stderr),
            String::from_utf8_lossy(&ob.stderr)
        );
        assert!(
            out.join("summary.json").exists(),
            "round {round}: the winner's output"
        );
    }
    let leftovers: Vec<PathBuf> = std::fs::read_dir(&base)
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.file_name()
                .is_some_and(|n| n.to_string_lossy().starts_with('.'))
        })
        .collect();
    assert!(
        leftovers.is_empty(),
        "staging or lock files left: {leftovers:?}"
    );
    std::fs::remove_dir_all(&base).unwrap();
}

#[test]
fn output_directories_are_never_replaced_by_surprise() {
    let base = tmp("hostile", "outdirs");
    std::fs::create_dir_all(&base).unwrap();
    // --force over a directory that holds this run's own study file: refused, file kept.
    let out = base.join("with-input");
    std::fs::create_dir_all(&out).unwrap();
    let study = put(&out, "battery.toml", default_study(&["battery"]));
    let (o, _) = finish(spawn(
        &[
            "battery".into(),
            study.clone(),
            "--out".into(),
            out.display().to_string(),
            "--force".into(),
        ],
        Stdio::null(),
    ));
    assert_eq!(
        o.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(String::from_utf8_lossy(&o.stderr).contains("--force"));
    assert!(Path::new(&study).exists(), "--force deleted its own input");
    // A symlinked --out is followed: the link stays, the target is written.
    let target = base.join("target");
    std::fs::create_dir_all(&target).unwrap();
    let link = base.join("link");
    std::os::unix::fs::symlink(&target, &link).unwrap();
    let (o, _) = finish(spawn(&battery_out(&link, false), Stdio::null()));
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(
        std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert!(target.join("summary.json").exists());
    // A full disk on stdout: an error with exit 1, not a panic.
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .unwrap();
    let (o, _) = finish(spawn(&["battery".into()], Stdio::from(full)));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("cannot write to stdout") && !err.contains("internal error"),
        "{err}"
    );
    // A closed stdout (the reader went away): no panic, no error.
    let mut c = spawn(
        &[
            "fourbar".into(),
            "analyze".into(),
            "--sweep".into(),
            "20000".into(),
        ],
        Stdio::piped(),
    );
    drop(c.stdout.take());
    let (o, _) = finish(c);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(
        !err.contains("internal error") && !err.contains("panicked"),
        "{err}"
    );
    std::fs::remove_dir_all(&base).unwrap();
}
