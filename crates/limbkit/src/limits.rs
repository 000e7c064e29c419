//! The largest accepted value of every size a user controls, stated once.
//!
//! Each limit is chosen so that the worst input it still accepts finishes in seconds and in
//! well under the memory of a laptop (a few hundred MB at most), while staying far above any
//! real gait trial, linkage sweep or optimisation study. The checks here name the field (as the
//! study file or the flag spells it) and the limit: `--sweep: at most 1,000,000 points`.
//! Files are read through [`read_capped`], which stops after [`MAX_FILE_BYTES`] + 1 bytes, so
//! `/dev/zero` and other endless inputs are refused quickly.
//!
//! No equation of the seed papers is implemented here. This module is a foundation: it imports
//! only [`crate::error`].

use std::io::Read;

use crate::error::InvalidInput;

/// Largest file limbkit reads (gait recordings, study files, models, states): 256 MiB.
pub const MAX_FILE_BYTES: u64 = 256 << 20;
/// Longest line of a text file: 1 MiB (a CSV row of about 50 000 numbers).
pub const MAX_LINE_BYTES: usize = 1 << 20;
/// Most columns of a text table (a 3-D marker set of 10 000 markers).
pub const MAX_COLUMNS: usize = 30_000;
/// Most samples (rows × columns) of a recording read from a file.
pub const MAX_SAMPLES: usize = 50_000_000;
/// Most crank angles of `fourbar analyze --sweep` or `--theta1`.
pub const MAX_SWEEP_POINTS: usize = 1_000_000;
/// Most points of a normalised stride (`--points`, `gait.points`).
pub const MAX_STRIDE_POINTS: usize = 100_000;
/// Most profile points printed by `cycloid design --points`.
pub const MAX_PROFILE_POINTS: usize = 1_000_000;
/// Most output pins of a cycloid disc.
pub const MAX_OUTPUT_PINS: u32 = 100;
/// Most particles of a swarm.
pub const MAX_PARTICLES: usize = 100_000;
/// Most generations of a PSO run.
pub const MAX_GENERATIONS: usize = 1_000_000;
/// Most objective evaluations of one PSO run, particles × (1 + generations).
pub const MAX_EVALUATIONS_PER_RUN: u64 = 100_000_000;
/// Most objective evaluations of a whole study, repeats × particles × (1 + generations):
/// the four-bar and leg objectives take microseconds, so this is minutes at worst.
pub const MAX_STUDY_EVALUATIONS: u64 = 20_000_000;
/// Most independent repeats of a study's optimisation.
pub const MAX_REPEATS: usize = 1_000;
/// Most gear ratios the leg study's drive space offers per joint.
pub const MAX_DRIVE_RATIOS: usize = 64;
/// Most motors the leg study's drive space offers per joint.
pub const MAX_DRIVE_MOTORS: usize = 16;
/// Most seeds of `optimize bench --seeds`.
pub const MAX_SEEDS: usize = 10_000;
/// Most load cases of a battery study.
pub const MAX_LOADS: usize = 10_000;
/// Deepest element nesting of an XML (URDF) file.
pub const MAX_XML_DEPTH: usize = 64;
/// Most elements of an XML (URDF) file.
pub const MAX_XML_ELEMENTS: usize = 100_000;
/// Most links of a URDF model (fixed links included; the moving joints are bounded by
/// [`MAX_JOINTS`]).
pub const MAX_URDF_LINKS: usize = 1_000;
/// Most moving joints of a chain.
pub const MAX_JOINTS: usize = 12;
/// Most integration steps of one simulated gait cycle, duration / sample time × substeps
/// (about 150 bytes of trace and stage data per step: 300 MB at the limit).
pub const MAX_SIM_STEPS: u64 = 2_000_000;

/// `n` with thousands separators: `1000000` → `1,000,000`.
pub fn thousands(n: u64) -> String {
    let s = n.to_string();
    let mut out = String::with_capacity(s.len() + s.len() / 3);
    for (i, c) in s.chars().enumerate() {
        if i > 0 && (s.len() - i) % 3 == 0 {
            out.push(',');
        }
        out.push(c);
    }
    out
}

/// Checks `value ≤ max`, else an [`InvalidInput`] naming `field` and the limit:
/// `invalid --sweep = 1000000000: at most 1,000,000 points`. `what` names the unit counted
/// (`points`, `particles`).
///
/// # Errors
/// [`InvalidInput`] when `value > max`.
pub fn at_most(field: &str, value: u64, max: u64, what: &str) -> Result<(), InvalidInput> {
    if value > max {
        Err(InvalidInput::new(
            field,
            value,
            format!("at most {} {what}", thousands(max)),
        ))
    } else {
        Ok(())
    }
}

