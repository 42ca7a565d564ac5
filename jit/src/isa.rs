//! Compiler options and the target ISA: which Cranelift settings the JIT uses, which CPU
//! features it needs, and the libcall symbols registered so that a missing feature never
//! turns into an unresolved symbol (`cranelift-jit` panics on those).

use std::sync::Arc;

use cranelift_codegen::isa::OwnedTargetIsa;
use cranelift_codegen::settings::{self, Configurable};
use cranelift_jit::JITBuilder;

use crate::error::JitError;
use crate::math::Precision;

/// Cranelift's optimisation level for kernels.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum OptLevel {
    /// No mid-end optimisation. Measured fastest *generated* code for this JIT's output
    /// (`opt_level=speed` GVN-merges vector constants and hoists splats, which raises
    /// register pressure; see `docs/cranelift.md` section 5) and ~30 % cheaper to compile.
    None,
    /// Cranelift's egraph optimiser; opt-in, to be benchmarked per shader.
    Speed,
}

/// Register allocator: the one choice that trades compile time against kernel speed
/// (`docs/jit.md`, "Compile time").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum RegAlloc {
    /// regalloc2's backtracking allocator: fewer spills; about 75 % of the compile time.
    Backtracking,
    /// The single-pass allocator: compiles about 1.7x faster (the register allocator itself
    /// 12x), but its kernels measured 1.4-2.8x slower (it spills every value live across a
    /// block boundary and saves all callee-saved registers). It pays off for a program that
    /// shades few 4x2 blocks in its life: the break-even measured on the tutorial programs
    /// lies between 13,000 blocks (toon1) and 120,000 (hello).
    SinglePass,
}

/// Which CPU features the generated code may use.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum CpuLevel {
    /// Everything the host has (`cranelift_native::builder()`): AVX, FMA, ... .
    Native,
    /// SSE4.2 at most, no AVX and no FMA, even if the host has them. For testing that the
    /// fallback paths (unfused multiply-add, legacy-SSE encodings) compute the same results.
    Sse42,
}

/// Options of a [`crate::Jit`]. All of them are part of the cache key.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct JitOptions {
    /// Cranelift optimisation level (default [`OptLevel::None`]).
    pub opt_level: OptLevel,
    /// Register allocator (default [`RegAlloc::Backtracking`]).
    pub regalloc: RegAlloc,
    /// Precision tier of the transcendental functions.
    pub precision: Precision,
    /// Run Cranelift's IR verifier on every function (about +25 % compile time). On by
    /// default in debug builds; tests turn it on explicitly.
    pub verify: bool,
    /// Keep the CLIF text of every function in [`crate::CompiledProgram::clif`].
    pub keep_clif: bool,
    /// CPU features the code may use.
    pub cpu: CpuLevel,
    /// Compiled programs kept in the cache; the oldest entry goes first. 0 disables caching.
    pub cache_capacity: usize,
}

impl JitOptions {
    /// The defaults with the single-pass register allocator: for running many programs that
    /// each shade few fragments, such as a conformance suite (a piglit draw of a 250x250
    /// window is about 7,800 blocks, below the break-even of [`RegAlloc::SinglePass`]).
    pub fn quick_compile() -> Self {
        JitOptions {
            regalloc: RegAlloc::SinglePass,
            ..JitOptions::default()
        }
    }
}

impl Default for JitOptions {
    fn default() -> Self {
        JitOptions {
            opt_level: OptLevel::None,
            regalloc: RegAlloc::Backtracking,
            precision: Precision::Precise,
            verify: cfg!(debug_assertions),
            keep_clif: false,
            cpu: CpuLevel::Native,
            cache_capacity: 4096,
        }
    }
}

/// The ISA and what the lowering may assume about it.
pub(crate) struct Target {
    pub isa: OwnedTargetIsa,
    /// `fma` lowers to one instruction (AVX + FMA); otherwise the JIT emits mul + add.
    pub native_fma: bool,
}

/// The variable that forces every JIT of the process to [`CpuLevel::Sse42`], whatever its
/// options say: `TESSERA_CPU=baseline` runs a whole test suite on the fallback code paths
/// (CI does, once), which must give the same pixels as the native ones.
pub const FORCE_BASELINE_VAR: &str = "TESSERA_CPU";

/// Whether [`FORCE_BASELINE_VAR`] is `baseline`, read once per process.
pub fn baseline_forced() -> bool {
    static FORCED: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *FORCED.get_or_init(|| std::env::var(FORCE_BASELINE_VAR).is_ok_and(|v| v == "baseline"))
}

