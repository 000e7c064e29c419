//! Fuzzes the C3D reader and, for files it accepts, the gait pipeline on stored events and
//! on a force threshold: no input may panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use limbkit::gait::read::c3d;
use limbkit::gait::summary::{AnalysisOptions, analyze};

fuzz_target!(|data: &[u8]| {
    if let Ok(rec) = c3d::read(data, "fuzz.c3d") {
        let a = AnalysisOptions {
            markers: "leg2d".parse().ok(),
            ..AnalysisOptions::default()
        };
        let _ = analyze(&rec, &a);
        let a = AnalysisOptions {
            markers: "leg2d".parse().ok(),
            heel_strike: "force:FP2.ForY>20N".parse().ok(),
            ..AnalysisOptions::default()
        };
        let _ = analyze(&rec, &a);
    }
});
