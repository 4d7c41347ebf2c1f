//! Helpers of the binary's tests: run `ascent`, make scratch folders.
#![allow(dead_code, clippy::unwrap_used, clippy::expect_used)]

use std::process::Command;

/// Runs `ascent ARGS` from the project root: exit code, stdout, stderr.
pub fn ascent(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_ascent"))
        .args(args)
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A fresh folder `ascent-TAG-PID` under the temp dir.
pub fn fresh_folder(tag: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("ascent-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A fresh folder `ascent-TAG-PID` under the temp dir, with the default
/// scenario written into it; returns the folder and the scenario's path.
pub fn folder_with_scenario(tag: &str) -> (std::path::PathBuf, std::path::PathBuf) {
    let dir = fresh_folder(tag);
    let scenario = dir.join("scenario.toml");
    std::fs::write(&scenario, ascent(&["scenario", "default"]).1).unwrap();
    (dir, scenario)
}