/// Builds the Cranelift ISA for `opts`, or says which required feature is missing.
pub(crate) fn target(opts: &JitOptions) -> Result<Target, JitError> {
    // The mask code needs SSE4.1 (`blendvps`, `ptest`, `pminsd`, `roundps`); without it Cranelift
    // would reject `blendv` or call out for every rounding.
    if !std::arch::is_x86_feature_detected!("sse4.1") {
        return Err(JitError::MissingCpuFeatures("SSE4.1".into()));
    }
    let mut flags = settings::builder();
    flags.set(
        "opt_level",
        match opts.opt_level {
            OptLevel::None => "none",
            OptLevel::Speed => "speed",
        },
    )?;
    flags.set(
        "regalloc_algorithm",
        match opts.regalloc {
            RegAlloc::Backtracking => "backtracking",
            RegAlloc::SinglePass => "single_pass",
        },
    )?;
    flags.set(
        "enable_verifier",
        if opts.verify { "true" } else { "false" },
    )?;
    // Kernels are leaf-ish code called from Rust; nothing unwinds through them.
    flags.set("unwind_info", "false")?;
    let shared = settings::Flags::new(flags);
    let cpu = if baseline_forced() {
        CpuLevel::Sse42
    } else {
        opts.cpu
    };
    let mut builder = match cpu {
        CpuLevel::Native => {
            cranelift_native::builder().map_err(|e| JitError::MissingCpuFeatures(e.into()))?
        }
        CpuLevel::Sse42 => {
            let mut b = cranelift_native::builder_with_options(false)
                .map_err(|e| JitError::MissingCpuFeatures(e.into()))?;
            for (feature, setting) in [
                ("sse3", "has_sse3"),
                ("ssse3", "has_ssse3"),
                ("sse4.1", "has_sse41"),
                ("sse4.2", "has_sse42"),
                ("popcnt", "has_popcnt"),
            ] {
                if host_has(feature) {
                    b.enable(setting)?;
                }
            }
            b
        }
    };
    if cpu == CpuLevel::Native && !host_has("ssse3") {
        // `iabs` on i32x4 needs SSSE3; every SSE4.1 CPU has it, so this only guards odd VMs.
        builder.enable("has_ssse3")?;
    }
    let isa = builder.finish(shared)?;
    let native_fma = isa.has_native_fma();
    Ok(Target { isa, native_fma })
}

fn host_has(feature: &str) -> bool {
    match feature {
        "sse3" => std::arch::is_x86_feature_detected!("sse3"),
        "ssse3" => std::arch::is_x86_feature_detected!("ssse3"),
        "sse4.1" => std::arch::is_x86_feature_detected!("sse4.1"),
        "sse4.2" => std::arch::is_x86_feature_detected!("sse4.2"),
        "popcnt" => std::arch::is_x86_feature_detected!("popcnt"),
        _ => false,
    }
}

extern "C" fn floorf(x: f32) -> f32 {
    x.floor()
}
extern "C" fn ceilf(x: f32) -> f32 {
    x.ceil()
}
extern "C" fn truncf(x: f32) -> f32 {
    x.trunc()
}
extern "C" fn nearbyintf(x: f32) -> f32 {
    x.round_ties_even()
}
extern "C" fn fmaf(x: f32, y: f32, z: f32) -> f32 {
    x.mul_add(y, z)
}

/// A `JITBuilder` for `isa` with the libcalls Cranelift may emit when a feature is missing
/// and the JIT's own runtime entry points.
pub(crate) fn jit_builder(isa: &OwnedTargetIsa) -> JITBuilder {
    let mut jb = JITBuilder::with_isa(Arc::clone(isa), cranelift_module::default_libcall_names());
    jb.symbol("floorf", floorf as *const u8);
    jb.symbol("ceilf", ceilf as *const u8);
    jb.symbol("truncf", truncf as *const u8);
    jb.symbol("nearbyintf", nearbyintf as *const u8);
    jb.symbol("fmaf", fmaf as *const u8);
    jb.symbol(
        crate::sample::SAMPLE_SYMBOL,
        crate::sample::sample_entry_ptr(),
    );
    jb.symbol(
        crate::sample::SAMPLE_BLOCK_SYMBOL,
        crate::sample::sample_block_entry_ptr(),
    );
    jb
}
