//! The GNSS orbits of a simulation: the receiver's broadcast ephemeris
//! and the true orbits from a precise SP3 of the same day, so that the
//! broadcast error the filter meets is real. Built in: the 2020-06-25
//! pair of testdata/gnss (provenance in its README).

use crate::scenario::GnssData;
use ascent_gnss::sp3_source::Sp3Source;
use ascent_gnss::{Broadcast, GnssError};
use std::sync::Arc;
use thiserror::Error;

/// The built-in broadcast navigation file (RINEX 3.05, ESBC00DNK, 2020-06-25).
const BUILTIN_NAV: &[u8] =
    include_bytes!("../../../testdata/gnss/ESBC00DNK_R_20201770000_01D_MN.rnx.gz");
/// The built-in precise orbits (GRGS MGEX final SP3-c, 2020-06-25).
const BUILTIN_SP3: &[u8] =
    include_bytes!("../../../testdata/gnss/GRG0MGXFIN_20201770000_01D_15M_ORB.SP3.gz");
/// Names the built-in files carry in messages.
const BUILTIN_NAV_NAME: &str = "built-in ESBC00DNK_R_20201770000_01D_MN.rnx.gz";
const BUILTIN_SP3_NAME: &str = "built-in GRG0MGXFIN_20201770000_01D_15M_ORB.SP3.gz";

/// A GNSS file that could not be used.
#[derive(Debug, Error)]
#[error(transparent)]
pub struct GnssTruthError(#[from] GnssError);

/// Broadcast and precise orbits.
#[derive(Clone)]
pub struct GnssTruth {
    /// What the receiver knows.
    pub broadcast: Arc<Broadcast>,
    /// What the satellites really did.
    pub precise: Arc<Sp3Source>,
}

fn text_of(
    path: Option<&str>,
    builtin: &[u8],
    builtin_name: &str,
) -> Result<(String, String), GnssError> {
    match path {
        Some(p) => Ok((
            p.to_string(),
            ascent_gnss::text::read_path(std::path::Path::new(p))?,
        )),
        None => Ok((
            builtin_name.to_string(),
            ascent_gnss::text::decode_bytes(builtin_name, builtin)?,
        )),
    }
}

impl GnssTruth {
    /// Loads the scenario's files, or the built-in pair.
    pub fn load(data: &GnssData) -> Result<Self, GnssTruthError> {
        // The two files are independent: read side by side (the navigation
        // file's error first when both fail, as when read one after the other).
        let (nav, sp3) = rayon::join(
            || {
                let (name, text) =
                    text_of(data.nav_file.as_deref(), BUILTIN_NAV, BUILTIN_NAV_NAME)?;
                ascent_gnss::nav::parse_nav(&name, &text)
            },
            || {
                let (name, text) =
                    text_of(data.sp3_file.as_deref(), BUILTIN_SP3, BUILTIN_SP3_NAME)?;
                ascent_gnss::sp3::parse_sp3(&name, &text)
            },
        );
        let (nav, sp3) = (nav?, sp3?);
        let broadcast = Broadcast::new(&nav);
        // The truth carries the broadcast's GPS TGD and GLONASS channels, so
        // the filter's TGD correction cancels a real group delay.
        let precise = Sp3Source::new(&sp3).with_broadcast_extras(&broadcast);
        Ok(Self {
            broadcast: Arc::new(broadcast),
            precise: Arc::new(precise),
        })
    }
}
