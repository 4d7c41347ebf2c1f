//! `ascent stream`: NDJSON measurement lines from stdin or from TCP clients
//! on a loopback address, NDJSON records on stdout.

use ascent_sim::launch::Prepared;
use ascent_track::stream::{StreamSession, DEFAULT_WINDOW_S};
use ascent_track::Mode;
use std::io::{BufRead, BufReader, Write};
use std::net::TcpListener;
use std::path::Path;
use std::sync::mpsc;

/// Longest line accepted from a client, bytes (a measurement is < 300).
const MAX_LINE_BYTES: usize = 4096;
/// Lines buffered between the clients and the filter (bounds memory when a
/// client floods).
const QUEUE_LINES: usize = 10_000;

/// Runs a stream session until the input ends (stdin) or every client has
/// disconnected after the first one connected (TCP).
pub fn run(scenario: &Path, listen: Option<&str>, every_s: f64, mode: Mode) -> Result<(), String> {
    let scenario = crate::recorded::load_scenario(Some(scenario))?;
    let prepared = Prepared::new(&scenario).map_err(|e| e.to_string())?;
    let setup = prepared.setup(None, false);
    let mut session =
        StreamSession::new(mode, setup, DEFAULT_WINDOW_S, every_s).map_err(|e| e.to_string())?;
    let (tx, rx) = mpsc::sync_channel::<Result<String, String>>(QUEUE_LINES);
    match listen {
        None => {
            std::thread::spawn(move || read_lines(std::io::stdin().lock(), &tx));
        }
        Some(addr) => {
            let listener = TcpListener::bind(addr).map_err(|e| format!("--listen {addr}: {e}"))?;
            std::thread::spawn(move || accept(listener, tx));
        }
    }
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(crate::say::QuietPipe(stdout.lock()));
    let mut line_no = 0;
    let emit =
        |out: &mut std::io::BufWriter<_>, records: Vec<serde_json::Value>| -> Result<(), String> {
            for r in records {
                writeln!(out, "{r}").map_err(|e| e.to_string())?;
            }
            out.flush().map_err(|e| e.to_string())
        };
    for item in rx {
        line_no += 1;
        let records = match item {
            Ok(line) => session.line(&line, line_no),
            Err(reason) => {
                vec![serde_json::json!({ "type": "error", "line": line_no, "reason": reason })]
            }
        };
        emit(&mut out, records)?;
    }
    emit(&mut out, session.finish().map_err(|e| e.to_string())?)
}

/// Sends every line of a reader; a line too long or not UTF-8 is an error item.
fn read_lines(reader: impl BufRead, tx: &mpsc::SyncSender<Result<String, String>>) {
    for line in reader.split(b'\n') {
        let item = match line {
            Ok(bytes) if bytes.len() > MAX_LINE_BYTES => {
                Err(format!("line longer than {MAX_LINE_BYTES} bytes"))
            }
            Ok(bytes) => String::from_utf8(bytes).map_err(|_| "line is not UTF-8".to_string()),
            Err(e) => Err(format!("read error: {e}")),
        };
        if tx.send(item).is_err() {
            return;
        }
    }
}

/// Poll interval of the listener while waiting for clients.
const ACCEPT_POLL: std::time::Duration = std::time::Duration::from_millis(5);

/// Accepts clients, one reading thread each; ends once at least one client
/// has connected and every client has disconnected.
fn accept(listener: TcpListener, tx: mpsc::SyncSender<Result<String, String>>) {
    if let Err(e) = listener.set_nonblocking(true) {
        let _ = tx.send(Err(format!("listener: {e}")));
        return;
    }
    let mut clients: Vec<std::thread::JoinHandle<()>> = Vec::new();
    loop {
        match listener.accept() {
            Ok((stream, _)) => {
                // Clients read blocking; only the listener polls.
                let _ = stream.set_nonblocking(false);
                let tx = tx.clone();
                clients.push(std::thread::spawn(move || {
                    read_lines(BufReader::new(stream), &tx)
                }));
            }
            Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => {
                if !clients.is_empty() && clients.iter().all(|c| c.is_finished()) {
                    return;
                }
                std::thread::sleep(ACCEPT_POLL);
            }
            Err(e) => {
                let _ = tx.send(Err(format!("accept: {e}")));
            }
        }
    }
}
