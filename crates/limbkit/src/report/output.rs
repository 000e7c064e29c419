//! Writing a study's output directory all at once.
//!
//! A study builds its files in memory as an [`OutputSet`] (the numeric modules never touch the
//! file system); [`write_dir`] then writes them into a hidden staging directory next to the
//! target and renames it into place, so a reader never sees a half-written directory and a
//! failed run leaves nothing behind. An existing non-empty directory is refused unless `force`
//! is set; with `force` it is replaced as a whole.

use std::fs;
use std::io;
use std::path::{Component, Path, PathBuf};

/// Why an output directory could not be written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum OutputError {
    /// The directory exists, is not empty, and `--force` was not given.
    #[error("output directory {} exists and is not empty; choose another or pass --force to replace it", path.display())]
    NotEmpty {
        /// The directory.
        path: PathBuf,
    },
    /// The path exists and is a file.
    #[error("output path {} is a file, not a directory", path.display())]
    NotADirectory {
        /// The path.
        path: PathBuf,
    },
    /// A file name in the set is absolute or climbs out of the directory (a bug in limbkit).
    #[error("output file name {name:?} is not a plain relative path")]
    BadName {
        /// The offending name.
        name: String,
    },
    /// The same file name was added twice (a bug in limbkit).
    #[error("output file {name:?} was added twice")]
    Duplicate {
        /// The offending name.
        name: String,
    },
    /// The operating system refused.
    #[error("cannot write {}: {source}", path.display())]
    Io {
        /// The path being written.
        path: PathBuf,
        /// The OS error.
        #[source]
        source: io::Error,
    },
}

impl OutputError {
    /// `true` for what the user can fix (a non-empty or unwritable target), `false` for bugs.
    pub fn is_input_error(&self) -> bool {
        !matches!(
            self,
            OutputError::BadName { .. } | OutputError::Duplicate { .. }
        )
    }
}

/// Files to write, by relative path, held in memory until [`write_dir`].
#[derive(Debug, Default, Clone)]
pub struct OutputSet {
    files: Vec<(String, Vec<u8>)>,
}

impl OutputSet {
    /// An empty set.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a file at relative path `name` (`"summary.json"`, `"battery/report.html"`).
    ///
    /// # Errors
    /// [`OutputError::BadName`] for absolute or `..` paths, [`OutputError::Duplicate`] if the
    /// name is already in the set.
    pub fn add(
        &mut self,
        name: impl Into<String>,
        bytes: impl Into<Vec<u8>>,
    ) -> Result<(), OutputError> {
        let name = name.into();
        let p = Path::new(&name);
        let plain = !name.is_empty() && p.components().all(|c| matches!(c, Component::Normal(_)));
        if !plain {
            return Err(OutputError::BadName { name });
        }
        if self.files.iter().any(|(n, _)| *n == name) {
            return Err(OutputError::Duplicate { name });
        }
        self.files.push((name, bytes.into()));
        Ok(())
    }

    /// Adds every file of `other` under the sub-directory `prefix`.
    ///
    /// # Errors
    /// As [`OutputSet::add`].
    pub fn add_all(&mut self, prefix: &str, other: OutputSet) -> Result<(), OutputError> {
        for (name, bytes) in other.files {
            self.add(format!("{prefix}/{name}"), bytes)?;
        }
        Ok(())
    }

    /// The file names in the order they were added.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.files.iter().map(|(n, _)| n.as_str())
    }

    /// The bytes of file `name`, if present.
    pub fn get(&self, name: &str) -> Option<&[u8]> {
        self.files
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, b)| b.as_slice())
    }

    /// Number of files.
    pub fn len(&self) -> usize {
        self.files.len()
    }

    /// `true` when there are no files.
    pub fn is_empty(&self) -> bool {
        self.files.is_empty()
    }
}

fn io_err(path: &Path) -> impl FnOnce(io::Error) -> OutputError + '_ {
    move |source| OutputError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Checks, before any work is done, that `dir` may be written: it does not exist, is an empty
