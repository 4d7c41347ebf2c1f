//! Structure-aware inputs (issue 18): a real file of one of the contract's
//! readers, reshaped the ways hostile files are: elements nested thousands
//! deep, lines longer than any limit, gzip (several members, cut short,
//! bombs of repeated bytes), bytes inserted, the file cut. Each reshaped
//! file goes through the whole-file path (`ascent_io::text::utf8`, then
//! the reader) and, for the radar CSV and the TDM in KVN, the streaming
//! path (`ascent_io::lines::Utf8Lines` → `RadarCsvRows` or
//! `TdmKvnSegments`), which must accept no file the whole-file path
//! refuses and give the same measurements.
#![no_main]

use ascent_fuzz::{epoch, SOURCE};
use ascent_io::lines::Utf8Lines;
use ascent_radar::csv::{read_radar_csv, RadarCsvRows};
use ascent_radar::measurement::RadarMeasurement;
use libfuzzer_sys::arbitrary::{self, Arbitrary};
use libfuzzer_sys::fuzz_target;
use std::io::Write;

/// Longest line or nesting the target builds: beyond every limit
/// (`MAX_LINE_BYTES` 1 MiB, `MAX_XML_DEPTH` 64), not beyond reason.
const MAX_BUILT_LINE: usize = 3 << 19;
const MAX_DEPTH: usize = 30_000;

#[derive(Debug, Arbitrary)]
enum Reader {
    RadarCsv,
    Tdm,
    Nominal,
    Stations,
    Pvt,
}

#[derive(Debug, Arbitrary)]
enum Edit {
    /// `depth` elements named after `name` opened (and maybe closed) at `at`.
    Nest {
        at: u16,
        depth: u16,
        name: u8,
        close: bool,
    },
    /// A line of `len` copies of `byte` at `at`, with or without newline.
    LongLine {
        at: u16,
        byte: u8,
        len: u32,
        newline: bool,
    },
    /// Bytes inserted at `at`.
    Insert { at: u16, bytes: Vec<u8> },
    /// The file cut at `at`.
    Cut { at: u16 },
    /// A byte-order mark first.
    Bom,
}

#[derive(Debug, Arbitrary)]
struct Gzip {
    members: u8,
    level: u8,
    /// Bytes of the compressed stream cut off its end.
    cut: u8,
    /// Bytes of zeros appended before compressing (a bomb).
    zeros: u32,
}

#[derive(Debug, Arbitrary)]
struct Input {
    reader: Reader,
    seed: u8,
    edits: Vec<Edit>,
    gzip: Option<Gzip>,
}

/// Two receiver fixes as `ascent simulate` writes them (σ only).
const PVT: &[u8] = b"# epoch: 2020-06-25T06:00:18 GPST\n\
time_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,sigma_pos_m,sigma_vel_mps\n\
1.0,1994350.1,3972228.7,4559135.7,1.07,2.25,2.66,0.77,0.036\n\
2.0,1994349.9,3972232.5,4559138.6,2.19,4.55,5.36,0.77,0.036\n";

fn seed(reader: &Reader, k: u8) -> &'static [u8] {
    let tdm: [&[u8]; 3] = [
        include_bytes!("../../testdata/ccsds/TDMExample6.xml"),
        include_bytes!("../../testdata/ccsds/TDMExample2.txt"),
        include_bytes!("../../testdata/ccsds/TDMExample4.txt"),
    ];
    match reader {
        Reader::RadarCsv => include_bytes!("../../testdata/radar/radar_small.csv"),
        Reader::Tdm => tdm[k as usize % tdm.len()],
        Reader::Nominal => include_bytes!("../../testdata/nominal/two_cubic_arcs_ssk.csv"),
        Reader::Stations => include_bytes!("../../testdata/radar/stations.csv"),
        Reader::Pvt => PVT,
    }
}

fn apply(bytes: &mut Vec<u8>, edit: &Edit) {
    let at = |a: u16, len: usize| (a as usize).min(len);
    match edit {
        Edit::Nest {
            at: a,
            depth,
            name,
            close,
        } => {
            let depth = (*depth as usize).min(MAX_DEPTH);
            let tag = format!("e{}", name % 4);
            let mut nest = format!("<{tag}>").repeat(depth);
            if *close {
                nest.push_str(&format!("</{tag}>").repeat(depth));
            }
            let i = at(*a, bytes.len());
            bytes.splice(i..i, nest.into_bytes());
        }
        Edit::LongLine {
            at: a,
            byte,
            len,
            newline,
        } => {
            let mut line = vec![*byte; (*len as usize) % MAX_BUILT_LINE];
            if *newline {
                line.push(b'\n');
            }
            let i = at(*a, bytes.len());
            bytes.splice(i..i, line);
        }
        Edit::Insert { at: a, bytes: b } => {
            let i = at(*a, bytes.len());
            bytes.splice(i..i, b.iter().copied());
        }
        Edit::Cut { at: a } => bytes.truncate(at(*a, bytes.len())),
        Edit::Bom => {
            bytes.splice(0..0, *b"\xEF\xBB\xBF");
        }
    }
}

