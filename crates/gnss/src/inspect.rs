//! The per-format halves of `inspect`.

// Input path (issue #10): no indexing or string slicing that can panic.
#![deny(clippy::indexing_slicing, clippy::string_slice)]

use crate::error::GnssError;
use crate::sat::System;
use crate::tools::{count_sats, FileSummary};
use std::collections::BTreeMap;

pub(crate) fn nav(file: &str, text: &str) -> Result<FileSummary, GnssError> {
    let nav = crate::nav::parse_nav(file, text)?;
    let b = crate::ephemeris::Broadcast::new(&nav);
    let skipped = nav
        .skipped
        .iter()
        .map(|(s, n)| format!("{} {n}", s.letter()))
        .collect::<Vec<_>>()
        .join(", ");
    Ok(FileSummary::Nav {
        version: nav.header.version,
        gps: (nav.gps.len(), count_sats(nav.gps.iter().map(|e| &e.sat))),
        glonass: (
            nav.glonass.len(),
            count_sats(nav.glonass.iter().map(|e| &e.sat)),
        ),
        galileo: (
            nav.galileo.len(),
            count_sats(nav.galileo.iter().map(|e| &e.sat)),
        ),
        skipped,
        span: b.span(),
        klobuchar: nav.header.klobuchar.is_some(),
    })
}

pub(crate) fn obs(file: &str, text: &str) -> Result<FileSummary, GnssError> {
    let obs = crate::obs::parse_obs(file, text)?;
    let lines = || obs.epochs.iter().flat_map(|e| &e.sats);
    let count = |sys: System, f: fn(&crate::obs::SatObs) -> bool| {
        lines().filter(|s| s.sat.system == sys && f(s)).count()
    };
    Ok(FileSummary::Obs {
        version: obs.header.version,
        marker: obs.header.marker.clone(),
        epochs: (
            obs.epochs.len(),
            obs.epochs
                .first()
                .zip(obs.epochs.last())
                .map(|(a, b)| (a.epoch, b.epoch)),
        ),
        c1c: (
            count(System::Gps, |s| s.c1c_m.is_some()),
            count(System::Glonass, |s| s.c1c_m.is_some()),
        ),
        d1c: (
            count(System::Gps, |s| s.d1c_hz.is_some()),
            count(System::Glonass, |s| s.d1c_hz.is_some()),
        ),
        galileo: (
            count(System::Galileo, |s| s.c1c_m.is_some()),
            count(System::Galileo, |s| s.d1c_hz.is_some()),
        ),
        glonass_channels: obs.header.glonass_channels.len(),
    })
}

pub(crate) fn sp3(file: &str, text: &str) -> Result<FileSummary, GnssError> {
    let sp3 = crate::sp3::parse_sp3(file, text)?;
    let mut per: BTreeMap<char, usize> = BTreeMap::new();
    for s in &sp3.header.sats {
        *per.entry(s.system.letter()).or_default() += 1;
    }
    Ok(FileSummary::Sp3 {
        warnings: sp3.warnings.clone(),
        version: sp3.header.version,
        source: (sp3.header.agency.clone(), sp3.header.frame.clone()),
        epochs: (
            sp3.epochs.len(),
            sp3.epochs
                .first()
                .zip(sp3.epochs.last())
                .map(|(a, b)| (a.epoch, b.epoch)),
        ),
        sats: per
            .iter()
            .map(|(c, n)| format!("{c} {n}"))
            .collect::<Vec<_>>()
            .join(", "),
    })
}
