#![allow(clippy::unwrap_used, clippy::expect_used)] // benchmark set-up: a failure is a failed benchmark
//! Cost of the solid (axisymmetric-harmonic) model of the compensator: the 30 × 290 mm
//! rod at a 3 mm mesh, harmonics 0–2, modes to 5 kHz, and its parts.
//! `cargo bench --bench solid`
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use physics::modal::solid::{assemble, eigen_below, Problem, Supports};
use physics::modal::{solid_modes, SolidInput};
use std::hint::black_box;

fn whole(c: &mut Criterion) {
    let mut g = c.benchmark_group("solid");
    g.sample_size(30);
    for h in [5.0, 3.0, 2.0] {
        let mut s = SolidInput::plain_rod(30.0, 290.0);
        s.mesh_mm = h;
        g.bench_with_input(BenchmarkId::new("30x290-n0..2-5kHz", h), &s, |b, s| {
            b.iter(|| solid_modes(black_box(s)).map(|r| r.modes.len()))
        });
    }
    g.finish();
}

fn parts(c: &mut Criterion) {
    let s = SolidInput::plain_rod(30.0, 290.0);
    let mesh = s.mesh().unwrap();
    let el = s.elastic();
    let limit = (std::f64::consts::TAU * s.max_frequency_hz).powi(2);
    let mut g = c.benchmark_group("solid-part");
    g.sample_size(30);
    g.bench_function("mesh", |b| {
        b.iter(|| black_box(&s).mesh().map(|m| m.nodes.len()))
    });
    for p in Problem::up_to(2) {
        let name = format!("{p:?}");
        g.bench_function(BenchmarkId::new("assemble", &name), |b| {
            b.iter(|| assemble(&mesh, &el, black_box(p), Supports::MODEL).dof())
        });
        let sys = assemble(&mesh, &el, p, Supports::MODEL);
        g.bench_function(BenchmarkId::new("factor", &name), |b| {
            b.iter(|| {
                sys.k
                    .ldlt_shifted(&sys.m, black_box(limit), "k")
                    .map(|f| f.negative_pivots())
            })
        });
        g.bench_function(BenchmarkId::new("eigen", &name), |b| {
            b.iter(|| eigen_below(&sys.k, &sys.m, black_box(limit), 60).map(|e| e.steps))
        });
    }
    g.finish();
}

criterion_group!(benches, whole, parts);
criterion_main!(benches);
