//! Writing a study's output directory all at once.
//!
//! A study builds its files in memory as an [`OutputSet`] (the numeric modules never touch the
//! file system); [`write_dir`] then writes them into a hidden staging directory next to the
//! target and renames it into place, so a reader never sees a half-written directory and a
//! failed run leaves nothing behind. An existing non-empty directory is refused unless `force`
//! is set; with `force` it is replaced as a whole. The final check and rename run under a lock
//! file beside the target, so two concurrent runs cannot both claim it; a symlinked target is
//! followed, never replaced.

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
    /// Another limbkit run is writing the same directory right now.
    #[error("output directory {} is being written by another limbkit run (lock {}); wait for it or choose another directory", path.display(), lock.display())]
    Busy {
        /// The directory.
        path: PathBuf,
        /// The lock file.
        lock: PathBuf,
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
/// directory, or `force` is set. A symlink is followed (a dangling one is refused).
///
/// # Errors
/// [`OutputError::NotEmpty`] or [`OutputError::NotADirectory`].
pub fn check_dir(dir: &Path, force: bool) -> Result<(), OutputError> {
    let dir = &resolve(dir)?;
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

/// Takes the lock `.<name>.limbkit-lock` beside the target (created with `create_new`, so of
/// two runs exactly one holds it); a lock left by a process that no longer runs is taken over.
/// The lock file is removed when the guard drops.
struct Lock {
    path: PathBuf,
}

impl Lock {
    fn take(parent: &Path, name: &str, dir: &Path) -> Result<Self, OutputError> {
        let path = parent.join(format!(".{name}.limbkit-lock"));
        for _ in 0..2 {
            match fs::OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(&path)
            {
                Ok(mut f) => {
                    use std::io::Write;
                    let _ = write!(f, "{}", std::process::id());
                    return Ok(Self { path });
                }
                Err(e) if e.kind() == io::ErrorKind::AlreadyExists => {
                    if !Self::stale(&path) {
                        return Err(OutputError::Busy {
                            path: dir.to_path_buf(),
                            lock: path,
                        });
                    }
                    let _ = fs::remove_file(&path);
                }
                Err(e) => return Err(io_err(&path)(e)),
            }
        }
        Err(OutputError::Busy {
            path: dir.to_path_buf(),
            lock: path,
        })
    }

    /// `true` when the lock names a process that is gone (Linux: no `/proc/<pid>`).
    fn stale(path: &Path) -> bool {
        let Ok(text) = fs::read_to_string(path) else {
            return false;
        };
        match text.trim().parse::<u32>() {
            Ok(pid) => {
                Path::new("/proc/self").exists() && !Path::new(&format!("/proc/{pid}")).exists()
            }
            // A lock being written this instant holds no pid yet: not stale.
            Err(_) => false,
        }
    }
}

impl Drop for Lock {
    fn drop(&mut self) {
        let _ = fs::remove_file(&self.path);
    }
}

/// The directory a `--out` path names: a symlink is followed to its target (never replaced);
/// a dangling one is refused.
fn resolve(dir: &Path) -> Result<PathBuf, OutputError> {
    match fs::symlink_metadata(dir) {
        Ok(m) if m.file_type().is_symlink() => fs::canonicalize(dir).map_err(io_err(dir)),
        _ => Ok(dir.to_path_buf()),
    }
}

/// Writes `set` into `dir` atomically: all files appear together or none do.
///
/// The files are written into a staging directory beside `dir` and renamed into place; an
/// existing `dir` (empty, or any with `force`) is replaced as a whole. The check and the
/// rename happen under a lock file beside `dir`, so of two runs writing the same `dir` without
/// `force` exactly one succeeds and the other gets [`OutputError::NotEmpty`] or
/// [`OutputError::Busy`]. A symlinked `dir` is followed: its target is written, the link kept.
///
/// # Errors
/// [`OutputError`] if `dir` is refused (see [`check_dir`]), another run holds the lock, or the
/// OS fails; the staging directory is removed on failure.
pub fn write_dir(dir: &Path, set: &OutputSet, force: bool) -> Result<(), OutputError> {
    let dir = &resolve(dir)?;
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
    static RUN: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let run = RUN.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let pid = format!("{}-{run}", std::process::id());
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
        let _lock = Lock::take(&parent, &name, dir)?;
        // Checked again under the lock: another run may have written `dir` meanwhile.
        check_dir(dir, force)?;
        if fs::symlink_metadata(dir).is_ok() {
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
    fn concurrent_writers_without_force_one_wins() {
        for round in 0..20 {
            let d = tmp(&format!("race{round}"));
            let wins: Vec<bool> = std::thread::scope(|sc| {
                let hs: Vec<_> = (0..2)
                    .map(|k| {
                        let d = &d;
                        sc.spawn(move || {
                            let mut set = OutputSet::new();
                            set.add("who.txt", format!("{k}")).unwrap();
                            write_dir(d, &set, false).is_ok()
                        })
                    })
                    .collect();
                hs.into_iter().map(|h| h.join().unwrap()).collect()
            });
            assert_eq!(wins.iter().filter(|w| **w).count(), 1, "round {round}");
            let who = fs::read_to_string(d.join("who.txt")).unwrap();
            let winner = wins.iter().position(|w| *w).unwrap();
            assert_eq!(who, winner.to_string());
            fs::remove_dir_all(&d).unwrap();
        }
    }

    #[test]
    fn a_symlinked_target_is_followed_not_replaced() {
        let target = tmp("symtarget");
        let link = tmp("symlink");
        fs::create_dir(&target).unwrap();
        std::os::unix::fs::symlink(&target, &link).unwrap();
        let mut set = OutputSet::new();
        set.add("a.txt", "1").unwrap();
        write_dir(&link, &set, false).unwrap();
        assert!(
            fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert_eq!(fs::read_to_string(target.join("a.txt")).unwrap(), "1");
        fs::remove_file(&link).unwrap();
        fs::remove_dir_all(&target).unwrap();
    }

    #[test]
    fn a_held_lock_refuses_and_a_stale_one_is_taken_over() {
        let d = tmp("lock");
        let parent = d.parent().unwrap();
        let name = d.file_name().unwrap().to_string_lossy().into_owned();
        let lock = parent.join(format!(".{name}.limbkit-lock"));
        let mut set = OutputSet::new();
        set.add("a.txt", "1").unwrap();
        // Held by this (live) process.
        fs::write(&lock, std::process::id().to_string()).unwrap();
        assert!(matches!(
            write_dir(&d, &set, false),
            Err(OutputError::Busy { .. })
        ));
        assert!(!d.exists());
        // Left by a process that no longer exists (pid above the kernel's maximum).
        fs::write(&lock, "4294967295").unwrap();
        write_dir(&d, &set, false).unwrap();
        assert!(!lock.exists());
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
