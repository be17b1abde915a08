//! How the cost per copy attempt grows with lattice size and neighbour order.
//!
//! `cargo run --release --example scaling` prints two tables (markdown): attempts per second
//! against lattice size for the naive, skip and (one-thread) stripe samplers at T = 2, and
//! against the energy's neighbour order on the study's foam. Each cell times about 10^8
//! attempts after 3 MCS of warm-up.

use std::time::Instant;

use froth::config::BoundaryY;
use froth::engine::Sampler;
use froth::{init, Config};

fn attempts_per_second(cfg: &Config) -> (usize, f64) {
    let mut sim = init::prepare(cfg).expect("a valid foam");
    sim.run_mcs(3, cfg.protocol.temperature);
    let sites = sim.grid.sites();
    let mcs = (1e8 / sites as f64).ceil() as u64;
    let t = Instant::now();
    sim.run_mcs(mcs, cfg.protocol.temperature);
    (
        sites,
        (mcs * sites as u64) as f64 / t.elapsed().as_secs_f64(),
    )
}

fn main() {
    println!(
        "| bubbles | sites | lattice MiB | naive attempts/s | skip attempts/s | stripes attempts/s |"
    );
    println!("|---|---|---|---|---|---|");
    for n in [10usize, 20, 40, 80, 160, 320, 480] {
        let mut row = Vec::new();
        let mut sites = 0;
        for sampler in [Sampler::Naive, Sampler::Skip, Sampler::Stripes] {
            let mut cfg = froth::bench::study_workload_config();
            cfg.model.boundary_y = BoundaryY::Periodic;
            cfg.cavity.area_ratio = 0.0;
            cfg.foam.bubbles_x = n;
            cfg.foam.bubbles_y = n + n / 6;
            cfg.foam.relax_mcs = 5;
            cfg.engine.sampler = sampler;
            let (s, r) = attempts_per_second(&cfg);
            sites = s;
            row.push(r);
        }
        println!(
            "| {n}×{} | {sites} | {:.1} | {:.3e} | {:.3e} | {:.3e} |",
            n + n / 6,
            sites as f64 * 4.0 / (1 << 20) as f64,
            row[0],
            row[1],
            row[2]
        );
    }
    println!();
    println!(
        "| neighbour order | neighbours | naive, uniform J | skip, uniform J | skip, J_wall = 2 |"
    );
    println!("|---|---|---|---|---|");
    for order in 1..=6usize {
        let mut row = Vec::new();
        for (sampler, j_wall) in [
            (Sampler::Naive, 1.0),
            (Sampler::Skip, 1.0),
            (Sampler::Skip, 2.0),
        ] {
            let mut cfg = froth::bench::study_workload_config();
            cfg.model.neighbor_order = order;
            cfg.model.j_wall = j_wall;
            cfg.engine.sampler = sampler;
            row.push(attempts_per_second(&cfg).1);
        }
        let k = froth::lattice::Neighborhood::new(order)
            .expect("order")
            .len();
        println!(
            "| {order} | {k} | {:.3e} | {:.3e} | {:.3e} |",
            row[0], row[1], row[2]
        );
    }
}
