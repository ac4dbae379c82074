#![allow(clippy::unwrap_used, clippy::expect_used)] // benchmark set-up: a failure is a failed benchmark
//! Cost of each stage and of the whole chain, and how it grows with duration,
//! stiffness, rtol and element count.  `cargo bench --bench chain`
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use numerics::spectrum::Analyser;
use physics::contact::BlockColumn;
use physics::modal;
use std::hint::black_box;
use study::{Engine, Scenario};

fn scenarios() -> Vec<(&'static str, Scenario)> {
    let mut stiff = Scenario::paper_cast_iron();
    stiff.stiffness_n_m = 2e7; // 616 Hz block, stability-limited steps after the transient
    let mut long = Scenario::paper_cast_iron();
    long.stopping_basis = study::scenario::StoppingBasis::BrakeForce;
    long.deceleration_m_s2 = None; // 0.87 m/s² from the brake force
    long.duration_s = None; // 12.7 s braking
    long.sample_rate_hz = 5000.0;
    vec![
        ("paper-cast-iron", Scenario::paper_cast_iron()),
        ("paper-composite", Scenario::paper_composite()),
        ("stiff", stiff),
        ("long", long),
    ]
}

fn whole_chain(c: &mut Criterion) {
    let mut g = c.benchmark_group("chain");
    for (name, s) in scenarios() {
        let mut cold = Engine::default();
        g.bench_with_input(BenchmarkId::new("cold", name), &s, |b, s| {
            b.iter(|| {
                cold.forget_modes();
                cold.run(black_box(s)).map(|r| r.response.samples)
            })
        });
        let mut warm = Engine::default();
        g.bench_with_input(BenchmarkId::new("modal-cached", name), &s, |b, s| {
            b.iter(|| warm.run(black_box(s)).map(|r| r.response.samples))
        });
    }
    g.finish();
}

fn stages(c: &mut Criterion) {
    let s = Scenario::paper_cast_iron();
    let setup = study::setup(&s).unwrap();
    let oscillator = study::inputs::oscillator(&s, &setup.model);
    let motion = numerics::events::simulate(
        &oscillator,
        setup.duration_s,
        s.sample_rate_hz,
        &setup.options,
    )
    .unwrap();
    let mut g = c.benchmark_group("stage");
    g.bench_function("brake+stopping+friction", |b| {
        b.iter(|| study::setup(black_box(&s)).map(|x| x.duration_s))
    });
    g.bench_function("ode", |b| {
        b.iter(|| {
            numerics::events::simulate(
                &oscillator,
                setup.duration_s,
                s.sample_rate_hz,
                &setup.options,
            )
            .map(|m| m.series.len())
        })
    });
    let mut an = Analyser::default();
    g.bench_function("spectrum", |b| {
        b.iter(|| {
            an.analyse(
                black_box(motion.series.col(BlockColumn::VRel)),
                s.sample_rate_hz,
            )
            .map(|r| r.peaks.len())
        })
    });
    g.bench_function("modal", |b| {
        b.iter(|| {
            (
                modal::modes(black_box(&study::inputs::modal(&s))).map(|m| m.len()),
                modal::convergence(&study::inputs::modal(&s)).len(),
            )
        })
    });
    g.finish();
}

fn growth(c: &mut Criterion) {
    let mut g = c.benchmark_group("ode-growth");
    g.sample_size(20);
    for duration in [1.0, 2.832, 10.0] {
        let s = Scenario {
            duration_s: Some(duration),
            deceleration_m_s2: Some(11.11 / duration.max(2.832)),
            ..Scenario::paper_cast_iron()
        };
        let st = study::setup(&s).unwrap();
        g.bench_with_input(BenchmarkId::new("duration_s", duration), &st, |b, st| {
            b.iter(|| {
                numerics::events::simulate(
                    &study::inputs::oscillator(&s, &st.model),
                    st.duration_s,
                    10_000.0,
                    &st.options,
                )
                .map(|m| m.stats.accepted)
            })
        });
    }
    for k in [6.604e5, 4e6, 2e7] {
        let s = Scenario {
            stiffness_n_m: k,
            ..Scenario::paper_cast_iron()
        };
        let st = study::setup(&s).unwrap();
        g.bench_with_input(BenchmarkId::new("stiffness_n_m", k), &st, |b, st| {
            b.iter(|| {
                numerics::events::simulate(
                    &study::inputs::oscillator(&s, &st.model),
                    st.duration_s,
                    10_000.0,
                    &st.options,
                )
                .map(|m| m.stats.accepted)
            })
        });
    }
    for rtol in [1e-4, 1e-6, 1e-8, 1e-10] {
        let s = Scenario {
            rtol,
            atol: rtol * 1e-3,
            ..Scenario::paper_cast_iron()
        };
        let st = study::setup(&s).unwrap();
        g.bench_with_input(BenchmarkId::new("rtol", rtol), &st, |b, st| {
            b.iter(|| {
                numerics::events::simulate(
                    &study::inputs::oscillator(&s, &st.model),
                    st.duration_s,
                    10_000.0,
                    &st.options,
                )
                .map(|m| m.stats.accepted)
            })
        });
    }
    g.finish();
    let mut g = c.benchmark_group("modal-growth");
    g.sample_size(20);
    for elements in [10u32, 40, 160, 640, 2560] {
        let s = Scenario {
            elements,
            ..Scenario::paper_cast_iron()
        };
        g.bench_with_input(BenchmarkId::new("elements", elements), &s, |b, s| {
            b.iter(|| modal::modes(black_box(&study::inputs::modal(s))).map(|m| m.len()))
        });
    }
    g.finish();
}

criterion_group!(benches, whole_chain, stages, growth);
criterion_main!(benches);
