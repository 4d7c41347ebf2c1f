//! `ascent stream`: NDJSON measurement lines from stdin or from TCP clients
//! on a loopback address, NDJSON records on stdout.
//!
//! The session ends when stdin ends; over TCP, when every client has left
//! and none has come back within `--reconnect-s`; either way on SIGINT or
//! SIGTERM, after the lines in the reordering window get their
//! dispositions and the summary is written.

use ascent_track::ascent_core::nominal::Nominal;
use ascent_track::setup::Setup;
use ascent_track::stream::{StreamSession, DEFAULT_WINDOW_S};
use ascent_track::tracker::MIN_REPORT_INTERVAL_S;
use ascent_track::Mode;
use serde_json::{json, Value};
use std::io::{BufRead, BufReader, ErrorKind, Write};
use std::net::TcpListener;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{mpsc, Arc};
use std::time::{Duration, Instant};

/// Longest line accepted from a client, bytes (a measurement is < 300).
/// Longer ones are discarded as they arrive, never held whole.
const MAX_LINE_BYTES: usize = 4096;
/// Lines buffered between the clients and the filter (bounds memory when a
/// client floods).
const QUEUE_LINES: usize = 10_000;

/// What the reading threads hand to the session.
enum Item {
    Line(String),
    Error(String),
    /// End the session now: the input ended, the clients left, or a signal.
    Stop(&'static str),
}

/// How a stream session is run.
pub struct StreamArgs<'a> {
    /// Scenario TOML: epoch, stations and nominal.
    pub scenario: &'a Path,
    /// Loopback address to listen on; stdin when `None`.
    pub listen: Option<&'a str>,
    /// Report interval, s of flight time.
    pub every_s: f64,
    /// Mode.
    pub mode: Mode,
    /// How long, s, the session waits for a client to come back after the
    /// last one left.
    pub reconnect_s: f64,
    /// Contingency tables by name, for `swap_nominal` lines.
    pub tables: &'a [(String, PathBuf)],
    /// Track the tables as a bank beside the nominal instead.
    pub bank: bool,
}

/// `--table NAME=FILE`.
pub fn parse_table(s: &str) -> Result<(String, PathBuf), String> {
    match s.split_once('=') {
        Some((name, file)) if !name.trim().is_empty() && !file.is_empty() => {
            Ok((name.trim().to_string(), PathBuf::from(file)))
        }
        _ => Err(format!("{s:?} is not NAME=FILE")),
    }
}

/// The contingency tables, read as nominal CSVs.
fn load_tables(tables: &[(String, PathBuf)]) -> Result<Vec<(String, Nominal)>, String> {
    tables
        .iter()
        .map(|(name, path)| {
            let text =
                ascent_io::text::read_utf8(path).map_err(|e| format!("{}: {e}", path.display()))?;
            let table = Nominal::from_csv(&text, &path.display().to_string(), None)
                .map_err(|e| e.to_string())?;
            Ok((name.clone(), table))
        })
        .collect()
}

