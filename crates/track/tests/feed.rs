//! The batch feed: a radar CSV read as it is tracked gives the very
//! measurements, in the very order, of the file read whole.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ascent_track::feed::{Feed, RadarCsvStream, Source, TdmStream};
use ascent_track::files::load_radar;
use ascent_track::{merge_by_time, Measurement};
use std::path::{Path, PathBuf};

fn file(name: &str, text: &str) -> PathBuf {
    bytes_file(name, text.as_bytes())
}

fn bytes_file(name: &str, bytes: &[u8]) -> PathBuf {
    let path = std::env::temp_dir().join(format!("ascent-feed-{}-{name}", std::process::id()));
    std::fs::write(&path, bytes).unwrap();
    path
}

/// What a comparison needs of a measurement: its tag and its file line.
fn keys(ms: &[Measurement]) -> Vec<(String, String)> {
    ms.iter()
        .map(|m| (m.epoch.to_string(), m.origin.clone()))
        .collect()
}

fn streamed(path: &Path, name: &str) -> Option<Vec<Measurement>> {
    let stream = RadarCsvStream::open(path, name, None).unwrap()?;
    let feed = Feed::new(vec![Source::RadarCsv(Box::new(stream))]).unwrap();
    Some(feed.collect::<Result<_, _>>().unwrap())
}

const HEAD: &str = "# epoch: 2024-03-20T12:00:00 UTC\ntime_s,station,range_m\n";

/// `text` gzipped, in a file.
fn gzip_file(name: &str, text: &str) -> PathBuf {
    let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
    std::io::Write::write_all(&mut gz, text.as_bytes()).unwrap();
    bytes_file(name, &gz.finish().unwrap())
}

/// A TDM's notes and measurements through [`TdmStream`], if it streams.
fn tdm_streamed(path: &Path, name: &str) -> Option<(Vec<String>, Vec<Measurement>)> {
    let mut stream = TdmStream::open(path, name).unwrap()?;
    let notes = stream.take_notes();
    let feed = Feed::new(vec![Source::Tdm(Box::new(stream))]).unwrap();
    Some((notes, feed.collect::<Result<_, _>>().unwrap()))
}

#[test]
fn a_file_in_time_order_streams_as_it_reads_whole() {
    // At 2 s the second station comes first in the file; whole, the file
    // gives the stations in the order they first appear.
    let text = format!("{HEAD}1,A,100\n1,B,200\n2,B,201\n2,A,101\n2,C,300\n3,A,102\n");
    let path = file("ordered.csv", &text);
    let whole = load_radar(&text, "r.csv", None).unwrap().measurements;
    let stream = streamed(&path, "r.csv").expect("a file in time order streams");
    assert_eq!(keys(&stream), keys(&whole));
    assert_eq!(
        stream.iter().map(|m| m.origin.as_str()).collect::<Vec<_>>(),
        ["r.csv:3", "r.csv:4", "r.csv:6", "r.csv:5", "r.csv:7", "r.csv:8"]
    );
    // Beside a source in memory, merged as the whole-file sources are.
    let other = load_radar(&format!("{HEAD}1.5,D,1\n2,D,2\n"), "d.csv", None)
        .unwrap()
        .measurements;
    let stream = RadarCsvStream::open(&path, "r.csv", None).unwrap().unwrap();
    let sources = vec![Source::RadarCsv(Box::new(stream)), other.clone().into()];
    let merged: Vec<_> = Feed::new(sources).unwrap().map(Result::unwrap).collect();
    assert_eq!(keys(&merged), keys(&merge_by_time(vec![whole, other])));
    std::fs::remove_file(path).ok();
}

