//! The weighted least squares of [`super`]: parameter numbering, normal
//! equations, the two faer solvers, rejection and the result.

use super::{
    BiasRow, Calibration, CalibrationError, CalibrationOptions, Estimate, PassBias, Solver,
    StationBiases, TimeBias,
};
use faer::linalg::solvers::DenseSolveCore;
use faer::prelude::*;
use faer::Side;
use std::collections::BTreeMap;

/// Which parameters the rows touch, numbered compactly: the globals (per
/// station: range, azimuth, elevation and, per station, time) first, then
/// the per-pass time biases, each in (station, …) order. Slots are dense
/// tables, so numbering millions of rows costs a few ns each.
struct Numbering {
    /// Compact index of (station, component or [`TIME`]), by 4·station + k.
    global: Vec<Option<usize>>,
    /// Compact index of (station, flight), by station·flights + flight.
    local: Vec<Option<usize>>,
    flights: usize,
    globals: usize,
    locals: usize,
    /// Each row's columns, looked up once.
    columns: Vec<(usize, Column)>,
}

/// Column 3 of a station's globals is its time bias.
const TIME: usize = 3;

impl Numbering {
    fn new(rows: &[BiasRow], time_bias: TimeBias) -> Self {
        let stations = rows.iter().map(|r| r.station + 1).max().unwrap_or(0);
        let flights = rows.iter().map(|r| r.flight + 1).max().unwrap_or(0);
        let per_pass = time_bias == TimeBias::PerPass;
        let mut global = vec![None; 4 * stations];
        let mut local = vec![None; if per_pass { stations * flights } else { 0 }];
        for r in rows {
            let time = if per_pass {
                None
            } else {
                Some(4 * r.station + TIME)
            };
            for slot in [Some(4 * r.station + r.component), time]
                .into_iter()
                .flatten()
            {
                if let Some(g) = global.get_mut(slot) {
                    *g = Some(0);
                }
            }
            if let Some(l) = local.get_mut(r.station * flights + r.flight) {
                *l = Some(0);
            }
        }
        let number = |table: &mut Vec<Option<usize>>| {
            let mut next = 0;
            for slot in table.iter_mut().flatten() {
                *slot = next;
                next += 1;
            }
            next
        };
        let globals = number(&mut global);
        let locals = number(&mut local);
        let mut n = Self {
            global,
            local,
            flights,
            globals,
            locals,
            columns: Vec::new(),
        };
        n.columns = rows.iter().map(|r| n.column(r)).collect();
        n
    }

    /// The compact index of station `s`'s global `k`, if estimated.
    fn global(&self, s: usize, k: usize) -> Option<usize> {
        self.global.get(4 * s + k).copied().flatten()
    }

    /// The row's component-bias column (global) and its time-bias column.
    fn column(&self, r: &BiasRow) -> (usize, Column) {
        let bias = self.global(r.station, r.component).unwrap_or(0);
        let time = match self.global(r.station, TIME) {
            Some(g) => Column::Global(g),
            None => Column::Local(
                (self.local.get(r.station * self.flights + r.flight).copied())
                    .flatten()
                    .unwrap_or(0),
            ),
        };
        (bias, time)
    }

    /// The per-pass parameters as (station, flight, compact index).
    fn passes(&self) -> impl Iterator<Item = (usize, usize, usize)> + '_ {
        let flights = self.flights.max(1);
        (self.local.iter().enumerate())
            .filter_map(move |(i, l)| l.map(|l| (i / flights, i % flights, l)))
    }
}

#[derive(Clone, Copy)]
enum Column {
    Global(usize),
    Local(usize),
}

/// The solution of one fit: globals with covariance, locals with σ.
struct Fit {
    global: Vec<f64>,
    global_cov: Mat<f64>,
    local: Vec<Estimate>,
}

/// Calibrates from the rows of every flight (see [`super::rows_for_flight`]);
/// `stations` names them in the result.
pub fn calibrate(
    rows: &[BiasRow],
    stations: &[String],
    options: &CalibrationOptions,
) -> Result<Calibration, CalibrationError> {
    let numbering = Numbering::new(rows, options.time_bias);
    let parameters = numbering.globals + numbering.locals;
    let mut used = vec![true; rows.len()];
    let mut fits = 0;
    loop {
        let count = used.iter().filter(|u| **u).count();
        if count <= parameters {
            return Err(CalibrationError::TooFewRows {
                rows: count,
                parameters,
            });
        }
        let fit = match options.solver {
            Solver::Dense => dense(rows, &used, &numbering)?,
            Solver::Reduced => reduced(rows, &used, &numbering)?,
        };
        fits += 1;
        let again: Vec<bool> = rows
            .iter()
            .zip(&numbering.columns)
            .map(|(r, c)| post_fit(r, *c, &fit).abs() <= options.reject_sigma * r.sigma)
            .collect();
        if again == used || fits >= options.max_fits {
            return Ok(result(rows, &used, stations, &numbering, &fit, fits));
        }
        used = again;
    }
}

