//! Satellite systems and satellite identifiers as RINEX and SP3 write them.

// Input path (issue #10): no indexing or string slicing that can panic.
#![deny(clippy::indexing_slicing, clippy::string_slice)]

use std::fmt;

/// A GNSS constellation, by its RINEX system letter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum System {
    /// GPS (`G`).
    Gps,
    /// GLONASS (`R`).
    Glonass,
    /// Galileo (`E`).
    Galileo,
    /// BeiDou (`C`).
    Beidou,
    /// QZSS (`J`).
    Qzss,
    /// NavIC/IRNSS (`I`).
    Irnss,
    /// SBAS (`S`).
    Sbas,
}

impl System {
    /// The system of a RINEX letter (a blank means GPS, as RINEX 2 allowed).
    pub fn from_letter(c: char) -> Option<Self> {
        Some(match c {
            'G' | ' ' => Self::Gps,
            'R' => Self::Glonass,
            'E' => Self::Galileo,
            'C' => Self::Beidou,
            'J' => Self::Qzss,
            'I' => Self::Irnss,
            'S' => Self::Sbas,
            _ => return None,
        })
    }

    /// The RINEX letter.
    pub fn letter(self) -> char {
        match self {
            Self::Gps => 'G',
            Self::Glonass => 'R',
            Self::Galileo => 'E',
            Self::Beidou => 'C',
            Self::Qzss => 'J',
            Self::Irnss => 'I',
            Self::Sbas => 'S',
        }
    }
}

/// A satellite: system and PRN (GLONASS: slot number).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct SatId {
    /// The constellation.
    pub system: System,
    /// PRN or slot, 1..=99 (SBAS: PRN − 100).
    pub prn: u8,
}

impl SatId {
    /// A GPS satellite.
    pub const fn gps(prn: u8) -> Self {
        Self {
            system: System::Gps,
            prn,
        }
    }

    /// A GLONASS satellite by slot.
    pub const fn glonass(slot: u8) -> Self {
        Self {
            system: System::Glonass,
            prn: slot,
        }
    }

    /// A Galileo satellite.
    pub const fn galileo(prn: u8) -> Self {
        Self {
            system: System::Galileo,
            prn,
        }
    }

    /// Parses `G05`, `R 5` or `G5` (three characters at most, trimmed).
    pub fn parse(text: &str) -> Option<Self> {
        let mut chars = text.chars();
        let system = System::from_letter(chars.next()?)?;
        let rest = chars.as_str().trim();
        if rest.is_empty() || rest.len() > 2 || !rest.bytes().all(|b| b.is_ascii_digit()) {
            return None;
        }
        let prn: u8 = rest.parse().ok()?;
        (prn > 0).then_some(Self { system, prn })
    }
}

impl fmt::Display for SatId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}{:02}", self.system.letter(), self.prn)
    }
}

impl std::str::FromStr for SatId {
    type Err = crate::error::ErrorKind;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::parse(s).ok_or_else(|| crate::error::ErrorKind::Satellite(s.to_string()))
    }
}

/// `"G05"`, as RINEX writes it (feature `serde`).
#[cfg(feature = "serde")]
impl serde::Serialize for SatId {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_str(self)
    }
}

/// From `"G05"`, `"G5"` or `"R 5"`, as [`SatId::parse`] reads them.
#[cfg(feature = "serde")]
impl<'de> serde::Deserialize<'de> for SatId {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let text = String::deserialize(deserializer)?;
        Self::parse(&text)
            .ok_or_else(|| serde::de::Error::custom(format!("unknown satellite {text:?}")))
    }
}

/// The RINEX letter as a one-letter string, `"R"` (feature `serde`).
#[cfg(feature = "serde")]
impl serde::Serialize for System {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_char(self.letter())
    }
}

/// From a one-letter string, `"E"`.
#[cfg(feature = "serde")]
impl<'de> serde::Deserialize<'de> for System {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let text = String::deserialize(deserializer)?;
        let mut chars = text.chars();
        match (chars.next().and_then(System::from_letter), chars.next()) {
            (Some(system), None) if text != " " => Ok(system),
            _ => Err(serde::de::Error::custom(format!("unknown system {text:?}"))),
        }
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    #[test]
    fn parse_and_print() {
        assert_eq!(SatId::parse("G05"), Some(SatId::gps(5)));
        assert_eq!(SatId::parse("R 7"), Some(SatId::glonass(7)));
        assert_eq!(SatId::gps(5).to_string(), "G05");
        for bad in ["", "X01", "G", "G00", "G123", "G-1", "G1a"] {
            assert_eq!(SatId::parse(bad), None, "{bad}");
        }
    }
}
