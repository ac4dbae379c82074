#![allow(clippy::unwrap_used, clippy::expect_used)] // benchmark set-up: a failure is a failed benchmark
//! brakevib's DOPRI5 against the `ode_solvers` crate's Dopri5 on the paper's block
//! problem: same rtol/atol, dense output at the same 10 kHz, and the same accuracy
//! check (largest deviation of ẏ from a run at rtol = atol = 1e-14, printed before the
//! timings). Both solvers are ports of Hairer's DOPRI5 and take the same steps, so the
//! timings compare the cost per step and of the resampling. Beside them, brakevib's
//! exact step of the same linear equation (`numerics::ode::exact`, as the event driver
//! takes it for the block's linear phases): the propagator over each output interval,
//! whose accuracy does not depend on rtol.  `cargo bench --bench peer`
use criterion::{criterion_group, criterion_main, Criterion};
use numerics::events::Model;
use numerics::ode::exact::ExactStepper;
use numerics::ode::{Control, OdeSystem};
use ode_solvers::{Dopri5, Vector2};
use physics::block::oscillator::FrictionOscillator;
use physics::block::{self, Block};
use physics::contact::Phase;
use study::Scenario;

struct Peer(Block);

impl ode_solvers::System<f64, Vector2<f64>> for Peer {
    fn system(&self, t: f64, y: &Vector2<f64>, dy: &mut Vector2<f64>) {
        let mut d = [0.0; 2];
        self.0.rhs(t, y.as_slice(), &mut d);
        dy[0] = d[0];
        dy[1] = d[1];
    }
}

const FS: f64 = 10_000.0;

/// The peer's solve with dense output on the grid: its statistics and ẏ samples.
fn peer_dopri5(
    m: Block,
    t_end: f64,
    rtol: f64,
    atol: f64,
) -> (ode_solvers::dop_shared::Stats, Vec<f64>) {
    let mut s = Dopri5::new(
        Peer(m),
        0.0,
        t_end,
        1.0 / FS,
        Vector2::new(0.0, 0.0),
        rtol,
        atol,
    );
    let stats = s.integrate().expect("the peer's run finishes");
    (stats, s.y_out().iter().map(|y| y[1]).collect())
}

/// brakevib's exact step of the block's slip (the model's own linear form and forcing)
/// with y, ẏ stored on the grid: its exact-step count and the ẏ samples.
fn exact_grid(m: &Block, t_end: f64, opts: &numerics::ode::Options) -> (u32, Vec<f64>) {
    let osc = FrictionOscillator::from_block(m);
    let slip = Phase::Slip { direction: 1 };
    let mut stepper = ExactStepper::new(osc.linear(slip).expect("the paper's slip is linear"));
    let n = (t_end * FS).floor() as usize;
    let (mut y, mut v) = (Vec::with_capacity(n + 1), Vec::with_capacity(n + 1));
    y.push(0.0);
    v.push(0.0);
    let mut buf = [0.0; 2];
    let out = stepper
        .integrate(
            |t| osc.forcing(slip, t),
            0.0,
            &[0.0, 0.0],
            t_end,
            FS,
            opts,
            |d| {
                d.eval(d.t1(), &mut buf);
                y.push(buf[0]);
                v.push(buf[1]);
                Control::Continue
            },
        )
        .expect("the exact run finishes");
    // One step per output interval (ρ h ≤ θ at the chain's rtol): each step's end is a
    // sample. Finer steps would end between the samples, and this record would be wrong.
    assert_eq!(v.len(), n + 1, "one exact step per output interval");
    v.truncate(n);
    (out.stats.exact_steps, v)
}

fn reference(m: Block, t_end: f64) -> Vec<f64> {
    // The peer's DOP853 stops on this problem (its stiffness test fires at t ≈ 2 ms even
    // at tight tolerances), so the reference is brakevib's DOPRI5 at rtol = atol = 1e-14
    // (52 727 steps; the peer's own DOPRI5 at rtol 1e-13 lies within 6.4e-13 m/s of it,
    // so it resolves the exact step's 1.1e-11; the 1e-12 run used before was itself
    // 5e-11 off); scripts/scipy_compare.py checks both against SciPy's DOP853.
    let opts = numerics::ode::Options {
        rtol: 1e-14,
        atol: 1e-14,
        max_steps: 10_000_000,
        ..numerics::ode::Options::default()
    };
    block::reference_run(&m, t_end, FS, &opts)
        .expect("the reference run finishes")
        .states
        .swap_remove(1)
}

fn max_dev(a: &[f64], b: &[f64]) -> f64 {
    assert!(
        a.len().min(b.len()) + 1 >= a.len().max(b.len()),
        "both runs sample the same grid"
    );
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

fn bench(c: &mut Criterion) {
    let s = Scenario::paper_cast_iron();
    let st = study::setup(&s).unwrap();
    let (m, t_end) = (st.model, st.duration_s);
    let reference = reference(m.clone(), t_end);
    let mut g = c.benchmark_group("ode-vs-peer");
    let (exact_steps, exact_v) = exact_grid(&m, t_end, &st.options);
    eprintln!(
        "exact step: {exact_steps} steps, 0 RHS, max |Δẏ| = {:.3e} m/s",
        max_dev(&exact_v, &reference)
    );
    g.bench_function("brakevib-exact", |b| {
        b.iter(|| exact_grid(&m, t_end, &st.options).1.len())
    });
    // Down to the peer's rtol 1e-12, whose error is below the exact step's: equal
    // accuracy lies between its 1e-11 and 1e-12 rows.
    for (rtol, atol) in [
        (1e-6, 1e-9),
        (1e-8, 1e-11),
        (1e-10, 1e-13),
        (1e-11, 1e-14),
        (1e-12, 1e-15),
    ] {
        let opts = numerics::ode::Options {
            rtol,
            atol,
            ..st.options
        };
        let ours = block::reference_run(&m, t_end, FS, &opts).unwrap();
        let (peer_stats, peer_v) = peer_dopri5(m.clone(), t_end, rtol, atol);
        eprintln!(
            "rtol {rtol:e}: brakevib {} accepted / {} rejected / {} RHS, max |Δẏ| = {:.3e} m/s; ode_solvers {} accepted / {} rejected / {} RHS, max |Δẏ| = {:.3e} m/s",
            ours.stats.accepted,
            ours.stats.rejected,
            ours.stats.rhs_evaluations,
            max_dev(&ours.states[1], &reference),
            peer_stats.accepted_steps,
            peer_stats.rejected_steps,
            peer_stats.num_eval,
            max_dev(&peer_v, &reference),
        );
        // Equal work: the solve and y, ẏ on the uniform grid (the peer stores the same).
        g.bench_function(format!("brakevib/rtol={rtol:e}"), |b| {
            b.iter(|| block::reference_run(&m, t_end, FS, &opts).map(|x| x.t_s.len()))
        });
        g.bench_function(format!("ode_solvers/rtol={rtol:e}"), |b| {
            b.iter(|| peer_dopri5(m.clone(), t_end, rtol, atol).1.len())
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