#[test]
fn a_file_of_one_station_after_another_streams_as_it_reads_whole() {
    // Blocks per station; B's own tags go back once (3 then 2.5: the
    // tracker refuses it as time-reversed, so its place in the order
    // matters); C's rows sit between B's.
    let text =
        format!("{HEAD}1,A,1\n2,A,2\n4,A,4\n\n# B\n1,B,1\n3,B,3\n2,C,9\n2.5,B,2\n3,B,4\n0.5,C,8\n");
    let path = file("blocks.csv", &text);
    let whole = load_radar(&text, "b.csv", None).unwrap().measurements;
    let stream = streamed(&path, "b.csv").expect("three stations stream");
    assert_eq!(keys(&stream), keys(&whole));
    assert_eq!(stream.len(), 9);
    // Many stations: their readers share one descriptor, so 200 stream
    // (before, more than 16 were read whole); a compressed file's
    // text is written once to a temporary file for them (before, read
    // whole past 16).
    let many: String = (0..200)
        .map(|i| format!("{}.5,S{i},1\n{},S{i},1\n3,S{i},2\n", i % 7, i % 5))
        .collect();
    let many_text = format!("{HEAD}{many}");
    let many = file("many.csv", &many_text);
    let whole = load_radar(&many_text, "m.csv", None).unwrap().measurements;
    let stream = streamed(&many, "m.csv").expect("200 stations stream");
    assert_eq!(keys(&stream), keys(&whole));
    assert_eq!(stream, whole);
    let gz = gzip_file("many.csv.gz", &many_text);
    let stream = streamed(&gz, "m.csv").expect("200 stations of a gzip file stream");
    assert_eq!(stream, whole);
    for p in [path, many, gz] {
        std::fs::remove_file(p).ok();
    }
}

#[test]
fn a_tdm_or_a_bad_row_does_not_stream() {
    let tdm = file("tdm.txt", "CCSDS_TDM_VERS = 2.0\n");
    assert!(RadarCsvStream::open(&tdm, "t.tdm", None).unwrap().is_none());
    // A bad row is found before anything is tracked, at its line.
    let bad = file("bad.csv", &format!("{HEAD}1,A,1\n2,A,x\n"));
    let err = RadarCsvStream::open(&bad, "bad.csv", None).unwrap_err();
    assert!(err.to_string().starts_with("bad.csv:4"), "{err}");
    let latin1 =
        std::env::temp_dir().join(format!("ascent-feed-{}-latin1.csv", std::process::id()));
    std::fs::write(
        &latin1,
        b"# epoch: 2024-03-20T12:00:00 UTC\ntime_s,station\n1,Baik\xf4nur\n",
    )
    .unwrap();
    let err = RadarCsvStream::open(&latin1, "l.csv", None).unwrap_err();
    assert_eq!(err.to_string(), "l.csv:3: not UTF-8 text (byte 0xf4)");
    for p in [tdm, bad, latin1] {
        std::fs::remove_file(p).ok();
    }
}

#[test]
fn receiver_solutions_stream_as_they_read_whole() {
    let text = "# epoch: 2020-06-25T06:00:00 UTC\n\
                time_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,sigma_pos_m\n\
                1,6.5e6,0,0,0,7500,0,3\n\n2,6.5e6,7500,0,0,7500,0,\n0.5,6.5e6,1,0,0,7500,0,3\n";
    let path = file("pvt.csv", text);
    let whole = ascent_track::files::load_pvt(text, "p.csv", None)
        .unwrap()
        .measurements;
    let stream = ascent_track::feed::PvtCsvStream::open(&path, "p.csv", None).unwrap();
    let feed = Feed::new(vec![Source::PvtCsv(Box::new(stream))]).unwrap();
    let streamed: Vec<Measurement> = feed.collect::<Result<_, _>>().unwrap();
    assert_eq!(streamed.len(), 3);
    assert_eq!(keys(&streamed), keys(&merge_by_time(vec![whole])));
    // A bad row is found when the file is opened, at its line.
    let bad = file("pvt_bad.csv", &text.replace("2,6.5e6,7500", "2,x,7500"));
    let err = ascent_track::feed::PvtCsvStream::open(&bad, "b.csv", None).unwrap_err();
    assert!(err.to_string().starts_with("b.csv:5"), "{err}");
    std::fs::remove_file(path).ok();
    std::fs::remove_file(bad).ok();
}

