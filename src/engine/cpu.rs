//! The samplers' inner loops compiled for newer x86-64 instruction-set levels, one chosen at
//! run time by what the processor has (a build for the baseline level still runs anywhere).
//! Every variant is the same source, with integer or correctly rounded arithmetic only (Rust
//! never fuses or reorders floating-point operations), so all give the same trajectory bit
//! for bit; `FROTH_BASELINE_CPU=1` forces the baseline loops, for checking exactly that.

use std::sync::OnceLock;

/// An x86-64 micro-architecture level the loops are compiled for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Level {
    Baseline,
    /// x86-64-v3: AVX2, BMI1/2, LZCNT, POPCNT, FMA.
    V3,
    /// x86-64-v4: v3 and AVX-512 F/BW/CD/DQ/VL.
    V4,
}

impl Level {
    /// The level's usual name.
    pub fn name(self) -> &'static str {
        match self {
            Level::Baseline => "baseline",
            Level::V3 => "x86-64-v3",
            Level::V4 => "x86-64-v4",
        }
    }
}

/// The best level this processor runs, detected once.
pub fn level() -> Level {
    static LEVEL: OnceLock<Level> = OnceLock::new();
    *LEVEL.get_or_init(|| {
        if std::env::var_os("FROTH_BASELINE_CPU").is_some() {
            return Level::Baseline;
        }
        detect()
    })
}

#[cfg(target_arch = "x86_64")]
fn detect() -> Level {
    use std::arch::is_x86_feature_detected as has;
    let v3 = has!("avx2")
        && has!("bmi1")
        && has!("bmi2")
        && has!("lzcnt")
        && has!("popcnt")
        && has!("fma");
    let v4 = v3
        && has!("avx512f")
        && has!("avx512bw")
        && has!("avx512cd")
        && has!("avx512dq")
        && has!("avx512vl");
    if v4 {
        Level::V4
    } else if v3 {
        Level::V3
    } else {
        Level::Baseline
    }
}

#[cfg(not(target_arch = "x86_64"))]
fn detect() -> Level {
    Level::Baseline
}

/// Defines the method `$name(&mut self, attempts: u64)` of `Simulation` that runs the
/// `#[inline(always)]` method `$body::<F>(attempts, integer)` compiled for the processor's
/// level and for the simulation's ΔH form `F` (see [`form`](super::dynamics::form)), with the
/// energy's integer form when it has one: one function per pair, so each holds a single loop.
macro_rules! by_cpu_level {
    ($(#[$doc:meta])* $vis:vis fn $name:ident => $body:ident) => {
        $(#[$doc])*
        $vis fn $name(&mut self, attempts: u64) {
            use $crate::hamiltonian::IntegerEnergy;
            let integer = IntegerEnergy::new(&self.hamiltonian, &self.cells);
            let form = $crate::engine::dynamics::form::of(
                &integer,
                &self.hamiltonian,
                self.any_frozen(),
            );
            #[cfg(target_arch = "x86_64")]
            {
                #[target_feature(
                    enable = "avx2,bmi1,bmi2,lzcnt,popcnt,fma,avx512f,avx512bw,avx512cd,avx512dq,avx512vl"
                )]
                unsafe fn v4<const F: u8>(
                    sim: &mut Simulation,
                    attempts: u64,
                    integer: Option<IntegerEnergy>,
                ) {
                    sim.$body::<F>(attempts, integer)
                }
                #[target_feature(enable = "avx2,bmi1,bmi2,lzcnt,popcnt,fma")]
                unsafe fn v3<const F: u8>(
                    sim: &mut Simulation,
                    attempts: u64,
                    integer: Option<IntegerEnergy>,
                ) {
                    sim.$body::<F>(attempts, integer)
                }
                match $crate::engine::cpu::level() {
                    // SAFETY: `level` found every feature the variant is compiled for.
                    $crate::engine::cpu::Level::V4 => {
                        return unsafe { $crate::engine::dynamics::by_form!(wide form, v4(self, attempts, integer)) };
                    }
                    // SAFETY: as above.
                    $crate::engine::cpu::Level::V3 => {
                        return unsafe { $crate::engine::dynamics::by_form!(wide form, v3(self, attempts, integer)) };
                    }
                    $crate::engine::cpu::Level::Baseline => {}
                }
            }
            fn baseline<const F: u8>(
                sim: &mut Simulation,
                attempts: u64,
                integer: Option<IntegerEnergy>,
            ) {
                sim.$body::<F>(attempts, integer)
            }
            $crate::engine::dynamics::by_form!(form, baseline(self, attempts, integer))
        }
    };
}
pub(super) use by_cpu_level;