/// The row's residual after the fit.
fn post_fit(r: &BiasRow, (bias, time): (usize, Column), fit: &Fit) -> f64 {
    let time_value = match time {
        Column::Global(g) => fit.global.get(g).copied().unwrap_or(0.0),
        Column::Local(l) => fit.local.get(l).map_or(0.0, |e| e.value),
    };
    r.residual - fit.global.get(bias).copied().unwrap_or(0.0) + r.rate * time_value
}

/// The normal equations of the globals, and per local its diagonal D_l,
/// right-hand side d_l and coupling b_l to its station's globals.
struct Normal {
    a: Mat<f64>,
    rhs: Vec<f64>,
    locals: Vec<Local>,
}

#[derive(Clone, Default)]
struct Local {
    d: f64,
    rhs: f64,
    coupling: BTreeMap<usize, f64>,
}

fn normal(rows: &[BiasRow], used: &[bool], n: &Numbering) -> Normal {
    let g = n.globals;
    let mut a = Mat::<f64>::zeros(g, g);
    let mut rhs = vec![0.0; g];
    let mut locals = vec![Local::default(); n.locals];
    let kept = rows.iter().zip(&n.columns).zip(used).filter(|(_, u)| **u);
    for ((r, &(bias, time)), _) in kept {
        let w = 1.0 / (r.sigma * r.sigma);
        let h_time = -r.rate;
        a[(bias, bias)] += w;
        rhs[bias] += w * r.residual;
        match time {
            Column::Global(t) => {
                a[(bias, t)] += w * h_time;
                a[(t, bias)] += w * h_time;
                a[(t, t)] += w * h_time * h_time;
                rhs[t] += w * h_time * r.residual;
            }
            Column::Local(l) => {
                if let Some(loc) = locals.get_mut(l) {
                    loc.d += w * h_time * h_time;
                    loc.rhs += w * h_time * r.residual;
                    *loc.coupling.entry(bias).or_default() += w * h_time;
                }
            }
        }
    }
    Normal { a, rhs, locals }
}

/// Eliminates the per-pass block (diagonal) and solves the small dense
/// system: S = A − Σ b bᵀ/D, s = a − Σ b d/D.
fn reduced(rows: &[BiasRow], used: &[bool], n: &Numbering) -> Result<Fit, CalibrationError> {
    let Normal {
        mut a,
        mut rhs,
        locals,
    } = normal(rows, used, n);
    for (l, loc) in locals.iter().enumerate() {
        if loc.d <= 0.0 {
            return Err(CalibrationError::Singular(format!(
                "per-pass time bias {l} has no rate information"
            )));
        }
        for (&i, &bi) in &loc.coupling {
            rhs[i] -= bi * loc.rhs / loc.d;
            for (&j, &bj) in &loc.coupling {
                a[(i, j)] -= bi * bj / loc.d;
            }
        }
    }
    let (global, global_cov) = spd_solve(&a, &rhs)?;
    let local = locals
        .iter()
        .map(|loc| {
            let coupled: f64 = loc.coupling.iter().map(|(&i, &b)| b * global[i]).sum();
            let mut var = 1.0 / loc.d;
            for (&i, &bi) in &loc.coupling {
                for (&j, &bj) in &loc.coupling {
                    var += bi * bj * global_cov[(i, j)] / (loc.d * loc.d);
                }
            }
            Estimate {
                value: (loc.rhs - coupled) / loc.d,
                sigma: var.sqrt(),
            }
        })
        .collect();
    Ok(Fit {
        global,
        global_cov,
        local,
    })
}

