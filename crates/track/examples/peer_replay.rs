//! The Rust half of the filterpy side by side (`benches/peer/run.sh`,
//! issue 9).
//!
//! `peer_replay dump SIM_DIR PROBLEM.csv` runs the radar-mode 9-state
//! filter (deviation position, velocity, acceleration in SSK; the
//! Gauss–Markov acceleration of the default tuning, closed-form Φ and Q;
//! the default gate; no lock-out guard) with the real radar channels of
//! the stations that measure range, azimuth and elevation, over the
//! 3-component vectors of `SIM_DIR/radar.csv` (written by `ascent
//! simulate`), and writes the linearised problem, one row per measurement:
//! dt, whether the gate let it in, the linear pseudo-measurement
//! y = ν + H x̂⁻ (so that y − H x̂⁻ is the filter's innovation), H (3 × 9),
//! R (3 × 3), Φ and Q (9 × 9), and the filter's x̂⁺.
//!
//! `peer_replay replay PROBLEM.csv STATES.csv [REPEATS]` runs `Filter<9>`
//! on that file alone (a channel that hands back the row's y − H x, H, R;
//! Φ and Q from the filter's own process model), checks that it
//! reproduces the dumped x̂⁺, writes x̂⁺ and diag P⁺ per row, and prints
//! the best of REPEATS timings of the whole pass (predict + update per row,
//! file reading excluded) as `rust_ns_per_row <ns>`.
//!
//! `cargo run --release -p ascent-track --example peer_replay -- dump …`

use ascent_fusion::{
    Channel, ChannelError, Context, Filter, Gate, GateConfig, Kinematics, Linearization,
    Observation, ProcessModel, StateLayout,
};
use ascent_radar::channel::RadarChannel;
use ascent_radar::model::ModelOptions;
use ascent_track::channels::gate_of;
use ascent_track::tuning::Tuning;
use ascent_track::TrackConfig;
use hifitime::{Duration, Epoch};
use nalgebra::{SMatrix, SVector};
use std::error::Error;
use std::fmt::Write as _;
use std::sync::Arc;
use std::time::Instant;

const N: usize = 9;
type Res<T> = Result<T, Box<dyn Error>>;

fn main() -> Res<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args
        .iter()
        .map(String::as_str)
        .collect::<Vec<_>>()
        .as_slice()
    {
        ["dump", dir, out] => dump(dir, out),
        ["replay", problem, states] => replay(problem, states, 5),
        ["replay", problem, states, reps] => replay(problem, states, reps.parse()?),
        _ => Err(
            "usage: peer_replay dump SIM_DIR PROBLEM.csv | replay PROBLEM.csv STATES.csv [REPEATS]"
                .into(),
        ),
    }
}

fn read(path: &str) -> Res<String> {
    std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}").into())
}

/// The header line of the problem file.
fn header() -> String {
    let mut h = String::from("t_s,dt_s,used");
    let mut names = |prefix: &str, rows: usize, cols: usize| {
        for i in 0..rows {
            for j in 0..cols {
                let _ = write!(h, ",{prefix}{i}{j}");
            }
        }
    };
    names("y", 3, 1);
    names("h", 3, N);
    names("r", 3, 3);
    names("phi", N, N);
    names("q", N, N);
    names("x", N, 1);
    h
}

