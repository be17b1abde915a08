//! A protocol ready to run: steps, with repeat blocks kept as blocks, so that a run of a
//! million cycles costs no memory and a position is one number, the index of the step in the
//! protocol read out in full.

use serde::{Deserialize, Serialize};

use super::stage::SlideTarget;

/// Where in the protocol a measurement was taken.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Phase {
    Start,
    Hot,
    Cold,
    /// A coarsening run's MCS, all at its one temperature, or a hold stage's.
    Hold,
    /// A slide stage's (its increments and the MCS after them).
    Slide,
    /// A steady shear stage's.
    Shear,
    /// An oscillatory shear stage's.
    Oscillate,
    /// Taken by hand (the Python API's `measure()`), outside the protocol.
    Manual,
}

/// What rows measured in (or right after) a step say: their phase and temperature columns.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Label {
    pub phase: Phase,
    pub temperature: f64,
}

/// How the strain moves during a run of MCS.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Drive {
    Still,
    /// Before MCS t (from 1) of the step the strain is γ₀ + rate·t.
    Rate(f64),
    /// Before MCS t (from 1) the strain is γ₀ + amplitude·sin(2π t / period).
    Sine {
        amplitude: f64,
        period: u64,
    },
}

impl Drive {
    /// The strain before MCS `t` (from 1) of a step started at strain `from`.
    pub fn strain(self, from: f64, t: u64) -> f64 {
        match self {
            Drive::Still => from,
            Drive::Rate(rate) => from + rate * t as f64,
            Drive::Sine { amplitude, period } => {
                let phase = (t % period) as f64 / period as f64;
                from + amplitude * (std::f64::consts::TAU * phase).sin()
            }
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub enum Step {
    /// Slides to `target` in `steps` increments, `mcs` MCS at `temperature` after each.
    Slide {
        target: SlideTarget,
        steps: u64,
        mcs: u64,
        temperature: f64,
        measure_every: u64,
        /// A snapshot at every this many of the step's `measure_every` rows (0: none).
        snapshot_every: u64,
        label: Label,
    },
    /// `mcs` MCS at `temperature`, the strain driven by `drive`.
    Run {
        mcs: u64,
        temperature: f64,
        drive: Drive,
        measure_every: u64,
        /// A snapshot at every this many of the step's `measure_every` rows (0: none).
        snapshot_every: u64,
        label: Label,
    },
    /// A row now, labelled `label` (or as the last step that ran MCS).
    Measure {
        label: Option<Label>,
    },
    Snapshot,
}

impl Step {
    /// The MCS the step runs.
    pub fn mcs(&self) -> u64 {
        match self {
            Step::Slide { steps, mcs, .. } => steps.saturating_mul(*mcs),
            Step::Run { mcs, .. } => *mcs,
            Step::Measure { .. } | Step::Snapshot => 0,
        }
    }

    /// Rows the step writes: a measure step one, a stage measured every k MCS one per k.
    pub fn measurements(&self) -> u64 {
        match self {
            Step::Slide { measure_every, .. } | Step::Run { measure_every, .. } => {
                if *measure_every > 0 {
                    self.mcs() / measure_every
                } else {
                    0
                }
            }
            Step::Measure { .. } => 1,
            Step::Snapshot => 0,
        }
    }

    pub fn label(&self) -> Option<Label> {
        match self {
            Step::Slide { label, .. } | Step::Run { label, .. } => Some(*label),
            Step::Measure { label } => *label,
            Step::Snapshot => None,
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub enum Node {
    Step(Step),
    Repeat { times: u64, body: Vec<Node> },
}

/// A node's totals over its whole extent.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct Totals {
    steps: u64,
    mcs: u64,
    measurements: u64,
}

fn totals(nodes: &[Node]) -> Totals {
    nodes.iter().fold(Totals::default(), |t, n| {
        let add = match n {
            Node::Step(s) => Totals {
                steps: 1,
                mcs: s.mcs(),
                measurements: s.measurements(),
            },
            Node::Repeat { times, body } => {
                let b = totals(body);
                Totals {
                    steps: b.steps.saturating_mul(*times),
                    mcs: b.mcs.saturating_mul(*times),
                    measurements: b.measurements.saturating_mul(*times),
                }
            }
        };
        Totals {
            steps: t.steps.saturating_add(add.steps),
            mcs: t.mcs.saturating_add(add.mcs),
            measurements: t.measurements.saturating_add(add.measurements),
        }
    })
}

/// A node as the program keeps it: with the step count of one pass of its body.
#[derive(Debug, Clone, PartialEq)]
enum Placed {
    Step(Step),
    Repeat {
        times: u64,
        body_steps: u64,
        body: Vec<Placed>,
    },
}

fn place(nodes: Vec<Node>) -> Vec<Placed> {
    nodes
        .into_iter()
        .map(|n| match n {
            Node::Step(s) => Placed::Step(s),
            Node::Repeat { times, body } => Placed::Repeat {
                times,
                body_steps: totals(&body).steps,
                body: place(body),
            },
        })
        .collect()
}

fn steps_of(p: &Placed) -> u64 {
    match p {
        Placed::Step(_) => 1,
        Placed::Repeat {
            times, body_steps, ..
        } => times.saturating_mul(*body_steps),
    }
}

/// The whole protocol of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct Program {
    nodes: Vec<Placed>,
    totals: Totals,
}

impl Program {
    pub fn new(nodes: Vec<Node>) -> Self {
        let totals = totals(&nodes);
        Self {
            nodes: place(nodes),
            totals,
        }
    }

    /// Steps of the protocol read out in full (every repeat unrolled).
    pub fn len(&self) -> u64 {
        self.totals.steps
    }

    pub fn is_empty(&self) -> bool {
        self.totals.steps == 0
    }

    /// MCS of the whole protocol.
    pub fn mcs(&self) -> u64 {
        self.totals.mcs
    }

    /// Rows the protocol's steps write (besides the start row and `output.measure_every`'s).
    pub fn measurements(&self) -> u64 {
        self.totals.measurements
    }

    /// Step `index` of the protocol read out in full; `None` past its end.
    pub fn at(&self, index: u64) -> Option<&Step> {
        let mut nodes = &self.nodes;
        let mut i = index;
        'descend: loop {
            for node in nodes {
                let n = steps_of(node);
                if i < n {
                    match node {
                        Placed::Step(s) => return Some(s),
                        Placed::Repeat {
                            body_steps, body, ..
                        } => {
                            i %= body_steps;
                            nodes = body;
                            continue 'descend;
                        }
                    }
                }
                i -= n;
            }
            return None;
        }
    }

    /// Whole passes of the outermost repeat block holding step `index` made once that step is
    /// done (0 outside any).
    pub fn passes_after(&self, index: u64) -> u64 {
        let mut i = index;
        for node in &self.nodes {
            let n = steps_of(node);
            if i < n {
                return match node {
                    Placed::Step(_) => 0,
                    Placed::Repeat { body_steps, .. } => (i + 1) / body_steps,
                };
            }
            i -= n;
        }
        0
    }

    /// The label of the last step before `index` that runs MCS (`None`: none does among the
    /// 10 000 before it).
    pub fn label_before(&self, index: u64) -> Option<Label> {
        (index.saturating_sub(10_000)..index)
            .rev()
            .find_map(|j| match self.at(j)? {
                s @ (Step::Slide { .. } | Step::Run { .. }) => s.label(),
                _ => None,
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(mcs: u64) -> Node {
        Node::Step(Step::Run {
            mcs,
            temperature: 0.0,
            drive: Drive::Still,
            measure_every: 0,
            snapshot_every: 0,
            label: Label {
                phase: Phase::Hold,
                temperature: mcs as f64,
            },
        })
    }

    fn measure() -> Node {
        Node::Step(Step::Measure { label: None })
    }

    #[test]
    fn steps_are_read_out_through_nested_repeats() {
        // 1, (2, (3, m) × 2) × 3, 4
        let p = Program::new(vec![
            run(1),
            Node::Repeat {
                times: 3,
                body: vec![
                    run(2),
                    Node::Repeat {
                        times: 2,
                        body: vec![run(3), measure()],
                    },
                ],
            },
            run(4),
        ]);
        assert_eq!(p.len(), 1 + 3 * (1 + 2 * 2) + 1);
        assert_eq!(p.mcs(), 1 + 3 * (2 + 2 * 3) + 4);
        assert_eq!(p.measurements(), 6);
        let mcs: Vec<u64> = (0..p.len()).map(|i| p.at(i).unwrap().mcs()).collect();
        let pass = [2, 3, 0, 3, 0];
        let mut expected = vec![1];
        for _ in 0..3 {
            expected.extend(pass);
        }
        expected.push(4);
        assert_eq!(mcs, expected);
        assert!(p.at(p.len()).is_none());
        assert_eq!(p.passes_after(0), 0);
        assert_eq!(p.passes_after(1), 0);
        assert_eq!(p.passes_after(5), 1);
        assert_eq!(p.passes_after(6), 1);
        assert_eq!(p.passes_after(15), 3);
        assert_eq!(p.passes_after(16), 0);
        assert_eq!(p.label_before(3).unwrap().temperature, 3.0);
        assert_eq!(p.label_before(6).unwrap().temperature, 3.0);
        assert!(p.label_before(0).is_none());
    }

    #[test]
    fn drives_start_from_the_stage_strain() {
        assert_eq!(Drive::Still.strain(0.3, 7), 0.3);
        assert_eq!(Drive::Rate(0.01).strain(1.0, 50), 1.5);
        let sine = Drive::Sine {
            amplitude: 0.2,
            period: 8,
        };
        assert!((sine.strain(0.0, 2) - 0.2).abs() < 1e-15);
        assert!(sine.strain(0.0, 8).abs() < 1e-15);
        assert!((sine.strain(0.0, 6) + 0.2).abs() < 1e-15);
    }
}
