//! Reader of the contract's nominal trajectory CSV.
//!
//! ```text
//! # frame: SSK              (or ECEF)
//! # epoch: 1998-01-29T16:33:42 UTC
//! # site_lat_deg: 45.920278 (also site_lon_deg, site_alt_m, azimuth_deg)
//! t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps[,ax_mps2,ay_mps2,az_mps2]
//! ```
//! Comment lines whose key is not one of these are free text. An ECEF table
//! without site keys gets a launch frame at the ground point below its first
//! row, aimed along the first row's horizontal velocity (see docs/frames.md).

// Input path (issue #10): no indexing or string slicing that can panic.
#![deny(clippy::indexing_slicing, clippy::string_slice)]

use crate::earth::WGS84;
use crate::frames::{LaunchSite, LocalFrame};
use crate::geodetic::Geodetic;
use crate::hermite::Node;
use crate::nominal::{Nominal, NominalBuildError};
use crate::time::parse_epoch;
use hifitime::Epoch;
use nalgebra::Vector3;
use thiserror::Error;

/// A nominal file that cannot be used, with where.
#[derive(Debug, Error, Clone, PartialEq)]
#[error("{}: {kind}", crate::place::Place(source_name, *line))]
pub struct NominalReadError {
    /// The file (or stream) name.
    pub source_name: String,
    /// 1-based line number; 0 when the problem is the file as a whole.
    pub line: usize,
    /// What is wrong.
    pub kind: NominalReadErrorKind,
}

/// What is wrong with a nominal file.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum NominalReadErrorKind {
    /// `# frame:` is neither SSK nor ECEF.
    #[error("unknown frame {0:?} (expected SSK or ECEF)")]
    UnknownFrame(String),
    /// A required header key is missing.
    #[error("missing header key `{0}`")]
    MissingKey(&'static str),
    /// A header value cannot be read.
    #[error("bad value for `{key}`: {reason}")]
    BadHeaderValue {
        /// The key.
        key: String,
        /// Why.
        reason: String,
    },
    /// No column header line.
    #[error("no column header line (t_s,x_m,...)")]
    NoColumns,
    /// A column name that is not in the contract.
    #[error("unknown column `{0}`")]
    UnknownColumn(String),
    /// A required column is absent, or given twice.
    #[error("column `{0}` missing or duplicated")]
    BadColumn(&'static str),
    /// Accelerations must come as all three columns or none.
    #[error("acceleration columns must be all of ax_mps2, ay_mps2, az_mps2 or none")]
    PartialAcceleration,
    /// A row with the wrong number of fields.
    #[error("expected {expected} fields, found {found}")]
    FieldCount {
        /// Columns in the header.
        expected: usize,
        /// Fields on this line.
        found: usize,
    },
    /// A field that is not a finite number.
    #[error("column `{column}`: {text:?} is not a finite number")]
    BadNumber {
        /// Column name.
        column: String,
        /// The text found.
        text: String,
    },
    /// A finite value no launch vehicle's table can hold.
    #[error("column `{column}`: {value:e} is beyond the physical limit {limit:e}")]
    Unphysical {
        /// Column name (of the vector's first component).
        column: &'static str,
        /// The vector's magnitude.
        value: f64,
        /// The limit.
        limit: f64,
    },
    /// The rows do not form a valid table.
    #[error("{0}")]
    Table(NominalBuildError),
}

/// Largest position magnitude in a nominal, m: 100 000 km, beyond any
/// ascent (geostationary transfer apogee is 42 164 km from the centre).
const MAX_POSITION_M: f64 = 1e8;
/// Largest speed, m/s: Earth escape speed (11.2 km/s) plus margin.
const MAX_SPEED_MPS: f64 = 2e4;
/// Largest acceleration, m/s²: 1000 g, a hundred times a launcher's peak
/// (loose enough for synthetic test tables; a wild value is far beyond).
const MAX_ACCEL_MPS2: f64 = 1e4;
/// Longest excerpt of a bad field quoted in an error, characters.
const MAX_QUOTE_CHARS: usize = 40;

const REQUIRED: [&str; 7] = ["t_s", "x_m", "y_m", "z_m", "vx_mps", "vy_mps", "vz_mps"];
const ACCEL: [&str; 3] = ["ax_mps2", "ay_mps2", "az_mps2"];

#[derive(Default)]
struct Header {
    frame: Option<(String, usize)>,
    epoch: Option<(String, usize)>,
    site: [Option<(f64, usize)>; 4],
}

const SITE_KEYS: [&str; 4] = ["site_lat_deg", "site_lon_deg", "site_alt_m", "azimuth_deg"];

struct Reader<'a> {
    source: &'a str,
}

