//! Output folders that are complete or absent (issue #18, cases 7, 8, 13).
//!
//! A killed run, a full disk or a concurrent run used to leave a folder
//! that looked complete: one run's CSVs beside another's summary, rows cut
//! mid-line under their final names. Here a run writes into
//! `.NAME.tmp-PID` beside the target, holding `.NAME.lock`; [`OutputDir::commit`]
//! writes the manifest last and renames the folder into place.

use rayon::iter::{IntoParallelIterator, ParallelIterator};
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::collections::BTreeSet;
use std::fs::{self, OpenOptions};
use std::io::{ErrorKind, Read, Write};
use std::path::{Path, PathBuf};
use thiserror::Error;

/// File name of the manifest, written last into every output folder.
pub const MANIFEST: &str = "manifest.json";

/// Deepest folder nesting walked in an output folder (Ascent writes 2).
const MAX_WALK_DEPTH: usize = 16;

/// What to do with an existing target folder.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Overwrite {
    /// Replace it only when it is empty or its manifest lists every file
    /// in it (Ascent wrote all of it); refuse otherwise.
    Refuse,
    /// Write into it anyway: Ascent's files replace theirs by name, links
    /// among them are removed (never followed), other files stay.
    Force,
}

/// Why an output folder cannot be written.
#[derive(Debug, Error)]
pub enum OutputError {
    /// A file-system operation failed.
    #[error("{path}: {source}")]
    Io {
        /// What was being read or written.
        path: PathBuf,
        /// The system's error.
        source: std::io::Error,
    },
    /// The target holds a file Ascent did not write.
    #[error(
        "{path} holds {file}, which Ascent did not write (no manifest lists it); \
         choose another folder or pass --force"
    )]
    Foreign {
        /// The target folder.
        path: PathBuf,
        /// The first such file, relative to the folder.
        file: String,
    },
    /// The target is a symbolic link.
    #[error("{path} is a symbolic link: Ascent does not write through links")]
    Symlink {
        /// The target.
        path: PathBuf,
    },
    /// The target exists and is not a folder.
    #[error("{path} exists and is not a folder")]
    NotAFolder {
        /// The target.
        path: PathBuf,
    },
    /// Another run holds the lock.
    #[error("{path}: another run (process {pid}) is writing it; its lock is {lock}")]
    Locked {
        /// The target.
        path: PathBuf,
        /// The lock file.
        lock: PathBuf,
        /// The process id written in the lock.
        pid: String,
    },
    /// An input of the run lies inside the target, which would replace it.
    #[error("{path} holds the input {input}: write the output to another folder")]
    HoldsInput {
        /// The target.
        path: PathBuf,
        /// The input.
        input: PathBuf,
    },
}

fn io_error(path: &Path) -> impl FnOnce(std::io::Error) -> OutputError + '_ {
    move |source| OutputError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// The record of an output folder, written last.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Manifest {
    /// The command that wrote the folder, as given.
    pub command: String,
    /// Ascent's version.
    pub version: String,
    /// Every file but the manifest, sorted by path.
    pub files: Vec<ManifestEntry>,
}

/// One file of a [`Manifest`].
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ManifestEntry {
    /// Path relative to the folder, `/`-separated.
    pub path: String,
    /// Size, bytes.
    pub bytes: u64,
    /// SHA-256 of the content, lower-case hex (as `sha256sum` prints).
    pub sha256: String,
}

/// An output folder being written: write into [`OutputDir::path`], then
/// [`OutputDir::commit`]. Dropped without commit (an error, a panic), it
/// removes its staging folder and lock and leaves the target as it was.
#[derive(Debug)]
pub struct OutputDir {
    target: PathBuf,
    staging: PathBuf,
    lock: Option<PathBuf>,
    policy: Overwrite,
}

impl OutputDir {
    /// Starts writing `target`: checks it against `policy`, refuses one
    /// that holds any of `inputs`, takes the lock and creates the staging
    /// folder. Problems show here, before any work is done.
    pub fn begin(target: &Path, policy: Overwrite, inputs: &[&Path]) -> Result<Self, OutputError> {
        let target = std::path::absolute(target).map_err(io_error(target))?;
        let (parent, name) = match (target.parent(), target.file_name()) {
            (Some(p), Some(n)) => (p.to_path_buf(), n.to_string_lossy().into_owned()),
            _ => return Err(OutputError::NotAFolder { path: target }),
        };
        for input in inputs {
            let absolute = std::path::absolute(input).map_err(io_error(input))?;
            if absolute.starts_with(&target) {
                return Err(OutputError::HoldsInput {
                    path: target,
                    input: input.to_path_buf(),
                });
            }
        }
        fs::create_dir_all(&parent).map_err(io_error(&parent))?;
        let lock = take_lock(&parent.join(format!(".{name}.lock")), &target)?;
        let dir = Self {
            staging: parent.join(format!(".{name}.tmp-{}", std::process::id())),
            target,
            lock: Some(lock),
            policy,
        };
        // From here on, Drop releases the lock on any error.
        dir.check_target()?;
        if fs::symlink_metadata(&dir.staging).is_ok() {
            fs::remove_dir_all(&dir.staging).map_err(io_error(&dir.staging))?;
        }
        fs::create_dir(&dir.staging).map_err(io_error(&dir.staging))?;
        Ok(dir)
    }