/// Checks `min ≤ value ≤ max`, else an [`InvalidInput`] naming `field` and both bounds.
///
/// # Errors
/// [`InvalidInput`] when `value` is outside `min..=max`.
pub fn in_range(
    field: &str,
    value: u64,
    min: u64,
    max: u64,
    what: &str,
) -> Result<(), InvalidInput> {
    if (min..=max).contains(&value) {
        Ok(())
    } else {
        Err(InvalidInput::new(
            field,
            value,
            format!("give {} to {} {what}", thousands(min), thousands(max)),
        ))
    }
}

/// Checks that a whole PSO study stays within [`MAX_EVALUATIONS_PER_RUN`] per run and
/// [`MAX_STUDY_EVALUATIONS`] over `repeats` runs; `field` names the settings (`pso`).
///
/// # Errors
/// [`InvalidInput`] naming `field` with the product and the limit.
pub fn evaluations(
    field: &str,
    particles: usize,
    generations: usize,
    repeats: usize,
) -> Result<(), InvalidInput> {
    let per_run = (particles as u64).saturating_mul((generations as u64).saturating_add(1));
    let total = per_run.saturating_mul(repeats as u64);
    if per_run > MAX_EVALUATIONS_PER_RUN || total > MAX_STUDY_EVALUATIONS {
        return Err(InvalidInput::new(
            field,
            format!("{repeats} repeats × {particles} particles × (1 + {generations} generations)"),
            format!(
                "at most {} evaluations per study ({} per run); reduce particles, generations or repeats",
                thousands(MAX_STUDY_EVALUATIONS),
                thousands(MAX_EVALUATIONS_PER_RUN)
            ),
        ));
    }
    Ok(())
}

/// Checks the settings of a user's swarm: `particles` from 2 (a swarm needs someone to
/// follow) to [`MAX_PARTICLES`], `generations` from 1 to [`MAX_GENERATIONS`], `repeats` from 1
/// to [`MAX_REPEATS`] (`repeats_field` names them: `pso.repeats`, `--seeds`), and the product
/// within [`evaluations`]. `prefix` is the path of the settings (`pso.`, `fourbar.pso.`, `--`).
///
/// # Errors
/// [`InvalidInput`] naming the first field out of range.
pub fn swarm(
    prefix: &str,
    particles: usize,
    generations: usize,
    repeats_field: &str,
    repeats: usize,
) -> Result<(), InvalidInput> {
    in_range(
        &format!("{prefix}particles"),
        particles as u64,
        2,
        MAX_PARTICLES as u64,
        "particles",
    )?;
    in_range(
        &format!("{prefix}generations"),
        generations as u64,
        1,
        MAX_GENERATIONS as u64,
        "generations",
    )?;
    let max_repeats = if repeats_field.ends_with("seeds") {
        MAX_SEEDS
    } else {
        MAX_REPEATS
    };
    in_range(repeats_field, repeats as u64, 1, max_repeats as u64, "runs")?;
    evaluations(
        &format!("{prefix}particles × {prefix}generations × {repeats_field}"),
        particles,
        generations,
        repeats,
    )
}

/// Why a capped read failed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReadError {
    /// The input is larger than the cap (or endless).
    #[error("larger than {} bytes (limbkit reads at most {} MiB)", thousands(*limit), limit >> 20)]
    TooLarge {
        /// The cap in bytes.
        limit: u64,
    },
    /// The operating system refused.
    #[error("{0}")]
    Io(#[from] std::io::Error),
}

/// Reads all of `reader`, at most `limit` bytes: one byte more is read through
/// [`Read::take`] and, if present, the input is refused, so an endless input (`/dev/zero`)
/// costs `limit` bytes and a fraction of a second.
///
/// # Errors
/// [`ReadError::TooLarge`] beyond `limit`, [`ReadError::Io`] from the reader.
pub fn read_capped(reader: impl Read, limit: u64) -> Result<Vec<u8>, ReadError> {
    let mut buf = Vec::new();
    reader.take(limit.saturating_add(1)).read_to_end(&mut buf)?;
    if buf.len() as u64 > limit {
        return Err(ReadError::TooLarge { limit });
    }
    Ok(buf)
}

