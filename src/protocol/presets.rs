//! The protocols a run config names by kind, as programs of steps: the study's shear cycles,
//! coarsening, and a list of stages as written.

use super::program::{Drive, Label, Node, Phase, Program, Step};
use super::stage::{SlideTarget, Stage};
use super::table::{ProtocolConfig, ProtocolKind, Spacing};
use crate::shear::{cycle_legs, increment_strain};

/// The program of a `[protocol]` table.
pub fn program(p: &ProtocolConfig) -> Program {
    match p.kind {
        ProtocolKind::Cycles => cycles(p),
        ProtocolKind::Coarsening => coarsening(p),
        ProtocolKind::Stages => Program::new(nodes(&p.stages, p.temperature)),
    }
}

/// The study: `cycles` × the four legs 0 → +θ → 0 → −θ → 0, each slide in `incremental`
/// pieces with its share of `hot_mcs` at `temperature` and of `cold_mcs` at T = 0 after each
/// piece, a row at the end of the leg. Every row's temperature column is the hot one.
pub fn cycles(p: &ProtocolConfig) -> Program {
    let n = p.incremental;
    let label = |phase| Label {
        phase,
        temperature: p.temperature,
    };
    let share = |total: u64, k: u64| total * k / n - total * (k - 1) / n;
    let mut body = Vec::new();
    for (from, to) in cycle_legs(p.max_angle_deg) {
        for k in 1..=n {
            body.push(Node::Step(Step::Slide {
                target: SlideTarget::ToStrain(increment_strain(from, to, k, n)),
                steps: 1,
                mcs: 0,
                temperature: p.temperature,
                measure_every: 0,
                snapshot_every: 0,
                label: label(Phase::Hot),
            }));
            for (mcs, temperature, phase) in [
                (share(p.hot_mcs, k), p.temperature, Phase::Hot),
                (share(p.cold_mcs, k), 0.0, Phase::Cold),
            ] {
                if mcs > 0 {
                    body.push(hold(mcs, temperature, label(phase)));
                }
            }
        }
        let last = if p.cold_mcs > 0 {
            Phase::Cold
        } else {
            Phase::Hot
        };
        body.push(Node::Step(Step::Measure {
            label: Some(label(last)),
        }));
    }
    Program::new(vec![Node::Repeat {
        times: p.cycles,
        body,
    }])
}

fn hold(mcs: u64, temperature: f64, label: Label) -> Node {
    Node::Step(Step::Run {
        mcs,
        temperature,
        drive: Drive::Still,
        measure_every: 0,
        snapshot_every: 0,
        label,
    })
}

/// Coarsening: MCS at the one temperature up to each of [`measurement_times`], a row at each.
pub fn coarsening(p: &ProtocolConfig) -> Program {
    let label = Label {
        phase: Phase::Hold,
        temperature: p.temperature,
    };
    let mut nodes = Vec::new();
    let mut now = 0;
    for t in measurement_times(p) {
        nodes.push(hold(t - now, p.temperature, label));
        nodes.push(Node::Step(Step::Measure { label: Some(label) }));
        now = t;
    }
    Program::new(nodes)
}

/// The MCS of a coarsening run's measurements after MCS 0: strictly increasing, the last
/// `p.mcs`. Geometric times are `first · (mcs / first)^(i / (n − 1))` rounded to whole MCS;
/// times that round to the same MCS are merged, so there may be fewer than `p.measurements`.
pub fn measurement_times(p: &ProtocolConfig) -> Vec<u64> {
    let n = p.measurements.max(1);
    let mut times: Vec<u64> = match p.spacing {
        Spacing::Even => (1..=n).map(|i| p.mcs * i / n).collect(),
        Spacing::Geometric => {
            let first = p.first_mcs.clamp(1, p.mcs) as f64;
            let ratio = p.mcs as f64 / first;
            (0..n)
                .map(|i| {
                    if i + 1 == n {
                        p.mcs
                    } else {
                        let f = i as f64 / (n - 1).max(1) as f64;
                        (first * ratio.powf(f)).round() as u64
                    }
                })
                .collect()
        }
    };
    times.retain(|&t| t > 0);
    times.dedup();
    times
}

