//! Criterion benches of the Metropolis kernel: one MCS of the study's foam per sampler and
//! neighbour order, and of the peers' foam.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use froth::engine::Sampler;
use froth::{init, Config};

fn study_mcs(c: &mut Criterion) {
    let mut g = c.benchmark_group("kernel");
    for (order, sampler) in [
        (1usize, Sampler::Naive),
        (2, Sampler::Naive),
        (5, Sampler::Naive),
        (5, Sampler::Skip),
        (5, Sampler::Stripes),
    ] {
        let mut cfg = Config::default();
        cfg.model.neighbor_order = order;
        cfg.engine.sampler = sampler;
        let mut sim = init::prepare(&cfg).unwrap();
        g.throughput(Throughput::Elements(sim.grid.sites() as u64));
        g.bench_function(
            format!("study-63 order {order} {sampler:?}, 1 MCS at T=2"),
            |b| b.iter(|| sim.run_mcs(1, 2.0)),
        );
    }
    let peer = froth::bench::default_peer_labels();
    if peer.exists() {
        let mut sim = init::prepare(&froth::bench::peer_config(&peer)).unwrap();
        sim.run_mcs(200, 1.0);
        g.throughput(Throughput::Elements(sim.grid.sites() as u64));
        g.bench_function("peer-foam naive, 1 MCS at T=1", |b| {
            b.iter(|| sim.run_mcs(1, 1.0))
        });
    }
    g.finish();
}

criterion_group!(benches, study_mcs);
criterion_main!(benches);