/// directory, or `force` is set.
///
/// # Errors
/// [`OutputError::NotEmpty`] or [`OutputError::NotADirectory`].
pub fn check_dir(dir: &Path, force: bool) -> Result<(), OutputError> {
    match fs::metadata(dir) {
        Err(_) => Ok(()),
        Ok(m) if !m.is_dir() => Err(OutputError::NotADirectory {
            path: dir.to_path_buf(),
        }),
        Ok(_) => {
            let empty = fs::read_dir(dir).map_err(io_err(dir))?.next().is_none();
            if empty || force {
                Ok(())
            } else {
                Err(OutputError::NotEmpty {
                    path: dir.to_path_buf(),
                })
            }
        }
    }
}

/// Writes `set` into `dir` atomically: all files appear together or none do.
///
/// The files are written into a staging directory beside `dir` and renamed into place; an
/// existing `dir` (empty, or any with `force`) is replaced as a whole.
///
/// # Errors
/// [`OutputError`] if `dir` is refused (see [`check_dir`]) or the OS fails; the staging
/// directory is removed on failure.
pub fn write_dir(dir: &Path, set: &OutputSet, force: bool) -> Result<(), OutputError> {
    check_dir(dir, force)?;
    let name = dir
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".to_string());
    let parent = match dir.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    fs::create_dir_all(&parent).map_err(io_err(&parent))?;
    let pid = std::process::id();
    let staging = parent.join(format!(".{name}.limbkit-staging-{pid}"));
    let old = parent.join(format!(".{name}.limbkit-old-{pid}"));
    let _ = fs::remove_dir_all(&staging);

    let result = (|| {
        fs::create_dir(&staging).map_err(io_err(&staging))?;
        for (rel, bytes) in &set.files {
            let path = staging.join(rel);
            if let Some(p) = path.parent() {
                fs::create_dir_all(p).map_err(io_err(p))?;
            }
            fs::write(&path, bytes).map_err(io_err(&path))?;
        }
        if dir.exists() {
            fs::rename(dir, &old).map_err(io_err(dir))?;
            if let Err(e) = fs::rename(&staging, dir) {
                let _ = fs::rename(&old, dir);
                return Err(io_err(dir)(e));
            }
            fs::remove_dir_all(&old).map_err(io_err(&old))?;
        } else {
            fs::rename(&staging, dir).map_err(io_err(dir))?;
        }
        Ok(())
    })();
    if result.is_err() {
        let _ = fs::remove_dir_all(&staging);
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tmp(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("limbkit-out-{tag}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&d);
        d
    }

    #[test]
    fn writes_all_files_and_refuses_non_empty_without_force() {
        let d = tmp("a");
        let mut set = OutputSet::new();
        set.add("summary.json", "{}").unwrap();
        set.add("sub/x.csv", "a,b\n").unwrap();
        write_dir(&d, &set, false).unwrap();
        assert_eq!(fs::read_to_string(d.join("sub/x.csv")).unwrap(), "a,b\n");

        let mut set2 = OutputSet::new();
        set2.add("other.txt", "2").unwrap();
        assert!(matches!(
            write_dir(&d, &set2, false),
            Err(OutputError::NotEmpty { .. })
        ));
        assert!(
            d.join("summary.json").exists(),
            "refusal must not touch the old run"
        );

        write_dir(&d, &set2, true).unwrap();
        assert!(
            !d.join("summary.json").exists(),
            "force replaces the directory whole"
        );
        assert_eq!(fs::read_to_string(d.join("other.txt")).unwrap(), "2");
        let leftovers: Vec<_> = fs::read_dir(d.parent().unwrap())
            .unwrap()
            .filter_map(|e| e.ok())
            .filter(|e| {
                e.file_name()
                    .to_string_lossy()
                    .contains(&format!("limbkit-out-a-{}.limbkit", std::process::id()))
            })
            .collect();
        assert!(leftovers.is_empty());
        fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn bad_names_are_rejected() {
        let mut set = OutputSet::new();
        assert!(set.add("../x", "").is_err());
        assert!(set.add("/etc/x", "").is_err());
        assert!(set.add("", "").is_err());
        set.add("a", "").unwrap();
        assert!(matches!(
            set.add("a", ""),
            Err(OutputError::Duplicate { .. })
        ));
    }

    #[test]
    fn a_file_in_the_way_is_refused() {
        let d = tmp("f");
        fs::write(&d, "x").unwrap();
        assert!(matches!(
            check_dir(&d, true),
            Err(OutputError::NotADirectory { .. })
        ));
        fs::remove_file(&d).unwrap();
    }
}