    /// The folder to write into (the staging folder).
    pub fn path(&self) -> &Path {
        &self.staging
    }

    /// The folder the output ends up in.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Writes the manifest and moves the output into place; returns the
    /// manifest.
    pub fn commit(mut self, command: &str) -> Result<Manifest, OutputError> {
        let manifest = Manifest {
            command: command.to_string(),
            version: env!("CARGO_PKG_VERSION").to_string(),
            files: entries(&self.staging)?,
        };
        let path = self.staging.join(MANIFEST);
        let text = serde_json::to_string_pretty(&manifest).unwrap_or_default() + "\n";
        write_synced(&path, text.as_bytes())?;
        match self.target_state()? {
            Target::Absent => rename(&self.staging, &self.target)?,
            Target::Ascent => self.swap()?,
            Target::Foreign(file) if self.policy == Overwrite::Refuse => {
                // Someone put a file there while the run worked.
                return Err(OutputError::Foreign {
                    path: self.target.clone(),
                    file,
                });
            }
            Target::Foreign(_) => self.merge_into_target()?,
        }
        self.release_lock();
        Ok(manifest)
    }

    fn check_target(&self) -> Result<(), OutputError> {
        match self.target_state()? {
            Target::Foreign(file) if self.policy == Overwrite::Refuse => {
                Err(OutputError::Foreign {
                    path: self.target.clone(),
                    file,
                })
            }
            _ => Ok(()),
        }
    }

    fn target_state(&self) -> Result<Target, OutputError> {
        let meta = match fs::symlink_metadata(&self.target) {
            Err(e) if e.kind() == ErrorKind::NotFound => return Ok(Target::Absent),
            other => other.map_err(io_error(&self.target))?,
        };
        if meta.file_type().is_symlink() {
            return Err(OutputError::Symlink {
                path: self.target.clone(),
            });
        }
        if !meta.is_dir() {
            return Err(OutputError::NotAFolder {
                path: self.target.clone(),
            });
        }
        let listed = listed_files(&self.target);
        let mut files = Vec::new();
        walk(&self.target, "", 0, &mut files)?;
        Ok(
            match files
                .into_iter()
                .find(|f| !f.regular || !listed.contains(&f.rel))
            {
                Some(f) => Target::Foreign(f.rel),
                None => Target::Ascent,
            },
        )
    }

    /// Replaces an Ascent folder whole: the old one is moved aside, the new
    /// one renamed into place, the old one removed (links in it unlinked).
    fn swap(&self) -> Result<(), OutputError> {
        let old = self.staging.with_extension("old");
        rename(&self.target, &old)?;
        if let Err(e) = rename(&self.staging, &self.target) {
            // Put the old folder back: the target is never left missing.
            let _ = fs::rename(&old, &self.target);
            return Err(e);
        }
        fs::remove_dir_all(&old).map_err(io_error(&old))
    }

    /// `--force` into a folder with others' files: each file moved over its
    /// namesake (a link there is removed, not followed), others kept.
    fn merge_into_target(&self) -> Result<(), OutputError> {
        let mut files = Vec::new();
        walk(&self.staging, "", 0, &mut files)?;
        for f in files {
            let (from, to) = (self.staging.join(&f.rel), self.target.join(&f.rel));
            if let Some(dir) = to.parent() {
                fs::create_dir_all(dir).map_err(io_error(dir))?;
            }
            if fs::symlink_metadata(&to).is_ok_and(|m| m.file_type().is_symlink()) {
                fs::remove_file(&to).map_err(io_error(&to))?;
            }
            rename(&from, &to)?;
        }
        fs::remove_dir_all(&self.staging).map_err(io_error(&self.staging))
    }

    fn release_lock(&mut self) {
        if let Some(lock) = self.lock.take() {
            let _ = fs::remove_file(lock);
        }
    }
}

impl Drop for OutputDir {
    fn drop(&mut self) {
        if self.lock.is_some() {
            let _ = fs::remove_dir_all(&self.staging);
            self.release_lock();
        }
    }
}

/// What is at the target path now.
enum Target {
    Absent,
    /// Empty, or every file is listed in its manifest.
    Ascent,
    /// Holds this file (relative path) that no manifest lists, or a link.
    Foreign(String),
}