impl Reader<'_> {
    fn err(&self, line: usize, kind: NominalReadErrorKind) -> NominalReadError {
        NominalReadError {
            source_name: self.source.to_string(),
            line,
            kind,
        }
    }

    fn header_line(
        &self,
        header: &mut Header,
        comment: &str,
        line: usize,
    ) -> Result<(), NominalReadError> {
        let Some((key, value)) = comment.split_once(':') else {
            return Ok(());
        };
        let (key, value) = (key.trim(), value.trim());
        // Anything after two spaces is a remark, as in the contract's example.
        let value = value.split("  ").next().unwrap_or("").trim();
        let twice = |first: usize| {
            self.err(
                line,
                NominalReadErrorKind::BadHeaderValue {
                    key: key.to_string(),
                    reason: format!("given twice (first at line {first})"),
                },
            )
        };
        let first_line = match key {
            "frame" => header.frame.as_ref().map(|f| f.1),
            "epoch" => header.epoch.as_ref().map(|e| e.1),
            _ => SITE_KEYS
                .iter()
                .zip(&header.site)
                .find(|(k, _)| **k == key)
                .and_then(|(_, slot)| slot.map(|s| s.1)),
        };
        if let Some(first) = first_line {
            return Err(twice(first));
        }
        match key {
            "frame" => header.frame = Some((value.to_string(), line)),
            "epoch" => header.epoch = Some((value.to_string(), line)),
            _ => {
                if let Some((_, slot)) =
                    (SITE_KEYS.iter().zip(header.site.iter_mut())).find(|(k, _)| **k == key)
                {
                    let v = value
                        .parse::<f64>()
                        .ok()
                        .filter(|v| v.is_finite())
                        .ok_or_else(|| {
                            self.err(
                                line,
                                NominalReadErrorKind::BadHeaderValue {
                                    key: key.to_string(),
                                    reason: format!("{value:?} is not a finite number"),
                                },
                            )
                        })?;
                    *slot = Some((v, line));
                }
            }
        }
        Ok(())
    }

    fn columns(
        &self,
        line_text: &str,
        line: usize,
    ) -> Result<(Vec<usize>, bool), NominalReadError> {
        let names: Vec<&str> = line_text.split(',').map(str::trim).collect();
        let all: Vec<&str> = REQUIRED.iter().chain(ACCEL.iter()).copied().collect();
        if let Some(bad) = names.iter().find(|n| !all.contains(n)) {
            return Err(self.err(line, NominalReadErrorKind::UnknownColumn(bad.to_string())));
        }
        let index_of = |want: &str| {
            let found: Vec<usize> = names
                .iter()
                .enumerate()
                .filter(|(_, n)| **n == want)
                .map(|(i, _)| i)
                .collect();
            match found.as_slice() {
                [i] => Some(*i),
                _ => None,
            }
        };
        let mut idx = Vec::new();
        for name in REQUIRED {
            idx.push(
                index_of(name)
                    .ok_or_else(|| self.err(line, NominalReadErrorKind::BadColumn(name)))?,
            );
        }
        let acc: Vec<Option<usize>> = ACCEL.iter().map(|n| index_of(n)).collect();
        let present = acc.iter().filter(|a| a.is_some()).count();
        if present != 0 && present != 3 {
            return Err(self.err(line, NominalReadErrorKind::PartialAcceleration));
        }
        idx.extend(acc.into_iter().flatten());
        Ok((idx, present == 3))
    }

    fn row(
        &self,
        text: &str,
        line: usize,
        idx: &[usize],
        width: usize,
        names: &[&str],
    ) -> Result<Node, NominalReadError> {
        let fields: Vec<&str> = text.split(',').map(str::trim).collect();
        if fields.len() != width {
            return Err(self.err(
                line,
                NominalReadErrorKind::FieldCount {
                    expected: width,
                    found: fields.len(),
                },
            ));
        }
        let mut v = [0.0; 10];
        for ((slot, &col), name) in v.iter_mut().zip(idx).zip(names) {
            let text = *fields.get(col).ok_or_else(|| {
                self.err(
                    line,
                    NominalReadErrorKind::FieldCount {
                        expected: width,
                        found: fields.len(),
                    },
                )
            })?;
            *slot = text
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| {
                    self.err(
                        line,
                        NominalReadErrorKind::BadNumber {
                            column: name.to_string(),
                            text: quote(text),
                        },
                    )
                })?;
        }
        let node = Node {
            t_s: v[0],
            r_m: Vector3::new(v[1], v[2], v[3]),
            v_mps: Vector3::new(v[4], v[5], v[6]),
            a_mps2: (idx.len() == 10).then(|| Vector3::new(v[7], v[8], v[9])),
        };
        check_physical(&node).map_err(|kind| self.err(line, kind))?;
        Ok(node)
    }
}