/// A KVN segment of `station` with range and az/el at `epochs` (s after
/// 12:00), and one Doppler line (not used: a note).
fn segment(station: &str, epochs: &[u32], transmit: bool) -> String {
    let tag = if transmit {
        "TIMETAG_REF = TRANSMIT\n"
    } else {
        ""
    };
    let mut s = format!(
        "META_START\nTIME_SYSTEM = UTC\nPARTICIPANT_1 = {station}\nPARTICIPANT_2 = LV\n\
         MODE = SEQUENTIAL\nPATH = 1,2,1\nANGLE_TYPE = AZEL\nRANGE_UNITS = km\n{tag}META_STOP\nDATA_START\n"
    );
    for e in epochs {
        let t = format!("2024-03-20T12:{:02}:{:02}", e / 60, e % 60);
        s += &format!(
            "RANGE = {t} {}.5\nANGLE_1 = {t} 10.0\nANGLE_2 = {t} 20.0\n",
            100 + e
        );
        s += &format!("RECEIVE_FREQ_2 = {t} 2.2e9\n");
    }
    s + "DATA_STOP\n"
}

/// A TDM in KVN of three stations: A's passes around B's; C's tags are at
/// transmission (moved to reception).
fn four_passes() -> String {
    format!(
        "CCSDS_TDM_VERS = 2.0\nCREATION_DATE = 2024-03-20T13:00:00\nORIGINATOR = TEST\n{}{}{}{}",
        segment("A", &[1, 2, 3], false),
        segment("B", &[2, 4], false),
        segment("C", &[0, 5], true),
        segment("A", &[6, 7], false),
    )
}

#[test]
fn a_tdm_in_kvn_streams_as_it_reads_whole() {
    // A's passes around B's; C's tags are at transmission (moved to
    // reception); each station's measurements merge by time.
    let text = four_passes();
    let path = file("kvn.tdm", &text);
    let whole = load_radar(&text, "k.tdm", None).unwrap();
    let (notes, streamed) = tdm_streamed(&path, "k.tdm").expect("a KVN TDM streams");
    assert_eq!(notes, whole.notes);
    assert_eq!(whole.notes.len(), 9, "every RECEIVE_FREQ_2 line noted");
    assert_eq!(keys(&streamed), keys(&whole.measurements));
    assert_eq!(streamed, whole.measurements);
    assert_eq!(streamed.len(), 9);
    // Gzipped: its text in a temporary file for the stations' readers.
    let gz = gzip_file("kvn.tdm.gz", &text);
    let (gz_notes, gz_streamed) = tdm_streamed(&gz, "k.tdm").expect("a gzipped TDM streams");
    assert_eq!((gz_notes, gz_streamed), (notes, streamed));
    // XML, a radar CSV and a broken TDM.
    let xml = file("x.xml", "<?xml version=\"1.0\"?>\n<tdm/>\n");
    assert!(TdmStream::open(&xml, "x.xml").unwrap().is_none());
    let csv = file("c.csv", &format!("{HEAD}1,A,1\n"));
    assert!(TdmStream::open(&csv, "c.csv").unwrap().is_none());
    let open = file(
        "open.tdm",
        &text.replace(
            "DATA_STOP\nMETA_START\nTIME_SYSTEM = UTC\nPARTICIPANT_1 = C",
            "META_START\nTIME_SYSTEM = UTC\nPARTICIPANT_1 = C",
        ),
    );
    let err = TdmStream::open(&open, "o.tdm").unwrap_err();
    let whole_err =
        load_radar(&std::fs::read_to_string(&open).unwrap(), "o.tdm", None).unwrap_err();
    assert_eq!(err.to_string(), whole_err.to_string());
    for p in [path, gz, xml, csv, open] {
        std::fs::remove_file(p).ok();
    }
}

