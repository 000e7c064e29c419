//! `.sto` files written by [`limbkit::report::sto`] read back through limbkit's own OpenSim
//! reader ([`limbkit::gait::read::mot`]) to exactly the values written, with the units the
//! reader gives OpenSim's column names; the header matches a real OpenSim inverse-dynamics
//! file's (tests/refs/opensim_id_header.sto, see PROVENANCE.md).

use limbkit::gait::read::{ReadOptions, mot};
use limbkit::report::sto::Storage;
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{Rng, SeedableRng};

/// Doubles spread over many magnitudes and both signs, from a seeded generator.
fn values(rng: &mut ChaCha8Rng, n: usize) -> Vec<f64> {
    (0..n)
        .map(|_| {
            let u = (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
            let e = (rng.next_u32() % 40) as i32 - 20;
            let s = if rng.next_u32() % 2 == 0 { 1.0 } else { -1.0 };
            s * u * 10f64.powi(e)
        })
        .collect()
}

#[test]
fn values_read_back_exactly() {
    let mut rng = ChaCha8Rng::seed_from_u64(18);
    let n = 257;
    let time: Vec<f64> = (0..n).map(|k| k as f64 * 0.001_7).collect();
    let cols = [
        ("knee_angle_r", "rad"),
        ("knee_angle_r_moment", "N m"),
        ("pelvis_tx_force", "N"),
        ("motor_current", "rad"),
    ];
    let mut s = Storage::new("round trip", time.clone());
    let mut written = Vec::new();
    for (name, _) in cols {
        let v = values(&mut rng, n);
        written.push(v.clone());
        s = s.column(name, v);
    }
    let text = s.to_text().unwrap();
    let rec = mot::read(text.as_bytes(), "x.sto", &ReadOptions::default()).unwrap();
    assert_eq!(rec.time_s, time);
    for ((name, unit), v) in cols.iter().zip(&written) {
        let ch = rec.channel(name).unwrap();
        assert_eq!(&ch.values, v, "{name}");
        assert_eq!(ch.unit.as_deref(), Some(*unit), "{name}");
    }
}

#[test]
fn header_keys_match_opensim() {
    let ours = Storage::new("Inverse Dynamics Generalized Forces", vec![0.0])
        .column("knee_angle_r_moment", vec![1.0])
        .to_text()
        .unwrap();
    let theirs = include_str!("refs/opensim_id_header.sto");
    let keys = |t: &str| -> Vec<String> {
        t.lines()
            .take_while(|l| *l != "endheader")
            .skip(1)
            .map(|l| l.split('=').next().unwrap().to_string())
            .collect()
    };
    assert_eq!(keys(&ours), keys(theirs));
    assert_eq!(ours.lines().next(), theirs.lines().next());
}
