//! The TOML form of a station list: an array of `[[station]]` tables with
//! [`Station`]'s keys (σ, mask, rate and bias optional).

// Input path (issue #10): no indexing or string slicing that can panic.
#![deny(clippy::indexing_slicing, clippy::string_slice)]

use crate::station::{first_duplicate, Station, StationError, StationErrorKind, StationProblem};
use serde::{Deserialize, Serialize};

/// The TOML file form: an array of `[[station]]` tables.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StationsToml {
    station: Vec<toml::Spanned<Station>>,
}

/// Reads stations from TOML (`[[station]]` tables with [`Station`]'s keys);
/// `source` names the file in errors.
pub fn stations_from_toml(text: &str, source: &str) -> Result<Vec<Station>, StationError> {
    let err = |line: usize, station: Option<String>, kind| StationError {
        source_name: source.to_string(),
        line,
        station,
        kind,
    };
    let parsed: StationsToml = toml::from_str(text).map_err(|e| {
        let line = e
            .span()
            .map(|s| crate::text::line_of_offset(text, s.start))
            .unwrap_or(0);
        err(line, None, StationErrorKind::Toml(e.message().to_string()))
    })?;
    let lines: Vec<usize> = (parsed.station.iter())
        .map(|s| crate::text::line_of_offset(text, s.span().start))
        .collect();
    let stations: Vec<Station> = parsed
        .station
        .into_iter()
        .map(toml::Spanned::into_inner)
        .collect();
    for (s, &line) in stations.iter().zip(&lines) {
        s.validate()
            .map_err(|p| err(line, Some(s.name.clone()), StationErrorKind::Invalid(p)))?;
    }
    if let Some(i) = first_duplicate(&stations) {
        let name = stations.get(i).map(|s| s.name.clone()).unwrap_or_default();
        let line = lines.get(i).copied().unwrap_or(0);
        let kind = StationErrorKind::Invalid(StationProblem::Duplicate(name.clone()));
        return Err(err(line, Some(name), kind));
    }
    if stations.is_empty() {
        return Err(err(0, None, StationErrorKind::Empty));
    }
    Ok(stations)
}

/// Writes stations as the TOML [`stations_from_toml`] reads.
pub fn stations_to_toml(stations: &[Station]) -> Result<String, toml::ser::Error> {
    #[derive(Serialize)]
    struct Out<'a> {
        station: &'a [Station],
    }
    toml::to_string(&Out { station: stations })
}
