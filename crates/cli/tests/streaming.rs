//! `ascent process` reads, tracks and writes as a stream: its memory does
//! not grow with the radar file, and every row gets its record (issue 21,
//! "memory flat in the input"; issue 18, 12). That the streamed tables are
//! those of a run that held everything is `report`'s
//! `tables_written_as_the_run_goes_equal_those_written_at_the_end` and the
//! workspace's `one_pass_over_all_modes_equals_a_pass_per_mode`.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use crate::common::{ascent, folder_with_scenario};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// Densifies a radar CSV: between each station's consecutive rows (at most
/// `gap_s` apart), `k` rows interpolated linearly, in time order; comment
/// and header lines kept.
fn densify(src: &Path, dst: &Path, k: usize, gap_s: f64) -> usize {
    let text = std::fs::read_to_string(src).unwrap();
    let mut head = String::new();
    let mut by_station: Vec<(String, Vec<[f64; 4]>)> = Vec::new();
    for line in text.lines() {
        if !line.starts_with(|c: char| c.is_ascii_digit()) {
            head.push_str(line);
            head.push('\n');
            continue;
        }
        let cells: Vec<&str> = line.split(',').collect();
        let value = |i: usize| cells[i].parse::<f64>().unwrap_or(f64::NAN);
        let row = [value(0), value(2), value(3), value(4)];
        match by_station.iter_mut().find(|(s, _)| s == cells[1]) {
            Some((_, rows)) => rows.push(row),
            None => by_station.push((cells[1].to_string(), vec![row])),
        }
    }
    let mut rows: Vec<(f64, usize, [f64; 3])> = Vec::new();
    for (s, (_, list)) in by_station.iter().enumerate() {
        for pair in list.windows(2) {
            let (a, b) = (pair[0], pair[1]);
            let steps = if b[0] - a[0] <= gap_s { k } else { 1 };
            for j in 0..steps {
                let f = j as f64 / steps as f64;
                let at = |i: usize| a[i] + f * (b[i] - a[i]);
                rows.push((at(0), s, [at(1), at(2), at(3)]));
            }
        }
    }
    rows.sort_by(|a, b| a.0.total_cmp(&b.0));
    let cell = |v: f64| {
        if v.is_nan() {
            String::new()
        } else {
            format!("{v:?}")
        }
    };
    let mut out = head;
    for (t, s, v) in &rows {
        let name = &by_station[*s].0;
        out.push_str(&format!(
            "{t:?},{name},{},{},{}\n",
            cell(v[0]),
            cell(v[1]),
            cell(v[2])
        ));
    }
    std::fs::write(dst, out).unwrap();
    rows.len()
}