/// The XML form of a TDM in KVN as [`segment`] writes it.
fn kvn_to_xml(kvn: &str) -> String {
    let mut xml = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let mut in_header = true;
    for line in kvn.lines() {
        let (key, value) = line.split_once(" = ").unwrap_or((line, ""));
        let piece = match key {
            "CCSDS_TDM_VERS" => {
                format!("<tdm id=\"CCSDS_TDM_VERS\" version=\"{value}\">\n<header>")
            }
            "META_START" if in_header => {
                in_header = false;
                "</header>\n<body>\n<segment>\n<metadata>".into()
            }
            "META_START" => "<segment>\n<metadata>".into(),
            "META_STOP" => "</metadata>".into(),
            "DATA_START" => "<data>".into(),
            "DATA_STOP" => "</data>\n</segment>".into(),
            _ => match value.split_once(' ') {
                Some((epoch, v))
                    if !in_header && key != "TIME_SYSTEM" && v.parse::<f64>().is_ok() =>
                {
                    format!("<observation><EPOCH>{epoch}</EPOCH>\n<{key}>{v}</{key}></observation>")
                }
                _ => format!("<{key}>{value}</{key}>"),
            },
        };
        xml += &piece;
        xml.push('\n');
    }
    xml + "</body>\n</tdm>\n"
}

/// The same passes in XML stream as they read whole: measurements, file
/// lines and notes; a broken one is left to the whole-file reader.
#[test]
fn a_tdm_in_xml_streams_as_it_reads_whole() {
    let kvn = four_passes();
    let text = kvn_to_xml(&kvn);
    let path = file("tdm.xml", &text);
    let whole = load_radar(&text, "t.xml", None).unwrap();
    assert_eq!(whole.measurements.len(), 9, "{text}");
    let (notes, streamed) = tdm_streamed(&path, "t.xml").expect("a TDM in XML streams");
    assert_eq!(notes, whole.notes);
    assert_eq!(keys(&streamed), keys(&whole.measurements));
    assert_eq!(streamed, whole.measurements);
    let gz = gzip_file("tdm.xml.gz", &text);
    let gz_streamed = tdm_streamed(&gz, "t.xml").expect("a gzipped TDM in XML streams");
    assert_eq!(gz_streamed, (notes, streamed));
    // A bad value: not streamed, so the whole-file reader gives its error.
    let bad = file(
        "bad.xml",
        &text.replacen("<RANGE>106.5</RANGE>", "<RANGE>1O6.5</RANGE>", 1),
    );
    assert!(TdmStream::open(&bad, "b.xml").unwrap().is_none());
    for p in [path, gz, bad] {
        std::fs::remove_file(p).ok();
    }
}

