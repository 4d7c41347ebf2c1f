//! A RINEX 3.05 observation writer for C1C and D1C of GPS and GLONASS:
//! what the simulator writes for `ascent process --gnss-obs`, and what
//! [`crate::obs::parse_obs`] reads back.

use crate::sat::{SatId, System};
use hifitime::{Epoch, TimeScale};
use std::collections::BTreeMap;
use std::fmt::Write;

/// One observed satellite at one epoch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObsRecord {
    /// Satellite.
    pub sat: SatId,
    /// C1C pseudorange, m.
    pub c1c_m: Option<f64>,
    /// D1C Doppler, Hz.
    pub d1c_hz: Option<f64>,
}

/// A header line: content padded to 60 columns, then the label.
fn header_line(out: &mut String, content: &str, label: &str) {
    let _ = writeln!(out, "{content:<60}{label:<20}");
}

/// An observation value in the F14.3 field with blank LLI and strength.
fn value(v: Option<f64>) -> String {
    match v.filter(|v| v.is_finite() && v.abs() < 1e10) {
        Some(v) => format!("{v:14.3}  "),
        None => " ".repeat(16),
    }
}

fn calendar(epoch: Epoch) -> (i32, u8, u8, u8, u8, f64) {
    let (y, mo, d, h, mi, s, ns) = epoch.to_gregorian(TimeScale::GPST);
    (y, mo, d, h, mi, s as f64 + ns as f64 * 1e-9)
}

/// Writes epochs of C1C/D1C records as RINEX 3.05 observation text (GPST).
/// `glonass_channels` fills the GLONASS SLOT / FRQ # header, which the
/// Doppler's wavelength needs.
pub fn write_obs(
    marker: &str,
    epochs: &[(Epoch, Vec<ObsRecord>)],
    glonass_channels: &BTreeMap<SatId, i8>,
) -> String {
    let mut out = String::new();
    header_line(
        &mut out,
        "     3.05           OBSERVATION DATA    M (MIXED)",
        "RINEX VERSION / TYPE",
    );
    header_line(&mut out, "ascent", "PGM / RUN BY / DATE");
    header_line(&mut out, marker, "MARKER NAME");
    for letter in ['G', 'R', 'E'] {
        header_line(
            &mut out,
            &format!("{letter}    2 C1C D1C"),
            "SYS / # / OBS TYPES",
        );
    }
    let slots: Vec<String> = glonass_channels
        .iter()
        .map(|(s, k)| format!("{s} {k:2}"))
        .collect();
    for (i, chunk) in slots.chunks(8).enumerate() {
        let count = if i == 0 {
            format!("{:3} ", slots.len())
        } else {
            "    ".into()
        };
        header_line(
            &mut out,
            &format!("{count}{}", chunk.join(" ")),
            "GLONASS SLOT / FRQ #",
        );
    }
    if let Some((first, _)) = epochs.first() {
        let (y, mo, d, h, mi, s) = calendar(*first);
        header_line(
            &mut out,
            &format!("{y:6}{mo:6}{d:6}{h:6}{mi:6}{s:13.7}     GPS"),
            "TIME OF FIRST OBS",
        );
    }
    header_line(&mut out, "", "END OF HEADER");
    for (epoch, records) in epochs {
        let records: Vec<&ObsRecord> = records
            .iter()
            .filter(|r| {
                matches!(
                    r.sat.system,
                    System::Gps | System::Glonass | System::Galileo
                )
            })
            .collect();
        let (y, mo, d, h, mi, s) = calendar(*epoch);
        let _ = writeln!(
            out,
            "> {y:4} {mo:02} {d:02} {h:02} {mi:02}{s:11.7}  0{:3}",
            records.len()
        );
        for r in records {
            let _ = writeln!(
                out,
                "{}{}{}",
                r.sat,
                value(r.c1c_m),
                value(r.d1c_hz).trim_end()
            );
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn written_observations_read_back() {
        let t0 = ascent_core::time::parse_epoch("2020-06-25T06:00:00 GPST").unwrap();
        let g5 = SatId {
            system: System::Gps,
            prn: 5,
        };
        let r12 = SatId {
            system: System::Glonass,
            prn: 12,
        };
        let epochs = vec![
            (
                t0,
                vec![ObsRecord {
                    sat: g5,
                    c1c_m: Some(21_345_678.123),
                    d1c_hz: Some(-1234.567),
                }],
            ),
            (
                t0 + hifitime::Duration::from_seconds(1.5),
                vec![
                    ObsRecord {
                        sat: g5,
                        c1c_m: Some(21_345_000.5),
                        d1c_hz: None,
                    },
                    ObsRecord {
                        sat: r12,
                        c1c_m: Some(19_999_999.999),
                        d1c_hz: Some(2500.0),
                    },
                ],
            ),
        ];
        let channels = BTreeMap::from([(r12, -1i8)]);
        let text = write_obs("SIM", &epochs, &channels);
        let back = crate::obs::parse_obs("sim.rnx", &text).unwrap();
        assert_eq!(back.epochs.len(), 2);
        assert_eq!(back.epochs[1].epoch, epochs[1].0);
        assert_eq!(back.header.glonass_channels.get(&r12), Some(&-1));
        let first = &back.epochs[0].sats[0];
        assert_eq!(
            (first.sat, first.c1c_m, first.d1c_hz),
            (g5, Some(21_345_678.123), Some(-1234.567))
        );
        let second = &back.epochs[1].sats;
        assert_eq!(
            (second[0].d1c_hz, second[1].c1c_m),
            (None, Some(19_999_999.999))
        );
    }
}