/// Refuses a row whose position, velocity or acceleration is finite but
/// no launch could have (one 1e308 made the filter's σ 6.6e13 m). Other
/// readers of trajectories (a truth) hold their rows to it too.
pub fn check_physical(node: &Node) -> Result<(), NominalReadErrorKind> {
    let checks = [
        ("x_m", node.r_m.norm(), MAX_POSITION_M),
        ("vx_mps", node.v_mps.norm(), MAX_SPEED_MPS),
        (
            "ax_mps2",
            node.a_mps2.map_or(0.0, |a| a.norm()),
            MAX_ACCEL_MPS2,
        ),
    ];
    match checks
        .into_iter()
        .find(|(_, value, limit)| value.is_nan() || value > limit)
    {
        Some((column, value, limit)) => Err(NominalReadErrorKind::Unphysical {
            column,
            value,
            limit,
        }),
        None => Ok(()),
    }
}

/// A field shortened for an error message.
fn quote(text: &str) -> String {
    let mut out: String = text.chars().take(MAX_QUOTE_CHARS).collect();
    if text.chars().nth(MAX_QUOTE_CHARS).is_some() {
        out.push('…');
    }
    out
}

/// Reads a nominal CSV (see the module docs).
pub fn read(
    text: &str,
    source: &str,
    epoch_override: Option<Epoch>,
) -> Result<Nominal, NominalReadError> {
    let rd = Reader { source };
    let mut header = Header::default();
    let mut columns: Option<(Vec<usize>, usize)> = None;
    let mut nodes = Vec::new();
    let mut lines_of_rows = Vec::new();
    let names: Vec<&str> = REQUIRED.iter().chain(ACCEL.iter()).copied().collect();
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let t = raw.trim();
        if t.is_empty() {
            continue;
        }
        if let Some(comment) = t.strip_prefix('#') {
            rd.header_line(&mut header, comment, line)?;
            continue;
        }
        match &columns {
            None => {
                let (idx, _) = rd.columns(t, line)?;
                columns = Some((idx, t.split(',').count()));
            }
            Some((idx, width)) => {
                nodes.push(rd.row(t, line, idx, *width, &names)?);
                lines_of_rows.push(line);
            }
        }
    }
    if columns.is_none() {
        return Err(rd.err(0, NominalReadErrorKind::NoColumns));
    }
    let liftoff = match epoch_override {
        Some(e) => e,
        None => epoch_of(&rd, &header)?,
    };
    build(&rd, &header, liftoff, nodes, &lines_of_rows)
}

fn epoch_of(rd: &Reader, header: &Header) -> Result<Epoch, NominalReadError> {
    let (text, line) = header
        .epoch
        .as_ref()
        .ok_or_else(|| rd.err(0, NominalReadErrorKind::MissingKey("epoch")))?;
    parse_epoch(text).map_err(|e| {
        rd.err(
            *line,
            NominalReadErrorKind::BadHeaderValue {
                key: "epoch".into(),
                reason: e.reason,
            },
        )
    })
}

fn build(
    rd: &Reader,
    header: &Header,
    liftoff: Epoch,
    nodes: Vec<Node>,
    lines: &[usize],
) -> Result<Nominal, NominalReadError> {
    let (frame, frame_line) = header
        .frame
        .clone()
        .ok_or_else(|| rd.err(0, NominalReadErrorKind::MissingKey("frame")))?;
    let table_err = |e: NominalBuildError| {
        let line = match e {
            NominalBuildError::NotIncreasing(i)
            | NominalBuildError::RepeatedTime(i)
            | NominalBuildError::NotFinite(i) => lines.get(i).copied().unwrap_or(0),
            _ => 0,
        };
        rd.err(line, NominalReadErrorKind::Table(e))
    };
    match frame.to_ascii_uppercase().as_str() {
        "SSK" => {
            let site = site_from_header(rd, header, liftoff)?;
            Nominal::from_ssk_nodes(site, nodes).map_err(table_err)
        }
        "ECEF" => {
            // Some site keys but not all is a site half given: refused.
            let site = match header.site.iter().any(Option::is_some) {
                true => site_from_header(rd, header, liftoff)?,
                false => site_below_first_row(&nodes, liftoff).ok_or_else(|| {
                    rd.err(
                        0,
                        NominalReadErrorKind::Table(NominalBuildError::TooFewRows(0)),
                    )
                })?,
            };
            Nominal::from_ecef_nodes(site, nodes).map_err(table_err)
        }
        _ => Err(rd.err(frame_line, NominalReadErrorKind::UnknownFrame(frame))),
    }
}

