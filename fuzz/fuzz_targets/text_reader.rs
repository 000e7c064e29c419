//! Fuzzes the delimited-text, OpenSim and normative readers and, for what they accept, the
//! gait pipeline with a few option sets: no input may panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use limbkit::gait::read::{self, Format, Input, ReadOptions};
use limbkit::gait::summary::{AnalysisOptions, analyze};

fuzz_target!(|data: &[u8]| {
    let opts = ReadOptions::default();
    for fmt in [Some(Format::Text), Some(Format::Csv), Some(Format::Mot), Some(Format::Normative), None] {
        if let Ok(Input::Recording(rec)) = read::read(data, "fuzz.txt", fmt, &opts) {
            for spec in ["gaitkit", "leg2d,unit=m"] {
                let a = AnalysisOptions {
                    markers: spec.parse().ok(),
                    heel_strike: "kinematic".parse().ok(),
                    lowpass: Some(limbkit::gait::filter::LowPass { cutoff_hz: 6.0 }),
                    ..AnalysisOptions::default()
                };
                let _ = analyze(&rec, &a);
            }
            let a = AnalysisOptions {
                heel_strike: "times:0.1,0.5,0.9".parse().ok(),
                ..AnalysisOptions::default()
            };
            if let Ok(s) = analyze(&rec, &a) {
                let _ = serde_json_len(&s);
            }
        }
    }
});

fn serde_json_len(s: &limbkit::gait::GaitSummary) -> usize {
    s.strides_table().to_csv().len() + s.curves_table().to_csv().len()
}