fn dump(dir: &str, out: &str) -> Res<()> {
    let nominal = ascent_core::nominal::Nominal::from_csv(
        &read(&format!("{dir}/nominal.csv"))?,
        "nominal.csv",
        None,
    )?;
    let stations = ascent_radar::station::read_stations_csv(
        &read(&format!("{dir}/stations.csv"))?,
        "stations.csv",
    )?;
    let mut radar =
        ascent_radar::csv::read_radar_csv(&read(&format!("{dir}/radar.csv"))?, "radar.csv", None)?
            .measurements;
    radar.sort_by_key(|m| m.epoch);

    let config = TrackConfig::default();
    let layout = StateLayout::PVA;
    let mut f: Filter<N> = Tuning::new(&config, &nominal).initial_filter(layout, &nominal)?;
    f.set_guard(None);
    // One fixed model for the whole replay (the pipeline's changes with the
    // flight): both peers then do the same arithmetic.
    let model = peer_model(&config);
    f.set_model(model)?;
    let mut channels = Vec::new();
    for s in stations.iter().filter(|s| s.measures.mask() == 0b111) {
        let c = RadarChannel::new(s, ModelOptions::default());
        let id = f.add_channel(Box::new(c.clone()), gate_of(&config))?;
        channels.push((s.name.clone(), c, id));
    }
    let ctx = Context {
        nominal: Some(&nominal),
        layout: &layout,
    };
    let p0 = f.covariance().diagonal();
    let mut text = format!(
        "# p0_diag: {}\n{}\n",
        p0.iter().map(f64::to_string).collect::<Vec<_>>().join(" "),
        header()
    );
    let (mut rows, mut used) = (0, 0);
    for m in &radar {
        let Some((_, channel, id)) = channels.iter().find(|(n, _, _)| *n == m.station) else {
            continue;
        };
        if m.present_mask() != 0b111 || m.epoch < f.epoch() {
            continue;
        }
        let obs = channel.observation(m);
        let dt = (m.epoch - f.epoch()).to_seconds();
        f.predict_to(m.epoch)?;
        let x_prior = *f.state();
        let mut lin = Linearization::<N>::default();
        if channel.linearize(&obs, &ctx, &x_prior, &mut lin).is_err() || lin.dim != 3 {
            continue;
        }
        let d = f.process(*id, &obs, &ctx);
        let (mut phi, mut q) = (SMatrix::<f64, N, N>::zeros(), SMatrix::<f64, N, N>::zeros());
        model.discretize(&layout, dt, &mut phi, &mut q);
        let h = lin.h.fixed_rows::<3>(0).into_owned();
        let y = lin.innovation.fixed_rows::<3>(0) + h * x_prior;
        let r = lin.r.fixed_view::<3, 3>(0, 0).into_owned();
        let _ = write!(
            text,
            "{},{dt},{}",
            nominal.t_s(m.epoch),
            u8::from(d.is_used())
        );
        let mut put_rows = |vals: &mut dyn Iterator<Item = f64>| {
            for v in vals {
                let _ = write!(text, ",{v:e}");
            }
        };
        put_rows(&mut y.iter().copied());
        put_rows(&mut h.transpose().iter().copied()); // row-major
        put_rows(&mut r.transpose().iter().copied());
        put_rows(&mut phi.transpose().iter().copied());
        put_rows(&mut q.transpose().iter().copied());
        put_rows(&mut f.state().iter().copied());
        text.push('\n');
        rows += 1;
        used += usize::from(d.is_used());
    }
    std::fs::write(out, text)?;
    println!("{rows} radar vectors ({used} used by the gate) of {dir} written to {out}");
    Ok(())
}

/// One row of the problem file.
struct Row {
    dt: f64,
    used: bool,
    y: SVector<f64, 3>,
    h: SMatrix<f64, 3, N>,
    r: SMatrix<f64, 3, 3>,
    x: SVector<f64, N>,
}

fn parse(text: &str) -> Res<(SVector<f64, N>, Vec<Row>)> {
    let mut p0 = None;
    let mut rows = Vec::new();
    for line in text.lines() {
        if let Some(rest) = line.strip_prefix("# p0_diag:") {
            let v: Vec<f64> = rest
                .split_whitespace()
                .map(str::parse)
                .collect::<Result<_, _>>()?;
            p0 = Some(SVector::<f64, N>::from_column_slice(&v));
            continue;
        }
        if line.starts_with("t_s") || line.is_empty() {
            continue;
        }
        let v: Vec<f64> = line.split(',').map(str::parse).collect::<Result<_, _>>()?;
        if v.len() != 3 + 3 + 3 * N + 9 + 2 * N * N + N {
            return Err(format!("a row of {} values", v.len()).into());
        }
        let mut at = 3;
        let mut take = |n: usize| {
            let s = &v[at..at + n];
            at += n;
            s.to_vec()
        };
        let y = SVector::<f64, 3>::from_column_slice(&take(3));
        let h = SMatrix::<f64, 3, N>::from_row_slice(&take(3 * N));
        let r = SMatrix::<f64, 3, 3>::from_row_slice(&take(9));
        let _phi = take(N * N);
        let _q = take(N * N);
        let x = SVector::<f64, N>::from_column_slice(&take(N));
        rows.push(Row {
            dt: v[1],
            used: v[2] != 0.0,
            y,
            h,
            r,
            x,
        });
    }
    Ok((p0.ok_or("no p0_diag line")?, rows))
}

/// Hands back row `obs.value[0]` of the problem: ν = y − H x, H, R.
struct Replay(Arc<Vec<Row>>);

impl Channel<N> for Replay {
    fn name(&self) -> &str {
        "replay"
    }