/// The stage protocol `froth config --kind stages` shows: a step strain to 9° in nine
/// increments and its relaxation, three periods of oscillatory shear, the slide back to 0.
pub fn example_stages() -> Vec<Stage> {
    vec![
        Stage::Slide {
            target: SlideTarget::ToDeg(9.0),
            steps: 9,
            mcs: 10,
            temperature: None,
            measure_every: 0,
            snapshot_every: 0,
        },
        Stage::Hold {
            mcs: 400,
            temperature: None,
            measure_every: 50,
            snapshot_every: 0,
        },
        Stage::Snapshot,
        Stage::Repeat {
            times: 3,
            stages: vec![
                Stage::Oscillate {
                    amplitude: 0.1,
                    period_mcs: 200,
                    mcs: 200,
                    temperature: None,
                    measure_every: 25,
                    snapshot_every: 0,
                },
                Stage::Snapshot,
            ],
        },
        Stage::Slide {
            target: SlideTarget::ToDeg(0.0),
            steps: 1,
            mcs: 0,
            temperature: None,
            measure_every: 0,
            snapshot_every: 0,
        },
        Stage::Measure,
    ]
}

/// Stages as written, `temperature` where a stage gives none.
fn nodes(stages: &[Stage], temperature: f64) -> Vec<Node> {
    let label = |phase, t: f64| Label {
        phase,
        temperature: t,
    };
    stages
        .iter()
        .map(|s| match s {
            Stage::Slide {
                target,
                steps,
                mcs,
                temperature: t,
                measure_every,
                snapshot_every,
            } => {
                let t = t.unwrap_or(temperature);
                Node::Step(Step::Slide {
                    target: *target,
                    steps: *steps,
                    mcs: *mcs,
                    temperature: t,
                    measure_every: *measure_every,
                    snapshot_every: *snapshot_every,
                    label: label(Phase::Slide, t),
                })
            }
            Stage::Hold {
                mcs,
                temperature: t,
                measure_every,
                snapshot_every,
            } => run(
                *mcs,
                t.unwrap_or(temperature),
                Drive::Still,
                (*measure_every, *snapshot_every),
                Phase::Hold,
            ),
            Stage::Shear {
                rate,
                mcs,
                temperature: t,
                measure_every,
                snapshot_every,
            } => run(
                *mcs,
                t.unwrap_or(temperature),
                Drive::Rate(*rate),
                (*measure_every, *snapshot_every),
                Phase::Shear,
            ),
            Stage::Oscillate {
                amplitude,
                period_mcs,
                mcs,
                temperature: t,
                measure_every,
                snapshot_every,
            } => run(
                *mcs,
                t.unwrap_or(temperature),
                Drive::Sine {
                    amplitude: *amplitude,
                    period: *period_mcs,
                },
                (*measure_every, *snapshot_every),
                Phase::Oscillate,
            ),
            Stage::Measure => Node::Step(Step::Measure { label: None }),
            Stage::Snapshot => Node::Step(Step::Snapshot),
            Stage::Repeat { times, stages } => Node::Repeat {
                times: *times,
                body: nodes(stages, temperature),
            },
        })
        .collect()
}

fn run(
    mcs: u64,
    temperature: f64,
    drive: Drive,
    (measure_every, snapshot_every): (u64, u64),
    phase: Phase,
) -> Node {
    Node::Step(Step::Run {
        mcs,
        temperature,
        drive,
        measure_every,
        snapshot_every,
        label: Label { phase, temperature },
    })
}