/// The whole normal matrix, globals and locals together, factored at once.
fn dense(rows: &[BiasRow], used: &[bool], n: &Numbering) -> Result<Fit, CalibrationError> {
    let Normal { a, rhs, locals } = normal(rows, used, n);
    let g = a.nrows();
    let size = g + locals.len();
    let mut full = Mat::<f64>::zeros(size, size);
    let mut full_rhs = rhs;
    for i in 0..g {
        for j in 0..g {
            full[(i, j)] = a[(i, j)];
        }
    }
    for (l, loc) in locals.iter().enumerate() {
        full[(g + l, g + l)] = loc.d;
        full_rhs.push(loc.rhs);
        for (&i, &b) in &loc.coupling {
            full[(i, g + l)] = b;
            full[(g + l, i)] = b;
        }
    }
    let (x, cov) = spd_solve(&full, &full_rhs)?;
    let local = (0..locals.len())
        .map(|l| Estimate {
            value: x[g + l],
            sigma: cov[(g + l, g + l)].sqrt(),
        })
        .collect();
    Ok(Fit {
        global: x[..g].to_vec(),
        global_cov: Mat::from_fn(g, g, |i, j| cov[(i, j)]),
        local,
    })
}

/// Solves M x = r for a symmetric positive definite M by faer's Cholesky
/// after Jacobi scaling (the columns are in m, rad and s); returns x and
/// M⁻¹.
fn spd_solve(m: &Mat<f64>, r: &[f64]) -> Result<(Vec<f64>, Mat<f64>), CalibrationError> {
    let n = m.nrows();
    let scale: Vec<f64> = (0..n)
        .map(|i| 1.0 / m[(i, i)].max(f64::MIN_POSITIVE).sqrt())
        .collect();
    let scaled = Mat::from_fn(n, n, |i, j| m[(i, j)] * scale[i] * scale[j]);
    let llt = scaled
        .llt(Side::Lower)
        .map_err(|e| CalibrationError::Singular(format!("{e:?}")))?;
    let rhs = Mat::from_fn(n, 1, |i, _| r[i] * scale[i]);
    let y = llt.solve(&rhs);
    let inv = llt.inverse();
    let x = (0..n).map(|i| y[(i, 0)] * scale[i]).collect();
    let cov = Mat::from_fn(n, n, |i, j| inv[(i, j)] * scale[i] * scale[j]);
    Ok((x, cov))
}

fn result(
    rows: &[BiasRow],
    used: &[bool],
    stations: &[String],
    n: &Numbering,
    fit: &Fit,
    fits: usize,
) -> Calibration {
    let estimate = |i: usize| Estimate {
        value: fit.global[i],
        sigma: fit.global_cov[(i, i)].sqrt(),
    };
    let per_station = stations
        .iter()
        .enumerate()
        .map(|(s, name)| {
            let idx: [Option<usize>; 4] = std::array::from_fn(|k| n.global(s, k));
            let correlation = std::array::from_fn(|a| {
                std::array::from_fn(|b| match (idx[a], idx[b]) {
                    (Some(i), Some(j)) => {
                        let c = &fit.global_cov;
                        c[(i, j)] / (c[(i, i)] * c[(j, j)]).sqrt()
                    }
                    _ => f64::NAN,
                })
            });
            let mine = rows.iter().zip(used).filter(|(r, _)| r.station == s);
            let (good, bad) = mine.fold((0, 0), |(g, b), (_, u)| match u {
                true => (g + 1, b),
                false => (g, b + 1),
            });
            StationBiases {
                station: name.clone(),
                range_bias_m: idx[0].map(estimate),
                az_bias_rad: idx[1].map(estimate),
                el_bias_rad: idx[2].map(estimate),
                time_bias_s: idx[TIME].map(estimate),
                correlation,
                rows: (good, bad),
            }
        })
        .collect();
    let passes = n
        .passes()
        .map(|(station, flight, l)| PassBias {
            station,
            flight,
            time_bias_s: fit.local[l],
        })
        .collect();
    let used_rows: Vec<(&BiasRow, (usize, Column))> = rows
        .iter()
        .zip(n.columns.iter().copied())
        .zip(used)
        .filter(|(_, u)| **u)
        .map(|(rc, _)| rc)
        .collect();
    let chi2 = used_rows
        .iter()
        .map(|(r, c)| (post_fit(r, *c, fit) / r.sigma).powi(2))
        .sum();
    let parameters = n.globals + n.locals;
    Calibration {
        stations: per_station,
        passes,
        parameters,
        rows_used: used_rows.len(),
        rows_rejected: rows.len() - used_rows.len(),
        chi2: (chi2, used_rows.len().saturating_sub(parameters)),
        fits,
    }
}
