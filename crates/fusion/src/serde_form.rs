//! The serde form of the filter's fixed-size vectors and matrices (nalgebra
//! is built without its serde feature): a vector as an array, a matrix as
//! its rows, a NaN as `null` (JSON has no NaN) and `null` read back as NaN.

use crate::channel::MAX_OBS_DIM;
use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

type ObsVector = SVector<f64, MAX_OBS_DIM>;
type ObsMatrix = SMatrix<f64, MAX_OBS_DIM, MAX_OBS_DIM>;

fn written(v: f64) -> Option<f64> {
    (!v.is_nan()).then_some(v)
}

fn read(v: Option<f64>) -> f64 {
    v.unwrap_or(f64::NAN)
}

fn row_of(v: &ObsVector) -> [Option<f64>; MAX_OBS_DIM] {
    std::array::from_fn(|i| written(v[i]))
}

fn vector_of(row: [Option<f64>; MAX_OBS_DIM]) -> ObsVector {
    ObsVector::from_fn(|i, _| read(row[i]))
}

fn rows_of(m: &ObsMatrix) -> [[Option<f64>; MAX_OBS_DIM]; MAX_OBS_DIM] {
    std::array::from_fn(|i| std::array::from_fn(|j| written(m[(i, j)])))
}

fn matrix_of(rows: [[Option<f64>; MAX_OBS_DIM]; MAX_OBS_DIM]) -> ObsMatrix {
    ObsMatrix::from_fn(|i, j| read(rows[i][j]))
}

/// A measurement vector.
pub(crate) mod vector {
    use super::*;

    pub(crate) fn serialize<S: Serializer>(v: &ObsVector, s: S) -> Result<S::Ok, S::Error> {
        row_of(v).serialize(s)
    }

    pub(crate) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<ObsVector, D::Error> {
        Deserialize::deserialize(d).map(vector_of)
    }
}

/// An optional measurement vector.
pub(crate) mod option_vector {
    use super::*;

    pub(crate) fn serialize<S: Serializer>(v: &Option<ObsVector>, s: S) -> Result<S::Ok, S::Error> {
        v.as_ref().map(row_of).serialize(s)
    }

    pub(crate) fn deserialize<'de, D: Deserializer<'de>>(
        d: D,
    ) -> Result<Option<ObsVector>, D::Error> {
        Option::deserialize(d).map(|o| o.map(vector_of))
    }
}

/// An optional measurement covariance, as its rows.
pub(crate) mod option_matrix {
    use super::*;

    pub(crate) fn serialize<S: Serializer>(m: &Option<ObsMatrix>, s: S) -> Result<S::Ok, S::Error> {
        m.as_ref().map(rows_of).serialize(s)
    }

    pub(crate) fn deserialize<'de, D: Deserializer<'de>>(
        d: D,
    ) -> Result<Option<ObsMatrix>, D::Error> {
        Option::deserialize(d).map(|o| o.map(matrix_of))
    }
}