/// The real receiver's RINEX 3 file, streamed: the whole-file reader's
/// measurements, origins and notes (GR, and GRE which takes Galileo),
/// plain, gzipped and Hatanaka-compressed; RINEX 2 files of three
/// archives the same; a file cut inside an epoch gives that reader's
/// error, before anything is tracked.
#[test]
fn an_observation_file_streams_as_it_reads_whole() {
    use ascent_gnss::System;
    use ascent_track::feed::ObsStream;
    use ascent_track::files::load_obs;
    use std::io::Write;
    let dir = format!("{}/../../testdata/gnss", env!("CARGO_MANIFEST_DIR"));
    let real = format!("{dir}/ESBC00DNK_R_20201770000_01D_30S_MO.first30min.rnx");
    let text = std::fs::read_to_string(&real).unwrap();
    let gz = {
        let path =
            std::env::temp_dir().join(format!("ascent-feed-{}-obs.rnx.gz", std::process::id()));
        let mut e = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
        e.write_all(text.as_bytes()).unwrap();
        std::fs::write(&path, e.finish().unwrap()).unwrap();
        path
    };
    let streamed = |path: &Path, systems: &[System]| {
        let (stream, notes) = ObsStream::open(path, "esbc.rnx", None, systems).unwrap()?;
        let feed = Feed::new(vec![Source::Obs(Box::new(stream))]).unwrap();
        Some((feed.collect::<Result<Vec<_>, _>>().unwrap(), notes))
    };
    for systems in [
        &[System::Gps, System::Glonass][..],
        &[System::Gps, System::Glonass, System::Galileo],
    ] {
        let whole = load_obs(&text, "esbc.rnx", None, systems).unwrap();
        for path in [Path::new(&real), gz.as_path()] {
            let (measurements, notes) = streamed(path, systems).expect("RINEX 3 streams");
            assert!(measurements.len() > 1000);
            assert_eq!(measurements, whole.measurements, "{}", path.display());
            assert_eq!(notes, whole.notes);
        }
    }
    let gr = [System::Gps, System::Glonass];
    // Hatanaka-compressed RINEX 3 streams through the decoder: the same
    // measurements as the file decompressed whole, origins included.
    let path = format!("{dir}/P43300USA_R_20190012056_17M_15S_MO.crx");
    let text = std::fs::read_to_string(&path).unwrap();
    let whole = load_obs(&text, "esbc.rnx", None, &gr).unwrap();
    let (measurements, notes) = streamed(Path::new(&path), &gr).expect("CRINEX 3 streams");
    assert!(measurements.len() > 1000, "{}", measurements.len());
    assert_eq!(measurements, whole.measurements);
    assert_eq!(notes, whole.notes);
    // The sample's header has its time system off its columns ("GP"): an
    // error at its line, the same streamed as whole.
    let path = format!("{dir}/hatanaka_sample.crx");
    let text = std::fs::read_to_string(&path).unwrap();
    let whole = load_obs(&text, "esbc.rnx", None, &gr)
        .unwrap_err()
        .to_string();
    let stream = ObsStream::open(Path::new(&path), "esbc.rnx", None, &gr).unwrap_err();
    assert_eq!(stream.to_string(), whole);
    // RINEX 2 streams too: plain, and `.Z` (decompressed whole, then read
    // a line at a time).
    for v2 in ["14601736.18o", "york0440.first100.15o", "ac660270.18o.Z"] {
        let path = format!("{dir}/{v2}");
        let text = ascent_gnss::text::read_path(Path::new(&path)).unwrap();
        let whole = load_obs(&text, "v2.o", None, &gr).unwrap();
        let (stream, notes) = ObsStream::open(Path::new(&path), "v2.o", None, &gr)
            .unwrap()
            .expect("RINEX 2 streams");
        let feed = Feed::new(vec![Source::Obs(Box::new(stream))]).unwrap();
        let measurements: Vec<_> = feed.collect::<Result<_, _>>().unwrap();
        assert!(measurements.len() > 10, "{v2}: {}", measurements.len());
        assert_eq!(measurements, whole.measurements, "{v2}");
        assert_eq!(notes, whole.notes, "{v2}");
    }
    // Cut inside an epoch, compressed or not: the whole-file reader's
    // error (the decoder's for the compressed one), at open.
    let cut_error = |text: &str, keep: usize, name: &str| {
        let cut: String = text.lines().take(keep).map(|l| format!("{l}\n")).collect();
        let whole = load_obs(&cut, "obs", None, &gr).unwrap_err().to_string();
        let stream = ObsStream::open(&file(name, &cut), "obs", None, &gr).unwrap_err();
        assert_eq!(stream.to_string(), whole, "{name}");
        whole
    };
    let crx = format!("{dir}/P43300USA_R_20190012056_17M_15S_MO.crx");
    let crx = std::fs::read_to_string(crx).unwrap();
    cut_error(&crx, 200, "cut.crx");
    let esbc = std::fs::read_to_string(&real).unwrap();
    let whole = cut_error(&esbc, esbc.lines().count() - 3, "cut.rnx");
    assert!(whole.contains("file ends inside an epoch"), "{whole}");
}