/// Where a checkpoint of froth before stages stood, as a position in today's program: it
/// counted sub-steps done (`substeps`) and, inside the next, slide pieces applied and MCS run.
pub fn position_of_old_checkpoint(
    program: &Program,
    kind: ProtocolKind,
    substeps: u64,
    pieces_slid: u64,
    mcs_done: u64,
) -> (u64, u64) {
    // Both old kinds had sub-steps of equal step counts, each ending with its measure step.
    let per_substep = match kind {
        ProtocolKind::Cycles => program.len() / program.measurements().max(1),
        _ => 2,
    };
    let mut index = substeps * per_substep;
    let (mut pieces, mut mcs) = (0, mcs_done);
    while let Some(step) = program.at(index) {
        match step {
            Step::Slide { .. } if pieces < pieces_slid => pieces += 1,
            Step::Run { mcs: m, .. } if mcs >= *m => mcs -= m,
            _ => break,
        }
        index += 1;
    }
    (index, mcs)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn protocol(mcs: u64, measurements: u64, spacing: Spacing, first_mcs: u64) -> ProtocolConfig {
        ProtocolConfig {
            kind: ProtocolKind::Coarsening,
            mcs,
            measurements,
            spacing,
            first_mcs,
            ..ProtocolConfig::default()
        }
    }

    #[test]
    fn even_times_split_the_run_equally() {
        let t = measurement_times(&protocol(1000, 4, Spacing::Even, 1));
        assert_eq!(t, vec![250, 500, 750, 1000]);
    }

    #[test]
    fn geometric_times_have_equal_ratios_and_end_at_the_run_length() {
        let t = measurement_times(&protocol(100_000, 5, Spacing::Geometric, 10));
        assert_eq!(t, vec![10, 100, 1000, 10_000, 100_000]);
    }

    #[test]
    fn geometric_times_that_round_alike_are_merged() {
        let t = measurement_times(&protocol(20, 30, Spacing::Geometric, 1));
        assert!(t.windows(2).all(|w| w[0] < w[1]), "{t:?}");
        assert_eq!((t[0], *t.last().unwrap()), (1, 20));
        assert!(t.len() < 30 && t.len() > 10, "{t:?}");
    }

    #[test]
    fn one_measurement_is_at_the_end() {
        assert_eq!(
            measurement_times(&protocol(77, 1, Spacing::Geometric, 5)),
            vec![77]
        );
        assert_eq!(
            measurement_times(&protocol(77, 1, Spacing::Even, 5)),
            vec![77]
        );
    }

    #[test]
    fn the_study_cycle_has_its_mcs_and_four_rows_a_cycle() {
        let p = ProtocolConfig {
            cycles: 3,
            hot_mcs: 7,
            cold_mcs: 5,
            incremental: 3,
            ..ProtocolConfig::default()
        };
        let prog = cycles(&p);
        assert_eq!(prog.mcs(), 3 * 4 * 12);
        assert_eq!(prog.measurements(), 12);
        // Per leg: 3 slides, 3 hot shares (2, 2, 3), 3 cold shares (1, 2, 2), a measure.
        assert_eq!(prog.len(), 3 * 4 * 10);
        let legs = cycle_legs(p.max_angle_deg);
        let Some(Step::Slide { target, .. }) = prog.at(10 + 6) else {
            panic!()
        };
        assert_eq!(*target, SlideTarget::ToStrain(legs[1].1));
    }

    #[test]
    fn old_checkpoint_positions_land_on_the_same_mcs() {
        let p = ProtocolConfig {
            cycles: 2,
            hot_mcs: 7000,
            cold_mcs: 5000,
            incremental: 3,
            ..ProtocolConfig::default()
        };
        let prog = cycles(&p);
        // Leg 1 of cycle 0 (sub-step 1), piece 2 slid, 4293 MCS in: piece 1 ran 2333 + 1666,
        // so 294 MCS into piece 2's hot share (step 1·10 + 4).
        assert_eq!(
            position_of_old_checkpoint(&prog, ProtocolKind::Cycles, 1, 2, 4293),
            (14, 294)
        );
        // At the start of a sub-step.
        assert_eq!(
            position_of_old_checkpoint(&prog, ProtocolKind::Cycles, 5, 0, 0),
            (50, 0)
        );
        // A piece's MCS all run, the next slide not yet made.
        assert_eq!(
            position_of_old_checkpoint(&prog, ProtocolKind::Cycles, 0, 1, 3999),
            (3, 0)
        );
        let c = ProtocolConfig {
            kind: ProtocolKind::Coarsening,
            ..ProtocolConfig::default()
        };
        let prog = coarsening(&c);
        assert_eq!(
            position_of_old_checkpoint(&prog, ProtocolKind::Coarsening, 3, 0, 2),
            (6, 2)
        );
    }
}
