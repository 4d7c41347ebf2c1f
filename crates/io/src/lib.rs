//! Input and output plumbing shared by Ascent's commands.
//!
//! [`text`]: input files as text within limits (size, compression
//! ratio), plain, gzip or Unix `compress` ([`lzw`]), a byte-order mark
//! dropped, as UTF-8 or as ASCII.
//!
//! [`lines`]: the same, line by line in bounded memory, for inputs too
//! large to hold.
//!
//! [`outdir`]: an output folder is complete or absent. A run writes into a
//! staging folder beside `--out`, under a lock; when everything is written
//! it adds a manifest (files, sizes, SHA-256, command, version) and renames
//! the folder into place. A folder holding files Ascent did not write is
//! refused unless forced, and links are never written through.
//!
//! ```
//! use ascent_io::{OutputDir, Overwrite};
//! let parent = std::env::temp_dir().join(format!("ascent-io-doc-{}", std::process::id()));
//! let out = parent.join("run1");
//! let dir = OutputDir::begin(&out, Overwrite::Refuse, &[])?;
//! std::fs::write(dir.path().join("summary.json"), "{}\n").map_err(|e| e.to_string())?;
//! let manifest = dir.commit("ascent demo")?;
//! assert_eq!(manifest.files[0].path, "summary.json");
//! assert!(out.join("manifest.json").is_file());
//! # std::fs::remove_dir_all(&parent).ok();
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![forbid(unsafe_code)]

pub mod lines;
pub mod lzw;
pub mod outdir;
pub mod text;

pub use outdir::{Manifest, ManifestEntry, OutputDir, OutputError, Overwrite, MANIFEST};
