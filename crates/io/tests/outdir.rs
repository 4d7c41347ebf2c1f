//! Output folders: complete or absent, never over others' files, never
//! through links, one run at a time (issue #18, cases 7, 8, 13).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ascent_io::{Manifest, OutputDir, OutputError, Overwrite, MANIFEST};
use std::fs;
use std::path::{Path, PathBuf};

/// A fresh folder for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ascent-io-{name}-{}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    dir
}

fn run(target: &Path, policy: Overwrite, files: &[(&str, &str)]) -> Result<Manifest, OutputError> {
    let dir = OutputDir::begin(target, policy, &[])?;
    for (name, text) in files {
        let path = dir.path().join(name);
        fs::create_dir_all(path.parent().unwrap()).unwrap();
        fs::write(path, text).unwrap();
    }
    dir.commit("test")
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn a_committed_folder_has_a_manifest_with_sha256_and_nothing_is_left_beside_it() {
    let root = scratch("fresh");
    let out = root.join("run");
    let m = run(
        &out,
        Overwrite::Refuse,
        &[("a.txt", "abc"), ("figures/b.svg", "")],
    )
    .unwrap();
    assert_eq!(names(&out), ["a.txt", "figures", MANIFEST]);
    // SHA-256 test vectors of FIPS 180-2 ("abc") and of the empty string.
    assert_eq!(m.files[0].path, "a.txt");
    assert_eq!(m.files[0].bytes, 3);
    assert_eq!(
        m.files[0].sha256,
        "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
    );
    assert_eq!(m.files[1].path, "figures/b.svg");
    assert_eq!(
        m.files[1].sha256,
        "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855"
    );
    let back: Manifest =
        serde_json::from_str(&fs::read_to_string(out.join(MANIFEST)).unwrap()).unwrap();
    assert_eq!(back, m);
    assert_eq!(names(&root), ["run"], "no staging folder or lock left");
}

#[test]
fn a_second_run_replaces_an_ascent_folder_whole() {
    let root = scratch("replace");
    let out = root.join("run");
    run(
        &out,
        Overwrite::Refuse,
        &[("seed1.csv", "1"), ("summary.json", "1")],
    )
    .unwrap();
    run(&out, Overwrite::Refuse, &[("summary.json", "2")]).unwrap();
    // Before: seed 1's CSVs stayed beside seed 2's summary.
    assert_eq!(names(&out), [MANIFEST, "summary.json"]);
    assert_eq!(fs::read_to_string(out.join("summary.json")).unwrap(), "2");
}

#[test]
fn a_users_own_files_are_refused_unless_forced_and_then_kept() {
    let root = scratch("foreign");
    let out = root.join("sim1");
    fs::create_dir_all(&out).unwrap();
    fs::write(out.join("radar.csv"), "mine").unwrap();
    fs::write(out.join("notes.txt"), "mine too").unwrap();
    let err = run(&out, Overwrite::Refuse, &[("radar.csv", "ascent")]).unwrap_err();
    assert!(matches!(err, OutputError::Foreign { .. }), "{err}");
    assert!(err.to_string().contains("--force"), "{err}");
    assert_eq!(fs::read_to_string(out.join("radar.csv")).unwrap(), "mine");
    assert_eq!(names(&root), ["sim1"]);
    run(&out, Overwrite::Force, &[("radar.csv", "ascent")]).unwrap();
    assert_eq!(fs::read_to_string(out.join("radar.csv")).unwrap(), "ascent");
    assert_eq!(
        fs::read_to_string(out.join("notes.txt")).unwrap(),
        "mine too"
    );
}

#[test]
fn links_are_never_written_through() {
    let root = scratch("links");
    let victim = root.join("victim.txt");
    fs::write(&victim, "precious").unwrap();
    // A planted link in the target folder.
    let out = root.join("run");
    fs::create_dir_all(&out).unwrap();
    std::os::unix::fs::symlink(&victim, out.join("summary.json")).unwrap();
    let err = run(&out, Overwrite::Refuse, &[("summary.json", "x")]).unwrap_err();
    assert!(matches!(err, OutputError::Foreign { .. }), "{err}");
    run(&out, Overwrite::Force, &[("summary.json", "x")]).unwrap();
    assert_eq!(fs::read_to_string(&victim).unwrap(), "precious");
    assert!(!fs::symlink_metadata(out.join("summary.json"))
        .unwrap()
        .file_type()
        .is_symlink());
    // The target itself a link.
    let link = root.join("linked");
    std::os::unix::fs::symlink(root.join("elsewhere"), &link).unwrap();
    let err = run(&link, Overwrite::Force, &[]).unwrap_err();
    assert!(matches!(err, OutputError::Symlink { .. }), "{err}");
}

#[test]
fn a_failed_run_leaves_the_old_folder_and_no_debris() {
    let root = scratch("failed");
    let out = root.join("run");
    run(&out, Overwrite::Refuse, &[("summary.json", "good")]).unwrap();
    {
        let dir = OutputDir::begin(&out, Overwrite::Refuse, &[]).unwrap();
        fs::write(dir.path().join("summary.json"), "half").unwrap();
        // Dropped without commit: an error, a full disk, a panic.
    }
    assert_eq!(
        fs::read_to_string(out.join("summary.json")).unwrap(),
        "good"
    );
    assert_eq!(names(&root), ["run"]);
}

#[test]
fn two_runs_on_one_folder_the_second_is_refused_and_a_dead_runs_lock_is_taken_over() {
    let root = scratch("lock");
    let out = root.join("run");
    let first = OutputDir::begin(&out, Overwrite::Refuse, &[]).unwrap();
    let err = OutputDir::begin(&out, Overwrite::Force, &[]).unwrap_err();
    assert!(matches!(err, OutputError::Locked { .. }), "{err}");
    first.commit("first").unwrap();
    // A lock left by a process that no longer exists.
    fs::write(root.join(".run.lock"), "4000000000").unwrap();
    run(&out, Overwrite::Refuse, &[("a", "b")]).unwrap();
}

#[test]
fn an_output_folder_that_holds_an_input_is_refused() {
    let root = scratch("input");
    let out = root.join("sim1");
    let input = out.join("radar.csv");
    let err = OutputDir::begin(&out, Overwrite::Force, &[&input]).unwrap_err();
    assert!(matches!(err, OutputError::HoldsInput { .. }), "{err}");
    assert!(OutputDir::begin(&root.join("run1"), Overwrite::Refuse, &[&input]).is_ok());
}