    fn linearize(
        &self,
        obs: &Observation,
        _ctx: &Context<'_>,
        x: &SVector<f64, N>,
        out: &mut Linearization<N>,
    ) -> Result<(), ChannelError> {
        let row = self
            .0
            .get(obs.value[0] as usize)
            .ok_or(ChannelError::Empty)?;
        out.dim = 3;
        let nu = row.y - row.h * x;
        for k in 0..3 {
            out.component[k] = k as u8;
            out.innovation[k] = nu[k];
            out.h.set_row(k, &row.h.row(k));
            for j in 0..3 {
                out.r[(k, j)] = row.r[(k, j)];
            }
        }
        Ok(())
    }
}

/// The 9-state model both peers run: Gauss–Markov acceleration deviation
/// with the configured τ and a fixed isotropic σ.
fn peer_model(config: &TrackConfig) -> ProcessModel {
    ProcessModel::new(Kinematics::GaussMarkovAcceleration {
        tau_s: config.acceleration_tau_s,
        sigma_mps2: PEER_SIGMA_MPS2,
    })
}

/// σ of the peers' acceleration deviation, m/s² (the pipeline's former
/// isotropic value; the comparison needs one fixed model, not a tuning).
const PEER_SIGMA_MPS2: f64 = 0.3;

fn replay(problem: &str, states: &str, repeats: usize) -> Res<()> {
    let (p0, rows) = parse(&read(problem)?)?;
    let rows = Arc::new(rows);
    // A nominal only to satisfy the context: the replay channel ignores it.
    let t0 = Epoch::from_gregorian_utc_at_midnight(2020, 6, 25);
    let site = ascent_core::frames::LaunchSite {
        geodetic: ascent_core::geodetic::Geodetic::from_degrees(45.92, 63.34, 90.0),
        azimuth_rad: 1.0,
        liftoff: t0,
    };
    let node = |t_s| ascent_core::hermite::Node {
        t_s,
        r_m: nalgebra::Vector3::zeros(),
        v_mps: nalgebra::Vector3::zeros(),
        a_mps2: None,
    };
    let nominal = ascent_core::nominal::Nominal::from_ssk_nodes(site, vec![node(0.0), node(1e4)])?;
    let layout = StateLayout::PVA;
    let ctx = Context {
        nominal: Some(&nominal),
        layout: &layout,
    };
    let config = TrackConfig::default();
    let model = peer_model(&config);
    let mut epochs = Vec::with_capacity(rows.len());
    let mut t = t0;
    for r in rows.iter() {
        t += Duration::from_seconds(r.dt);
        epochs.push(t);
    }
    let obs: Vec<Observation> = (0..rows.len())
        .map(|i| Observation::full(epochs[i], &[i as f64]))
        .collect();
    let mut best = f64::INFINITY;
    let mut out = Vec::with_capacity(rows.len());
    for _ in 0..repeats.max(1) {
        let mut f = Filter::<N>::new(
            layout,
            model,
            t0,
            SVector::zeros(),
            SMatrix::from_diagonal(&p0),
        )?;
        f.set_guard(None);
        let id = f.add_channel(
            Box::new(Replay(rows.clone())),
            GateConfig { gate: Gate::Open },
        )?;
        out.clear();
        let started = Instant::now();
        for (i, row) in rows.iter().enumerate() {
            f.predict_to(epochs[i])?;
            if row.used {
                let d = f.process(id, &obs[i], &ctx);
                if !d.is_used() {
                    return Err(format!("row {i}: the update failed: {:?}", d.outcome).into());
                }
            }
            out.push((*f.state(), f.covariance().diagonal()));
        }
        best = best.min(started.elapsed().as_secs_f64());
    }
    let worst = rows
        .iter()
        .zip(&out)
        .flat_map(|(r, (x, _))| (0..N).map(move |k| (x[k] - r.x[k]).abs() / r.x[k].abs().max(1.0)))
        .fold(0.0, f64::max);
    let mut text = String::from("x0,x1,x2,x3,x4,x5,x6,x7,x8,p0,p1,p2,p3,p4,p5,p6,p7,p8\n");
    for (x, p) in &out {
        let vals: Vec<String> = x.iter().chain(p.iter()).map(|v| format!("{v:e}")).collect();
        text.push_str(&vals.join(","));
        text.push('\n');
    }
    std::fs::write(states, text)?;
    println!("rows {}", rows.len());
    println!("replay_vs_run_max_rel_dx {worst:e}");
    println!("rust_ns_per_row {:.1}", best * 1e9 / rows.len() as f64);
    if worst > 1e-9 {
        return Err(format!("the replay departs from the run by {worst:e}").into());
    }
    Ok(())
}
