//! Criterion benches of the Metropolis kernel: one MCS of the study's foam per sampler and
//! neighbour order, and of the peers' foam per sampler; ΔH alone in both arithmetic forms.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use froth::engine::Sampler;
use froth::hamiltonian::IntegerEnergy;
use froth::init;

fn study_mcs(c: &mut Criterion) {
    let mut g = c.benchmark_group("kernel");
    for (order, sampler) in [
        (1usize, Sampler::Naive),
        (2, Sampler::Naive),
        (5, Sampler::Naive),
        (5, Sampler::Skip),
        (5, Sampler::Stripes),
    ] {
        let mut cfg = froth::bench::study_workload_config();
        cfg.model.neighbor_order = order;
        cfg.engine.sampler = sampler;
        let mut sim = init::prepare(&cfg).unwrap();
        g.throughput(Throughput::Elements(sim.grid.sites() as u64));
        g.bench_function(
            format!("study-63 order {order} {sampler:?}, 1 MCS at T=2"),
            |b| b.iter(|| sim.run_mcs(1, 2.0)),
        );
    }
    let peer = froth::bench::peer_labels(None).unwrap();
    for sampler in [Sampler::Naive, Sampler::Skip] {
        let mut sim = init::prepare_labels(&froth::bench::peer_config(), &peer).unwrap();
        sim.sampler = sampler;
        sim.run_mcs(200, 1.0);
        g.throughput(Throughput::Elements(sim.grid.sites() as u64));
        g.bench_function(format!("peer-foam {sampler:?}, 1 MCS at T=1"), |b| {
            b.iter(|| sim.run_mcs(1, 1.0))
        });
    }
    g.finish();
}

/// ΔH alone, floating-point and integer forms, over a fixed list of moves on the study's foam.
fn delta_h(c: &mut Criterion) {
    let mut g = c.benchmark_group("delta_h");
    let sim = init::prepare(&froth::bench::study_workload_config()).unwrap();
    let (w, h) = (sim.grid.width(), sim.grid.height());
    let moves: Vec<(usize, u32, u32)> = (0..4096)
        .map(|i| {
            let (x, y) = ((i * 7919) % w, (i * 104_729) % h);
            let idx = sim.grid.index(x, y);
            let new = sim.grid.at(idx + 1);
            (idx, sim.grid.at(idx), new)
        })
        .filter(|&(_, old, new)| old != new && new != sim.cells.wall_id())
        .collect();
    g.throughput(Throughput::Elements(moves.len() as u64));
    g.bench_function("order 5, floating point", |b| {
        b.iter(|| {
            moves
                .iter()
                .map(|&(i, o, n)| sim.hamiltonian.delta_h(&sim.grid, &sim.cells, i, o, n))
                .sum::<f64>()
        })
    });
    let integer = IntegerEnergy::new(&sim.hamiltonian, &sim.cells).expect("integer model");
    g.bench_function("order 5, integer", |b| {
        b.iter(|| {
            moves
                .iter()
                .map(|&(i, o, n)| {
                    integer.delta_h(&sim.hamiltonian, &sim.cells, sim.grid.raw(), i, o, n)
                })
                .sum::<i64>()
        })
    });
    g.finish();
}

criterion_group!(benches, study_mcs, delta_h);
criterion_main!(benches);