/// Runs a stream session until its input ends or a signal arrives.
pub fn run(args: StreamArgs<'_>) -> Result<(), String> {
    check_interval("--every", args.every_s, MIN_REPORT_INTERVAL_S)?;
    check_interval("--reconnect-s", args.reconnect_s, 0.0)?;
    let scenario = crate::recorded::load_scenario(Some(args.scenario))?;
    let prepared = crate::recorded::prepare(&scenario, Some(args.scenario))?;
    let tables = load_tables(args.tables)?;
    // Reports come from the tracker's report rows: an --every below their
    // interval needs rows that often (before, 2 s gave a report every 10 s).
    let mut config = prepared.scenario.filter;
    config.report_interval_s = config.report_interval_s.min(args.every_s);
    let setup = Setup {
        config: &config,
        ..prepared.setup(None, false)
    };
    let mut session = if args.bank {
        if tables.is_empty() {
            return Err("--bank needs at least one --table".into());
        }
        StreamSession::with_bank(args.mode, setup, &tables, DEFAULT_WINDOW_S, args.every_s)
    } else {
        StreamSession::new(args.mode, setup, DEFAULT_WINDOW_S, args.every_s)
            .map(|s| s.with_tables(&tables))
    }
    .map_err(|e| e.to_string())?;
    let (tx, rx) = mpsc::sync_channel::<Item>(QUEUE_LINES);
    // The flag holds the signal even when the queue is full; the item
    // wakes a session waiting for input.
    let stopping = Arc::new(AtomicBool::new(false));
    let (flag, stop) = (Arc::clone(&stopping), tx.clone());
    ctrlc::set_handler(move || {
        flag.store(true, Ordering::SeqCst);
        let _ = stop.try_send(Item::Stop("signal"));
    })
    .map_err(|e| format!("cannot handle SIGINT/SIGTERM: {e}"))?;
    spawn_input(args.listen, args.reconnect_s, tx)?;
    let mut out = Output::new();
    let mut line_no = 0;
    let mut ended = "input_ended";
    // Every reader holds a sender, and so does the signal handler: the
    // input's end comes as an item, not as the channel closing.
    for item in rx {
        let records = match item {
            Item::Line(line) => {
                line_no += 1;
                session.line(&line, line_no)
            }
            Item::Error(reason) => {
                line_no += 1;
                vec![json!({ "type": "error", "line": line_no, "reason": reason })]
            }
            Item::Stop(why) => {
                ended = why;
                break;
            }
        };
        out.emit(records)?;
        if stopping.load(Ordering::SeqCst) {
            ended = "signal";
            break;
        }
    }
    let mut last = session.finish().map_err(|e| e.to_string())?;
    if let Some(summary) = last.last_mut().filter(|v| v["type"] == "summary") {
        summary["lines"] = json!(line_no);
        summary["ended"] = json!(ended);
    }
    out.emit(last)
}

/// Starts the thread that feeds the session: stdin, or a listener on
/// `listen` accepting clients; either sends `Stop` when its input ends.
fn spawn_input(
    listen: Option<&str>,
    reconnect_s: f64,
    tx: mpsc::SyncSender<Item>,
) -> Result<(), String> {
    let Some(addr) = listen else {
        std::thread::spawn(move || {
            read_lines(std::io::stdin().lock(), &tx);
            let _ = tx.send(Item::Stop("input_ended"));
        });
        return Ok(());
    };
    let listener = TcpListener::bind(addr).map_err(|e| format!("--listen {addr}: {e}"))?;
    let bound = listener
        .local_addr()
        .map_err(|e| format!("--listen {addr}: {e}"))?;
    // The port matters when the user asked for port 0.
    eprintln!("ascent stream: listening on {bound}");
    let linger = Duration::from_secs_f64(reconnect_s);
    std::thread::spawn(move || {
        accept(listener, &tx, linger);
        let _ = tx.send(Item::Stop("clients_gone"));
    });
    Ok(())
}

/// A positive finite number of seconds (zero allowed when `zero_ok`).
/// `s` must be a finite number of seconds, at least `least_s`.
fn check_interval(flag: &str, s: f64, least_s: f64) -> Result<(), String> {
    if s.is_finite() && s >= least_s {
        Ok(())
    } else {
        Err(format!(
            "{flag} {s}: must be a finite number of seconds ≥ {least_s}"
        ))
    }
}

/// Records to stdout. Unlike the report commands, a stream whose reader
/// has gone is an error: the records from then on are lost.
struct Output {
    out: std::io::BufWriter<std::io::Stdout>,
    written: usize,
}

impl Output {
    fn new() -> Self {
        Self {
            out: std::io::BufWriter::new(std::io::stdout()),
            written: 0,
        }
    }

    fn emit(&mut self, records: Vec<Value>) -> Result<(), String> {
        let lost = |e: std::io::Error, written: usize| match e.kind() {
            ErrorKind::BrokenPipe => format!(
                "standard output was closed by its reader after {written} records; \
                 the session's later records are lost"
            ),
            _ => format!("cannot write to standard output: {e}"),
        };
        for r in records {
            writeln!(self.out, "{r}").map_err(|e| lost(e, self.written))?;
            self.written += 1;
        }
        self.out.flush().map_err(|e| lost(e, self.written))
    }
}

