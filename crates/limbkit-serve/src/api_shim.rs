//! TEMPORARY stand-in for `limbkit::study::api` until it lands on main.
#![allow(missing_docs, dead_code, unreachable_pub)]

use std::collections::BTreeMap;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Command {
    FourbarAnalyze,
    FourbarSynthesize,
    CycloidDesign,
    KneeStudy,
    LegSimulate,
    LegOptimize,
    Battery,
}

impl Command {
    pub const ALL: [Command; 7] = [
        Command::FourbarAnalyze,
        Command::FourbarSynthesize,
        Command::CycloidDesign,
        Command::KneeStudy,
        Command::LegSimulate,
        Command::LegOptimize,
        Command::Battery,
    ];
}

pub type Files = BTreeMap<String, Vec<u8>>;
