//! The keywords of a TDM (CCSDS 503.0-B-1 2007 tables 3-2, 3-3, 3-5, and the
//! additions of 503.0-B-2 2020). A keyword not listed here is an error.

/// Header keywords besides `CCSDS_TDM_VERS` and `COMMENT`.
pub const HEADER: [&str; 4] = [
    "CREATION_DATE",
    "ORIGINATOR",
    "MESSAGE_ID",
    "CLASSIFICATION",
];

/// Metadata keywords with no index suffix.
pub const METADATA: [&str; 44] = [
    "TRACK_ID",
    "DATA_TYPES",
    "TIME_SYSTEM",
    "START_TIME",
    "STOP_TIME",
    "MODE",
    "PATH",
    "PATH_1",
    "PATH_2",
    "TRANSMIT_BAND",
    "RECEIVE_BAND",
    "TURNAROUND_NUMERATOR",
    "TURNAROUND_DENOMINATOR",
    "TIMETAG_REF",
    "INTEGRATION_INTERVAL",
    "INTEGRATION_REF",
    "FREQ_OFFSET",
    "RANGE_MODE",
    "RANGE_MODULUS",
    "RANGE_UNITS",
    "ANGLE_TYPE",
    "REFERENCE_FRAME",
    "INTERPOLATION",
    "INTERPOLATION_DEGREE",
    "DOPPLER_COUNT_BIAS",
    "DOPPLER_COUNT_SCALE",
    "DOPPLER_COUNT_ROLLOVER",
    "DATA_QUALITY",
    "CORRECTION_ANGLE_1",
    "CORRECTION_ANGLE_2",
    "CORRECTION_DOPPLER",
    "CORRECTION_MAG",
    "CORRECTION_RANGE",
    "CORRECTION_RCS",
    "CORRECTION_RECEIVE",
    "CORRECTION_TRANSMIT",
    "CORRECTION_ABERRATION_YEARLY",
    "CORRECTION_ABERRATION_DIURNAL",
    "CORRECTIONS_APPLIED",
    "COMMENT",
    "EPHEMERIS_NAME",
    "PARTICIPANT",
    "TRANSMIT_DELAY",
    "RECEIVE_DELAY",
];

/// Metadata keywords that take an index suffix `_1` … `_5`.
pub const METADATA_INDEXED: [&str; 4] = [
    "PARTICIPANT",
    "EPHEMERIS_NAME",
    "TRANSMIT_DELAY",
    "RECEIVE_DELAY",
];

/// Data keywords with no index suffix.
pub const DATA: [&str; 22] = [
    "ANGLE_1",
    "ANGLE_2",
    "CARRIER_POWER",
    "CLOCK_BIAS",
    "CLOCK_DRIFT",
    "DOPPLER_COUNT",
    "DOPPLER_INSTANTANEOUS",
    "DOPPLER_INTEGRATED",
    "DOR",
    "MAG",
    "PC_N0",
    "PR_N0",
    "PRESSURE",
    "RANGE",
    "RCS",
    "RECEIVE_FREQ",
    "RHUMIDITY",
    "STEC",
    "TEMPERATURE",
    "TROPO_DRY",
    "TROPO_WET",
    "VLBI_DELAY",
];

/// Data keywords that take an index suffix `_1` … `_5`.
pub const DATA_INDEXED: [&str; 5] = [
    "RECEIVE_FREQ",
    "RECEIVE_PHASE_CT",
    "TRANSMIT_FREQ",
    "TRANSMIT_FREQ_RATE",
    "TRANSMIT_PHASE_CT",
];

/// `BASE_n` with n in 1..=5, split into base and n.
pub fn split_index(keyword: &str) -> Option<(&str, u8)> {
    let (base, n) = keyword.rsplit_once('_')?;
    let n: u8 = match n {
        "1" => 1,
        "2" => 2,
        "3" => 3,
        "4" => 4,
        "5" => 5,
        _ => return None,
    };
    Some((base, n))
}

/// Whether `keyword` is a metadata keyword.
pub fn is_metadata(keyword: &str) -> bool {
    let indexed = split_index(keyword).is_some_and(|(b, _)| METADATA_INDEXED.contains(&b));
    indexed || (METADATA.contains(&keyword) && !METADATA_INDEXED.contains(&keyword))
}

/// Whether `keyword` is a data keyword.
pub fn is_data(keyword: &str) -> bool {
    DATA.contains(&keyword) || split_index(keyword).is_some_and(|(b, _)| DATA_INDEXED.contains(&b))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn classification() {
        assert!(
            is_metadata("PARTICIPANT_3")
                && !is_metadata("PARTICIPANT")
                && !is_metadata("PARTICIPANT_6")
        );
        assert!(
            is_metadata("PATH_1")
                && is_metadata("CORRECTION_ANGLE_2")
                && is_metadata("TIME_SYSTEM")
        );
        assert!(is_data("RANGE") && is_data("RECEIVE_FREQ") && is_data("RECEIVE_FREQ_1"));
        assert!(is_data("TRANSMIT_FREQ_RATE_5") && !is_data("TRANSMIT_FREQ"));
        assert!(!is_data("WRONG_KEYWORD") && !is_metadata("WRONG_KEYWORD") && !is_data("ANGLE_3"));
    }
}