/// Sends every line of a reader; a line too long or not UTF-8 is an error
/// item. A line is never held beyond [`MAX_LINE_BYTES`]: the rest of an
/// overlong one is read and dropped up to its newline.
fn read_lines(mut reader: impl BufRead, tx: &mpsc::SyncSender<Item>) {
    let mut line = Vec::with_capacity(MAX_LINE_BYTES);
    let mut overlong = false;
    loop {
        let (used, complete) = match reader.fill_buf() {
            Ok([]) => break,
            Ok(buf) => {
                let newline = buf.iter().position(|&b| b == b'\n');
                let take = newline.unwrap_or(buf.len());
                let room = (MAX_LINE_BYTES + 1).saturating_sub(line.len());
                let kept = buf.get(..take.min(room)).unwrap_or_default();
                line.extend_from_slice(kept);
                overlong |= line.len() > MAX_LINE_BYTES;
                (newline.map_or(take, |n| n + 1), newline.is_some())
            }
            Err(e) if e.kind() == ErrorKind::Interrupted => continue,
            Err(e) => {
                let _ = tx.send(Item::Error(format!("read error: {e}")));
                return;
            }
        };
        reader.consume(used);
        if complete && !send_line(&mut line, &mut overlong, tx) {
            return;
        }
    }
    if !line.is_empty() || overlong {
        send_line(&mut line, &mut overlong, tx);
    }
}

/// Sends the line gathered so far and clears it; false once nobody listens.
fn send_line(line: &mut Vec<u8>, overlong: &mut bool, tx: &mpsc::SyncSender<Item>) -> bool {
    let item = if *overlong {
        Item::Error(format!("line longer than {MAX_LINE_BYTES} bytes"))
    } else {
        match String::from_utf8(std::mem::take(line)) {
            Ok(text) => Item::Line(text),
            Err(_) => Item::Error("line is not UTF-8".to_string()),
        }
    };
    line.clear();
    *overlong = false;
    tx.send(item).is_ok()
}

/// Poll interval of the listener while waiting for clients.
const ACCEPT_POLL: Duration = Duration::from_millis(5);
/// Longest wait after a failing accept (e.g. out of file descriptors):
/// the listener backs off from [`ACCEPT_POLL`] up to this.
const ACCEPT_BACKOFF_MAX: Duration = Duration::from_secs(1);

/// Accepts clients, one reading thread each; ends once at least one client
/// has connected and none has been connected for `linger`.
fn accept(listener: TcpListener, tx: &mpsc::SyncSender<Item>, linger: Duration) {
    if let Err(e) = listener.set_nonblocking(true) {
        let _ = tx.send(Item::Error(format!("listener: {e}")));
        return;
    }
    let mut clients: Vec<std::thread::JoinHandle<()>> = Vec::new();
    let mut connected = false;
    let mut idle_since: Option<Instant> = None;
    let mut failures = AcceptFailures::default();
    loop {
        match listener.accept() {
            Ok((stream, _)) => {
                failures.reset();
                connected = true;
                idle_since = None;
                // Clients read blocking; only the listener polls.
                let _ = stream.set_nonblocking(false);
                let tx = tx.clone();
                clients.push(std::thread::spawn(move || {
                    read_lines(BufReader::new(stream), &tx)
                }));
            }
            Err(e) if e.kind() == ErrorKind::WouldBlock => {
                clients.retain(|c| !c.is_finished());
                if clients.is_empty() && connected {
                    let since = *idle_since.get_or_insert_with(Instant::now);
                    if since.elapsed() >= linger {
                        return;
                    }
                }
                std::thread::sleep(ACCEPT_POLL);
            }
            Err(e) => {
                if let Some(message) = failures.record(&e) {
                    if tx.send(Item::Error(message)).is_err() {
                        return;
                    }
                }
                std::thread::sleep(failures.backoff());
            }
        }
    }
}

/// Failing accepts: one error record per kind of failure, not one per
/// attempt, and a wait that doubles while they last.
#[derive(Default)]
struct AcceptFailures {
    last: Option<String>,
    in_a_row: u32,
}

impl AcceptFailures {
    fn reset(&mut self) {
        self.last = None;
        self.in_a_row = 0;
    }

    /// The error record to send, if this failure is new.
    fn record(&mut self, e: &std::io::Error) -> Option<String> {
        self.in_a_row += 1;
        let message = format!("accept: {e}; retrying with back-off");
        (self.last.as_deref() != Some(&message)).then(|| {
            self.last = Some(message.clone());
            message
        })
    }

    fn backoff(&self) -> Duration {
        let doublings = self.in_a_row.min(8);
        (ACCEPT_POLL * 2u32.pow(doublings)).min(ACCEPT_BACKOFF_MAX)
    }
}