fn gzip(plain: &[u8], g: &Gzip) -> Vec<u8> {
    let mut out = Vec::new();
    let members = 1 + g.members as usize % 3;
    let mut zeros = vec![0u8; (g.zeros as usize) % (20 << 20)];
    let mut data = plain.to_vec();
    data.append(&mut zeros);
    let chunk = data.len().div_ceil(members).max(1);
    for part in data.chunks(chunk) {
        let level = flate2::Compression::new(u32::from(g.level % 10));
        let mut e = flate2::write::GzEncoder::new(Vec::new(), level);
        let _ = e.write_all(part);
        out.extend(e.finish().unwrap_or_default());
    }
    out.truncate(out.len().saturating_sub(g.cut as usize % 16));
    out
}

/// What two readings of one row must agree on (bits, so that a NaN
/// compares equal to itself).
type RowKey = (String, String, [Option<u64>; 3], usize);

fn key(m: &RadarMeasurement) -> RowKey {
    let bits = |v: Option<f64>| v.map(f64::to_bits);
    let values = [bits(m.range_m), bits(m.az_rad), bits(m.el_rad)];
    (
        m.epoch.to_string(),
        m.station.clone(),
        values,
        m.origin.line,
    )
}

/// The streaming radar CSV path: the rows' keys when it reads the file.
fn radar_streamed(bytes: &[u8]) -> Option<Vec<RowKey>> {
    let mut lines =
        Utf8Lines::from_reader(std::io::Cursor::new(bytes.to_vec()), bytes.len() as u64).ok()?;
    let mut rows = RadarCsvRows::new(SOURCE, Some(epoch()));
    let mut keys = Vec::new();
    while let Some(line) = lines.next_line() {
        let (n, text) = line.ok()?;
        keys.extend(rows.line(n, text).ok()?.as_ref().map(key));
    }
    rows.finish().ok()?;
    Some(keys)
}

/// The streaming TDM (KVN) path: the measurements' keys, segment by
/// segment, when it reads the file.
fn tdm_streamed(bytes: &[u8]) -> Option<Vec<RowKey>> {
    let mut lines =
        Utf8Lines::from_reader(std::io::Cursor::new(bytes.to_vec()), bytes.len() as u64).ok()?;
    let mut segments = ascent_radar::tdm::TdmKvnSegments::new(SOURCE);
    let mut keys = Vec::new();
    while let Some(line) = lines.next_line() {
        let (n, text) = line.ok()?;
        if let Some(segment) = segments.line(n, text).ok()? {
            keys.extend(segment.radar_measurements(SOURCE).measurements.iter().map(key));
        }
    }
    segments.finish().ok()?;
    Some(keys)
}

fuzz_target!(|input: Input| {
    let mut bytes = seed(&input.reader, input.seed).to_vec();
    for edit in input.edits.iter().take(8) {
        apply(&mut bytes, edit);
    }
    if let Some(g) = &input.gzip {
        bytes = gzip(&bytes, g);
    }
    let whole = ascent_io::text::utf8(&bytes);
    match input.reader {
        Reader::RadarCsv => {
            let read = whole
                .as_ref()
                .ok()
                .and_then(|t| read_radar_csv(t, SOURCE, Some(epoch())).ok());
            if let Some(keys) = radar_streamed(&bytes) {
                let whole = read.expect("the stream read a file the whole-file path refuses");
                let whole: Vec<RowKey> = whole.measurements.iter().map(key).collect();
                assert_eq!(keys, whole, "stream and whole file differ");
            }
        }
        Reader::Tdm => {
            let read = whole
                .as_ref()
                .ok()
                .and_then(|t| ascent_radar::tdm::read_tdm(t, SOURCE).ok());
            if let Some(keys) = tdm_streamed(&bytes) {
                let whole = read.expect("the stream read a TDM the whole-file path refuses");
                let whole = whole.radar_measurements(SOURCE).measurements;
                let whole: Vec<RowKey> = whole.iter().map(key).collect();
                assert_eq!(keys, whole, "stream and whole TDM differ");
            }
            let _ = ascent_radar::inspect::inspect(&bytes, SOURCE, None);
        }
        Reader::Nominal => {
            if let Ok(text) = &whole {
                let _ = ascent_core::nominal::Nominal::from_csv(text, SOURCE, None);
            }
        }
        Reader::Stations => {
            if let Ok(text) = &whole {
                let _ = ascent_radar::station::read_stations_csv(text, SOURCE);
            }
        }
        Reader::Pvt => {
            if let Ok(text) = &whole {
                let _ = ascent_track::files::load_pvt(text, SOURCE, Some(epoch()));
            }
        }
    }
});