/// Reads the file at `path` with [`read_capped`] and [`MAX_FILE_BYTES`]. This is the one
/// file read of the library's edge helpers; numeric modules never call it.
///
/// # Errors
/// As [`read_capped`]; opening the file fails with [`ReadError::Io`].
pub fn read_file(path: &std::path::Path) -> Result<Vec<u8>, ReadError> {
    let f = std::fs::File::open(path)?;
    if f.metadata().map(|m| m.is_dir()).unwrap_or(false) {
        return Err(ReadError::Io(std::io::Error::other("is a directory")));
    }
    read_capped(f, MAX_FILE_BYTES)
}

/// Checks that no line of `text` is longer than [`MAX_LINE_BYTES`]; `name` is the file.
///
/// # Errors
/// [`InvalidInput`] naming `name` and the 1-based line.
pub fn line_lengths(name: &str, text: &[u8]) -> Result<(), InvalidInput> {
    for (i, line) in text.split(|&b| b == b'\n').enumerate() {
        if line.len() > MAX_LINE_BYTES {
            return Err(InvalidInput::new(
                format!("{name}:{}", i + 1),
                format!("a line of {} bytes", thousands(line.len() as u64)),
                format!(
                    "at most {} bytes per line",
                    thousands(MAX_LINE_BYTES as u64)
                ),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thousands_groups_by_three() {
        assert_eq!(thousands(0), "0");
        assert_eq!(thousands(999), "999");
        assert_eq!(thousands(1000), "1,000");
        assert_eq!(thousands(1_000_000), "1,000,000");
        assert_eq!(thousands(12_345_678), "12,345,678");
    }

    #[test]
    fn at_most_names_the_field_and_the_limit() {
        assert!(at_most("--sweep", 1_000_000, 1_000_000, "points").is_ok());
        let e = at_most("--sweep", 1_000_000_000, 1_000_000, "points").unwrap_err();
        assert_eq!(
            e.to_string(),
            "invalid --sweep = 1000000000: at most 1,000,000 points"
        );
    }

    #[test]
    fn endless_input_is_refused_after_the_cap() {
        let endless = std::io::repeat(0);
        assert!(matches!(
            read_capped(endless, 1000),
            Err(ReadError::TooLarge { limit: 1000 })
        ));
        assert_eq!(read_capped(&[1u8, 2, 3][..], 3).unwrap(), vec![1, 2, 3]);
        assert!(read_capped(&[1u8, 2, 3, 4][..], 3).is_err());
    }

    #[test]
    fn evaluation_budget_counts_the_initial_swarm() {
        // 40 × (1 + 100) × 10 = 40 400: the default four-bar study.
        assert!(evaluations("pso", 40, 100, 10).is_ok());
        // 1000 × (1 + 1999) × 10 = 20 000 000: exactly the limit.
        assert!(evaluations("pso", 1000, 1999, 10).is_ok());
        assert!(evaluations("pso", 1000, 2000, 10).is_err());
        assert!(evaluations("pso", usize::MAX, usize::MAX, usize::MAX).is_err());
    }

    #[test]
    fn a_swarm_needs_two_particles_and_one_generation() {
        assert!(swarm("pso.", 40, 100, "pso.repeats", 10).is_ok());
        assert_eq!(
            swarm("pso.", 1, 100, "pso.repeats", 10).unwrap_err().field,
            "pso.particles"
        );
        assert_eq!(
            swarm("pso.", 2, 0, "pso.repeats", 10).unwrap_err().field,
            "pso.generations"
        );
        assert_eq!(
            swarm("pso.", 2, 1, "pso.repeats", 0).unwrap_err().field,
            "pso.repeats"
        );
        assert_eq!(
            swarm("pso.", 2, 1, "pso.repeats", 1001).unwrap_err().field,
            "pso.repeats"
        );
        assert!(swarm("--", 2, 1, "--seeds", 1001).is_ok());
        let e = swarm("pso.", 100_000, 1_000_000, "pso.repeats", 1000).unwrap_err();
        assert_eq!(e.field, "pso.particles × pso.generations × pso.repeats");
        let e = swarm("--", 40, 1_000_000, "--seeds", 1).unwrap_err();
        assert_eq!(e.field, "--particles × --generations × --seeds");
    }

    #[test]
    fn long_lines_are_refused() {
        let mut text = vec![b'1'; MAX_LINE_BYTES];
        assert!(line_lengths("a.csv", &text).is_ok());
        text.push(b'2');
        let e = line_lengths("a.csv", &text).unwrap_err();
        assert_eq!(e.field, "a.csv:1");
    }
}