/// The ranges of the site keys, in [`SITE_KEYS`]' order: latitude and
/// longitude on the Earth, a height from the Dead Sea shore to an
/// air-launch's 20 km, an aiming azimuth of at most a turn either way.
const SITE_RANGES: [(f64, f64); 4] = [
    (-90.0, 90.0),
    (-360.0, 360.0),
    (-500.0, 2e4),
    (-360.0, 360.0),
];

fn site_from_header(
    rd: &Reader,
    header: &Header,
    liftoff: Epoch,
) -> Result<LaunchSite, NominalReadError> {
    let mut v = [0.0; 4];
    let keys = SITE_KEYS.iter().zip(SITE_RANGES);
    for ((slot, (key, (lo, hi))), site) in v.iter_mut().zip(keys).zip(header.site) {
        let (value, line) = site.ok_or_else(|| rd.err(0, NominalReadErrorKind::MissingKey(key)))?;
        if !(lo..=hi).contains(&value) {
            let kind = NominalReadErrorKind::BadHeaderValue {
                key: key.to_string(),
                reason: format!("{value} is outside [{lo}, {hi}]"),
            };
            return Err(rd.err(line, kind));
        }
        *slot = value;
    }
    Ok(LaunchSite {
        geodetic: Geodetic::from_degrees(v[0], v[1], v[2]),
        azimuth_rad: v[3].to_radians(),
        liftoff,
    })
}

/// A launch frame for an ECEF table that names no site: at the ground point
/// under the first row, aimed along the first noticeable horizontal velocity.
fn site_below_first_row(nodes: &[Node], liftoff: Epoch) -> Option<LaunchSite> {
    /// Horizontal speed below which a row's heading is not trusted, m/s.
    const MIN_HORIZONTAL_SPEED_MPS: f64 = 1.0;
    let first = nodes.first()?;
    let ground = Geodetic {
        alt_m: 0.0,
        ..Geodetic::from_ecef(&first.r_m, &WGS84)
    };
    let skip = LocalFrame::station(&ground, &WGS84);
    let azimuth_rad = nodes
        .iter()
        .map(|n| skip.vector_from_ecef(&n.v_mps))
        .find(|v| v.x.hypot(v.z) > MIN_HORIZONTAL_SPEED_MPS)
        .map(|v| v.z.atan2(v.x).rem_euclid(std::f64::consts::TAU))
        .unwrap_or(0.0);
    Some(LaunchSite {
        geodetic: ground,
        azimuth_rad,
        liftoff,
    })
}

/// Writes a nominal (or any trajectory table) in the contract's CSV, in
/// SSK with the site keys, accelerations included when the table has them.
/// Numbers are written in Rust's shortest round-trip form, so reading the
/// text back gives the same table.
pub fn write(nominal: &Nominal) -> String {
    let site = nominal.site();
    let g = &site.geodetic;
    let mut out = String::from("# frame: SSK\n");
    out += &format!("# epoch: {}\n", crate::time::format_gpst(site.liftoff));
    out += &format!(
        "# site_lat_deg: {}\n# site_lon_deg: {}\n",
        g.lat_rad.to_degrees(),
        g.lon_rad.to_degrees()
    );
    out += &format!(
        "# site_alt_m: {}\n# azimuth_deg: {}\n",
        g.alt_m,
        site.azimuth_rad.to_degrees()
    );
    let with_acc = nominal.nodes().first().is_some_and(|n| n.a_mps2.is_some());
    out += "t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps";
    out += if with_acc {
        ",ax_mps2,ay_mps2,az_mps2\n"
    } else {
        "\n"
    };
    for n in nominal.nodes() {
        let (r, v) = (n.r_m, n.v_mps);
        out += &format!("{},{},{},{},{},{},{}", n.t_s, r.x, r.y, r.z, v.x, v.y, v.z);
        if let Some(a) = n.a_mps2 {
            out += &format!(",{},{},{}", a.x, a.y, a.z);
        }
        out.push('\n');
    }
    out
}
