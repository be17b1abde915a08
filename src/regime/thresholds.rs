//! The two thresholds every verdict of the study rests on, read by the regime map's criterion
//! ([`super::criterion::Criterion::full`]) and by `froth paper`'s report (`crate::paper`), so
//! that the defaults are chosen by the same rules the report then applies to them.

/// |difference| / combined standard error above which two means differ.
pub const Z_DIFFERENT: f64 = 2.0;
/// A cavity "rounds" when ln e falls by more than this after the transient.
pub const ROUNDS_LOG_DROP: f64 = 0.2;