/// Takes the lock file, or says who holds it. A lock whose process is gone
/// (a killed run) is taken over.
fn take_lock(lock: &Path, target: &Path) -> Result<PathBuf, OutputError> {
    for _ in 0..2 {
        match OpenOptions::new().write(true).create_new(true).open(lock) {
            Ok(mut f) => {
                let pid = std::process::id().to_string();
                f.write_all(pid.as_bytes()).map_err(io_error(lock))?;
                return Ok(lock.to_path_buf());
            }
            Err(e) if e.kind() == ErrorKind::AlreadyExists => {
                let pid = fs::read_to_string(lock)
                    .unwrap_or_default()
                    .trim()
                    .to_string();
                if process_alive(&pid) {
                    return Err(OutputError::Locked {
                        path: target.to_path_buf(),
                        lock: lock.to_path_buf(),
                        pid,
                    });
                }
                fs::remove_file(lock).map_err(io_error(lock))?;
            }
            Err(e) => return Err(io_error(lock)(e)),
        }
    }
    Err(OutputError::Locked {
        path: target.to_path_buf(),
        lock: lock.to_path_buf(),
        pid: "unknown".into(),
    })
}

/// Whether a process id names a live process. Without `/proc` (not Linux)
/// every lock counts as held: a stale one is then removed by hand.
fn process_alive(pid: &str) -> bool {
    if !Path::new("/proc/self").exists() {
        return true;
    }
    !pid.is_empty() && pid.bytes().all(|b| b.is_ascii_digit()) && {
        Path::new("/proc").join(pid).exists()
    }
}

/// The files a folder's manifest lists (empty without a readable one).
fn listed_files(dir: &Path) -> BTreeSet<String> {
    let manifest: Option<Manifest> = fs::read_to_string(dir.join(MANIFEST))
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok());
    manifest
        .map(|m| {
            let files = m.files.into_iter().map(|e| e.path);
            files.chain([MANIFEST.to_string()]).collect()
        })
        .unwrap_or_default()
}

/// A file found in a folder.
struct Found {
    rel: String,
    /// A regular file (not a link, socket, …).
    regular: bool,
}

/// Every non-folder entry under `dir`, links not followed.
fn walk(dir: &Path, prefix: &str, depth: usize, out: &mut Vec<Found>) -> Result<(), OutputError> {
    for entry in fs::read_dir(dir).map_err(io_error(dir))? {
        let entry = entry.map_err(io_error(dir))?;
        let kind = entry.file_type().map_err(io_error(&entry.path()))?;
        let rel = format!("{prefix}{}", entry.file_name().to_string_lossy());
        if kind.is_dir() && depth < MAX_WALK_DEPTH {
            walk(&entry.path(), &format!("{rel}/"), depth + 1, out)?;
        } else {
            out.push(Found {
                rel,
                regular: kind.is_file(),
            });
        }
    }
    Ok(())
}

/// The manifest entries of every file in the staging folder, sorted.
fn entries(dir: &Path) -> Result<Vec<ManifestEntry>, OutputError> {
    let mut files = Vec::new();
    walk(dir, "", 0, &mut files)?;
    // Files are hashed side by side: the manifest is the last step of every
    // command, after the report set's megabytes are written.
    let mut out = files
        .into_par_iter()
        .filter(|f| f.rel != MANIFEST)
        .map(|f| {
            let path = dir.join(&f.rel);
            let (bytes, sha256) = digest(&path)?;
            Ok(ManifestEntry {
                path: f.rel,
                bytes,
                sha256,
            })
        })
        .collect::<Result<Vec<_>, OutputError>>()?;
    out.sort_by(|a, b| a.path.cmp(&b.path));
    Ok(out)
}

/// Size and SHA-256 (hex) of a file, read in blocks.
fn digest(path: &Path) -> Result<(u64, String), OutputError> {
    let mut file = fs::File::open(path).map_err(io_error(path))?;
    let mut hasher = Sha256::new();
    let mut block = vec![0u8; 1 << 16];
    let mut bytes = 0u64;
    loop {
        let n = file.read(&mut block).map_err(io_error(path))?;
        if n == 0 {
            break;
        }
        hasher.update(block.get(..n).unwrap_or_default());
        bytes += n as u64;
    }
    let hex = hasher
        .finalize()
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    Ok((bytes, hex))
}

/// Writes a file and flushes it to disk: the manifest is the mark of a
/// complete folder, so it must not be a cut-off file after a crash.
fn write_synced(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let mut f = fs::File::create(path).map_err(io_error(path))?;
    f.write_all(bytes).map_err(io_error(path))?;
    f.sync_all().map_err(io_error(path))
}

fn rename(from: &Path, to: &Path) -> Result<(), OutputError> {
    fs::rename(from, to).map_err(io_error(to))
}