/// Runs `ascent process` in radar mode; its peak resident memory, kB:
/// GNU time's maximum RSS where `/usr/bin/time` exists, else Linux
/// `VmHWM` read until the process ends (it only grows; the last
/// milliseconds can be missed).
fn process_peak_kb(sim: &Path, radar: &Path, out: &Path, extra: &[&Path]) -> u64 {
    let s = |name: &str| sim.join(name).to_str().unwrap().to_string();
    let time = Path::new("/usr/bin/time");
    let mut command = if time.exists() {
        let mut c = Command::new(time);
        c.args(["-f", "%M"]).arg(env!("CARGO_BIN_EXE_ascent"));
        c
    } else {
        Command::new(env!("CARGO_BIN_EXE_ascent"))
    };
    let mut child = command
        .args(["process", "--nominal", &s("nominal.csv")])
        .args(["--stations", &s("stations.csv"), "--mode", "radar"])
        .arg("--radar")
        .arg(radar)
        .args(
            extra
                .iter()
                .flat_map(|table| [Path::new("--nominal"), table]),
        )
        .arg("--out")
        .arg(out)
        .stdout(Stdio::null())
        .stderr(if time.exists() {
            Stdio::piped()
        } else {
            Stdio::null()
        })
        .spawn()
        .unwrap();
    if time.exists() {
        let out = child.wait_with_output().unwrap();
        assert!(
            out.status.success(),
            "process failed on {}",
            radar.display()
        );
        let text = String::from_utf8_lossy(&out.stderr);
        return text.lines().last().unwrap().trim().parse().unwrap();
    }
    let mut peak_kb = 0;
    loop {
        let status = std::fs::read_to_string(format!("/proc/{}/status", child.id()));
        let hwm = status.ok().and_then(|text| {
            let line = text.lines().find(|l| l.starts_with("VmHWM:"))?.to_string();
            line.split_whitespace().nth(1)?.parse::<u64>().ok()
        });
        peak_kb = peak_kb.max(hwm.unwrap_or(0));
        if let Some(status) = child.try_wait().unwrap() {
            assert!(status.success(), "process failed on {}", radar.display());
            return peak_kb;
        }
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
}

/// A launch of the default scenario (with `extra` TOML) simulated in a
/// folder of its own, and its radar rows densified: 2 s between a
/// station's rows, 40 steps of 50 ms, ≈ 48 000 rows. The folder, the
/// simulation, the dense file and its row count.
fn dense_launch(tag: &str, extra: &str) -> (PathBuf, PathBuf, PathBuf, usize) {
    let (dir, scenario) = folder_with_scenario(tag);
    let toml = std::fs::read_to_string(&scenario).unwrap() + extra;
    std::fs::write(&scenario, toml).unwrap();
    let sim = dir.join("sim");
    let sc = scenario.to_str().unwrap();
    let (code, _, err) = ascent(&["simulate", "--scenario", sc, "--out", sim.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let dense = dir.join("dense.csv");
    let rows = densify(&sim.join("radar.csv"), &dense, 40, 2.5);
    assert!(rows > 40_000, "{rows} rows");
    (dir, sim, dense, rows)
}

#[test]
fn process_memory_does_not_grow_with_the_radar_file() {
    let (dir, sim, dense, rows) = dense_launch("streaming", "");
    let small_kb = process_peak_kb(&sim, &sim.join("radar.csv"), &dir.join("small"), &[]);
    let dense_kb = process_peak_kb(&sim, &dense, &dir.join("dense"), &[]);
    // Before, every row and record was held: ≈ 670 bytes a row, 40× the
    // rows gave ≈ 45 MB against 13 MB.
    assert!(
        dense_kb < 2 * small_kb,
        "{rows} rows: peak {dense_kb} kB against {small_kb} kB for the flight's own file"
    );
    let measured = std::fs::read_to_string(dir.join("dense/measurements_radar.csv")).unwrap();
    assert_eq!(measured.lines().count(), rows + 1, "a record per row");
    std::fs::remove_dir_all(&dir).ok();
}

/// The same with a bank of two tables (`--nominal` twice): each table's
/// rows are written to its own files as it runs and the chosen table's
/// kept (before, the run held the measurements and both tables' rows).
#[test]
fn a_bank_run_memory_does_not_grow_with_the_radar_file() {
    let contingency = "\n[contingency]\nat_s = 400.0\nstage = \"upper\"\nthrust_rel = -0.2\n";
    let (dir, sim, dense, rows) = dense_launch("streaming_bank", contingency);
    let table = sim.join("nominal_contingency.csv");
    let small_kb = process_peak_kb(&sim, &sim.join("radar.csv"), &dir.join("small"), &[&table]);
    let dense_kb = process_peak_kb(&sim, &dense, &dir.join("dense"), &[&table]);
    // Before: 22 MB for the flight's own file, 70 MB for 40 times its rows.
    assert!(
        dense_kb < 2 * small_kb,
        "{rows} rows: peak {dense_kb} kB against {small_kb} kB for the flight's own file"
    );
    let out = dir.join("dense");
    let measured = std::fs::read_to_string(out.join("measurements_radar.csv")).unwrap();
    assert_eq!(measured.lines().count(), rows + 1, "a record per row");
    let summary = std::fs::read_to_string(out.join("summary.json")).unwrap();
    assert!(
        summary.contains("nominal_contingency.csv"),
        "the bank's record"
    );
    let left: Vec<_> = std::fs::read_dir(&out)
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|name| name.starts_with('.'))
        .collect();
    assert!(left.is_empty(), "the tables' folders are gone: {left:?}");
    std::fs::remove_dir_all(&dir).ok();
}

/// A gzipped radar file of stations one after another: its text goes to a
/// temporary file for the stations' readers; with no temporary folder to
/// write to, it is read whole instead, and the tables are the same.
#[test]
fn a_compressed_station_file_needs_no_temporary_folder() {
    let (dir, scenario) = folder_with_scenario("streaming_tmpdir");
    let sim = dir.join("sim");
    let sc = scenario.to_str().unwrap();
    let (code, _, err) = ascent(&["simulate", "--scenario", sc, "--out", sim.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    // The rows by station (the file's order within each), then gzipped.
    let text = std::fs::read_to_string(sim.join("radar.csv")).unwrap();
    let (head, rows): (Vec<&str>, Vec<&str>) = text
        .lines()
        .partition(|l| !l.starts_with(|c: char| c.is_ascii_digit()));
    let mut rows = rows;
    rows.sort_by_key(|l| l.split(',').nth(1).unwrap_or("").to_string());
    let blocks = head.iter().chain(&rows).map(|l| format!("{l}\n"));
    let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
    std::io::Write::write_all(&mut gz, blocks.collect::<String>().as_bytes()).unwrap();
    let radar = dir.join("blocks.csv.gz");
    std::fs::write(&radar, gz.finish().unwrap()).unwrap();
    let run = |out: &str, tmpdir: &Path| {
        let s = |name: &str| sim.join(name);
        let status = Command::new(env!("CARGO_BIN_EXE_ascent"))
            .args(["process", "--mode", "radar", "--nominal"])
            .arg(s("nominal.csv"))
            .arg("--stations")
            .arg(s("stations.csv"))
            .arg("--radar")
            .arg(&radar)
            .arg("--out")
            .arg(dir.join(out))
            .env("TMPDIR", tmpdir)
            .stdout(Stdio::null())
            .status()
            .unwrap();
        assert!(status.success(), "TMPDIR={}", tmpdir.display());
        let table = |name: &str| std::fs::read_to_string(dir.join(out).join(name)).unwrap();
        (
            table("measurements_radar.csv"),
            table("deviations_radar.csv"),
        )
    };
    let streamed = run("streamed", &dir);
    let whole = run("whole", &dir.join("no such folder"));
    assert!(streamed.0.lines().count() > 1000);
    assert_eq!(streamed, whole);
    std::fs::remove_dir_all(&dir).ok();
}
