//! Inline vector math: the GLSL built-ins that are not single instructions, emitted as CLIF
//! on one `f32x4` half (a V8 value calls them twice; a scalar is splatted, computed, and lane 0
//! taken, so uniform and varying values get bit-identical results). No libm call is ever
//! made: per-lane libm calls cost 16-21 ns per 8 lanes against 3-5 ns inline
//! (`docs/cranelift.md` section 3).
//!
//! Every function is range reduction plus a polynomial whose coefficients come from the Remez
//! fit in `fit.rs` (weighted minimax in f64, rounded to f32; re-run with
//! `cargo test --release -p tessera-jit math::fit -- --nocapture`). Measured errors per function
//! are in `docs/accuracy.md`.
//!
//! | function | reduction | polynomial |
//! |---|---|---|
//! | exp2 | `x = n + f`, `n = nearest(x)`, 2^n split in two exponent-field scalings so 2^-150..2^128 need no special case | degree 6 in f on [-1/2, 1/2] |
//! | exp | Cody-Waite: `r = x - n ln2` with a 2-part ln2 | degree 6 in r on [-ln2/2, ln2/2] |
//! | log2, log | `x = 2^e m`, `m` in [sqrt(1/2), sqrt 2), `t = (m-1)/(m+1)` | `t P(t^2)`, degree 4 |
//! | pow | `exp2(y * log2 x)` (the GLSL definition) | |
//! | sin, cos, tan | `k = nearest(x 2/pi)`, 3-part Cody-Waite pi/2 | sin: `r + r^3 P(r^2)` deg 3; cos: `1 - r^2/2 + r^4 P(r^2)` deg 3 |
//! | atan, atan2 | `|x| > tan(3pi/8)`: `-1/x`; `> tan(pi/8)`: `(x-1)/(x+1)` | `z + z^3 P(z^2)`, degree 4 |
//! | asin, acos | `|x| > 1/2`: `asin x = pi/2 - 2 asin(sqrt((1-|x|)/2))` | `s + s^3 P(s^2)`, degree 5 |
//! | sqrt | `sqrtps` (correctly rounded) | |
//! | inversesqrt | `1 / sqrtps` (two roundings, < 1 ulp) | |
//!
//! The [`Precision::Fast`] tier keeps the reductions with lower degrees (the `coeffs::fast`
//! tables, fitted the same way), takes `exp`/`ln` through `exp2`/`log2`, drops the third part
//! of pi/2 and the special-value fix-ups, and computes `inversesqrt` by Newton's method.

#[cfg(test)]
mod fit;

use cranelift_codegen::ir::condcodes::FloatCC;
use cranelift_codegen::ir::{types, InstBuilder, MemFlagsData, Value};
use cranelift_frontend::FunctionBuilder;

/// Precision tier of the generated code; part of the cache key. The measured error of every
/// built-in per tier is in `docs/accuracy.md`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Precision {
    /// Errors within the GLSL precision requirements, special values as C's libm; every
    /// `a * b + c` rounds twice as written (the reference interpreter's f32 results, bit for
    /// bit).
    #[default]
    Precise,
    /// For previews and benchmarks: lower-degree polynomials (errors of 1e-6 to 1e-4
    /// relative), `exp`/`log` through `exp2`/`log2`, a two-part pi/2 in the trigonometric
    /// reduction, `inversesqrt` (and so `normalize`) as a bit-trick seed with two Newton
    /// steps (5e-6 relative), `a * b + c` contracted into one `fma`, and no special-value
    /// fix-ups in `exp2`/`log2` (NaN and infinity inputs give unspecified finite or infinite
    /// results; `log2(0)` is -127). With the per-draw approximations of
    /// [`crate::Knobs::of`]`(Fast)` the tier promises at most 2/255 error on 99.9 % of pixels
    /// against the f64 reference render.
    Fast,
    /// For drafts: the `Fast` tier's math and every approximation of
    /// [`crate::Knobs::of`]`(Draft)`, with a PSNR of at least 40 dB against the f64 reference
    /// render as its promise. Compiles as `Fast` does.
    Draft,
}

impl Precision {
    /// The tier's name as the CLI and scene files spell it.
    pub fn name(self) -> &'static str {
        match self {
            Precision::Precise => "precise",
            Precision::Fast => "fast",
            Precision::Draft => "draft",
        }
    }

    /// The tier of the generated code: `Draft` compiles as `Fast`, so both share one cache
    /// entry.
    pub fn math(self) -> Precision {
        match self {
            Precision::Precise => Precision::Precise,
            Precision::Fast | Precision::Draft => Precision::Fast,
        }
    }

    /// Every tier, most accurate first.
    pub const ALL: [Precision; 3] = [Precision::Precise, Precision::Fast, Precision::Draft];
}

impl std::fmt::Display for Precision {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Precision {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Precision::ALL
            .into_iter()
            .find(|p| p.name() == s)
            .ok_or_else(|| {
                format!("unknown precision tier `{s}` (expected `precise`, `fast` or `draft`)")
            })
    }
}

/// What the math emitter may use.
#[derive(Clone, Copy, Debug)]
pub(crate) struct MathCtx {
    /// The tier.
    pub precision: Precision,
    /// `fma` is one instruction; otherwise multiply and add separately.
    pub fma: bool,
}

/// f32 coefficients, lowest degree first (output of `fit.rs`, see its doc). Some land next to
/// familiar constants (the linear term of 2^f is ln 2): they are the fit's values, not those.
#[allow(clippy::approx_constant)]
pub(crate) mod coeffs {
    /// 2^f on [-1/2, 1/2].
    pub const EXP2: [f32; 7] = [
        1.0,
        0.6931472,
        0.24022646,
        0.055503286,
        0.009618489,
        0.0013399931,
        0.00015345812,
    ];
    /// e^r on [-ln2/2, ln2/2].
    pub const EXP: [f32; 7] = [
        1.0,
        1.0,
        0.4999999,
        0.1666642,
        0.041668225,
        0.008374816,
        0.0013836846,
    ];
    /// log2 m = t P(t^2).
    pub const LOG2: [f32; 5] = [2.88539, 0.96179664, 0.57709056, 0.41135752, 0.3454898];
    /// ln m = t P(t^2).
    pub const LN: [f32; 5] = [2.0, 0.6666666, 0.40000868, 0.2851313, 0.23947527];
    /// sin r = r + r^3 P(r^2).
    pub const SIN: [f32; 4] = [-0.16666667, 0.008333329, -0.00019839313, 2.7181216e-6];
    /// cos r = 1 - r^2/2 + r^4 P(r^2).
    pub const COS: [f32; 4] = [0.041666668, -0.0013888883, 2.479946e-5, -2.7205755e-7];
    /// atan z = z + z^3 P(z^2).
    pub const ATAN: [f32; 5] = [
        -0.33333316,
        0.19998471,
        -0.14243533,
        0.10593814,
        -0.060782216,
    ];
    /// asin s = s + s^3 P(s^2).
    pub const ASIN: [f32; 6] = [
        0.1666666,
        0.07500504,
        0.044516955,
        0.031807724,
        0.014438586,
        0.03751648,
    ];
    /// The tables in the order of `fit::problems`.
    #[cfg(test)]
    pub const TABLES: [&[f32]; 8] = [&EXP2, &EXP, &LOG2, &LN, &SIN, &COS, &ATAN, &ASIN];

    /// The fast tier's lower-degree fits of the same functions on the same intervals (`exp`
    /// and `ln` go through `exp2` and `log2` there).
    pub mod fast {
        /// 2^f, degree 3 (7.5e-5 relative).
        pub const EXP2: [f32; 4] = [0.99992806, 0.69326097, 0.24261113, 0.05517167];
        /// log2 m = t P(t^2), degree 1 (2.2e-5 relative).
        pub const LOG2: [f32; 2] = [2.885326, 0.97912806];
        /// sin r = r + r^3 P(r^2), degree 1 (1.9e-6 relative).
        pub const SIN: [f32; 2] = [-0.1666339, 0.008163282];
        /// cos r = 1 - r^2/2 + r^4 P(r^2), degree 1 (8.2e-8 relative).
        pub const COS: [f32; 2] = [0.041661073, -0.0013648714];
        /// atan z = z + z^3 P(z^2), degree 2 (6.5e-7 relative).
        pub const ATAN: [f32; 3] = [-0.33325508, 0.19714144, -0.11225163];
        /// asin s = s + s^3 P(s^2), degree 2 (1.7e-6 relative).
        pub const ASIN: [f32; 3] = [0.16680126, 0.071899794, 0.064_107_31];
        /// The tables in the order of `fit::fast_problems`.
        #[cfg(test)]
        pub const TABLES: [&[f32]; 6] = [&EXP2, &LOG2, &SIN, &COS, &ATAN, &ASIN];
    }
}

// The largest reduced argument the trigonometric polynomials see: pi/4 plus the slack of
// `k = nearest(f32(x 2/pi))`, up to half an ulp of `x 2/pi` times pi/2, which is at most
// pi/4 while |x 2/pi| < 2^24 (the clamp only bites beyond that).
const TRIG_R_MAX: f32 = std::f32::consts::FRAC_PI_2 + 1e-4;

// pi/2 in three parts; the first two have short mantissas so `k * part` is exact for
// |k| < 2^15 even without FMA (Cody and Waite; the split is the one Cephes uses).
const PIO2_A: f32 = 1.5703125;
const PIO2_B: f32 = f32::from_bits(0x39fd_a000); // 4.8375129699707031e-4
const PIO2_C: f32 = f32::from_bits(0x33a2_2169); // 7.5497899548918821e-8
                                                 // ln 2 in two parts, the first exact in 9 bits.
const LN2_A: f32 = f32::from_bits(0x3f31_8000); // 0.693359375
const LN2_B: f32 = f32::from_bits(0xb95e_8083); // -2.1219444e-4

/// Emits math on `f32x4` values.
pub(crate) struct Emit<'a, 'b> {
    pub b: &'a mut FunctionBuilder<'b>,
    pub ctx: MathCtx,
}

impl Emit<'_, '_> {
    fn c(&mut self, x: f32) -> Value {
        self.ci(x.to_bits() as i32, types::F32X4)
    }

    fn ci(&mut self, bits: i32, ty: types::Type) -> Value {
        let bytes: Vec<u8> = (0..4).flat_map(|_| bits.to_le_bytes()).collect();
        let k = self.b.func.dfg.constants.insert(bytes.into());
        self.b.ins().vconst(ty, k)
    }

    fn fma(&mut self, a: Value, b: Value, c: Value) -> Value {
        if self.ctx.fma {
            self.b.ins().fma(a, b, c)
        } else {
            let p = self.b.ins().fmul(a, b);
            self.b.ins().fadd(p, c)
        }
    }

    fn fast(&self) -> bool {
        self.ctx.precision == Precision::Fast
    }

    /// `P(u)` by Horner's rule, with the coefficient table of the precision tier.
    fn poly(&mut self, u: Value, precise: &[f32], fast: &[f32]) -> Value {
        let c = if self.fast() { fast } else { precise };
        let mut acc = self.c(c[c.len() - 1]);
        for &ci in c[..c.len() - 1].iter().rev() {
            let k = self.c(ci);
            acc = self.fma(acc, u, k);
        }
        acc
    }

    fn bits(&mut self, x: Value) -> Value {
        self.b.ins().bitcast(types::I32X4, MemFlagsData::new(), x)
    }

    fn float(&mut self, x: Value) -> Value {
        self.b.ins().bitcast(types::F32X4, MemFlagsData::new(), x)
    }

    fn blend(&mut self, m: Value, t: Value, f: Value) -> Value {
        let (ti, fi) = (self.bits(t), self.bits(f));
        let r = self.b.ins().blendv(m, ti, fi);
        self.float(r)
    }

    /// `max(x, lo)`, `min(x, hi)` as single `maxps`/`minps` (NaN gives the bound).
    fn clamp(&mut self, x: Value, lo: f32, hi: f32) -> Value {
        let lo = self.c(lo);
        let hi = self.c(hi);
        let x = pmax(self.b, x, lo);
        pmin(self.b, x, hi)
    }

    /// `x` limited to `[lo, hi]`, NaN staying NaN (two compares and blends).
    fn clamp_keep_nan(&mut self, x: Value, lo: f32, hi: f32) -> Value {
        let (lo, hi) = (self.c(lo), self.c(hi));
        let above = self.b.ins().fcmp(FloatCC::GreaterThan, x, hi);
        let x = self.blend(above, hi, x);
        let below = self.b.ins().fcmp(FloatCC::LessThan, x, lo);
        self.blend(below, lo, x)
    }

    /// `x ^ sign` where `sign` holds sign bits.
    fn xor_sign(&mut self, x: Value, sign: Value) -> Value {
        let xb = self.bits(x);
        let r = self.b.ins().bxor(xb, sign);
        self.float(r)
    }

    fn sign_bits(&mut self, x: Value) -> Value {
        let xb = self.bits(x);
        let m = self.ci(i32::MIN, types::I32X4);
        self.b.ins().band(xb, m)
    }

    /// 2^n for an integral-valued `n` in [-150, 128], as a pair of exact scale factors.
    fn pow2_split(&mut self, n: Value) -> (Value, Value) {
        let e = self.b.ins().x86_cvtt2dq(types::I32X4, n);
        let e1 = self.b.ins().sshr_imm_u(e, 1);
        let e2 = self.b.ins().isub(e, e1);
        let bias = self.ci(127, types::I32X4);
        let scale = |me: &mut Self, e: Value| {
            let biased = me.b.ins().iadd(e, bias);
            let sh = me.b.ins().ishl_imm_u(biased, 23);
            me.float(sh)
        };
        (scale(self, e1), scale(self, e2))
    }

    fn keep_nan(&mut self, x: Value, r: Value) -> Value {
        let nan = self.b.ins().fcmp(FloatCC::Unordered, x, x);
        self.blend(nan, x, r)
    }

    /// 2^x.
    pub fn exp2(&mut self, x: Value) -> Value {
        let xc = self.clamp(x, -151.0, 128.5);
        let n = self.b.ins().nearest(xc);
        let f = self.b.ins().fsub(xc, n);
        let p = self.poly(f, &coeffs::EXP2, &coeffs::fast::EXP2);
        let (s1, s2) = self.pow2_split(n);
        let r = self.b.ins().fmul(p, s1);
        let r = self.b.ins().fmul(r, s2);
        if self.fast() {
            return r;
        }
        self.keep_nan(x, r)
    }

    /// e^x.
    pub fn exp(&mut self, x: Value) -> Value {
        if self.fast() {
            let l2e = self.c(std::f32::consts::LOG2_E);
            let t = self.b.ins().fmul(x, l2e);
            return self.exp2(t);
        }
        let xc = self.clamp(x, -104.0, 89.0);
        let l2e = self.c(std::f32::consts::LOG2_E);
        let t = self.b.ins().fmul(xc, l2e);
        let n = self.b.ins().nearest(t);
        let nn = self.b.ins().fneg(n);
        let a = self.c(LN2_A);
        let r = self.fma(nn, a, xc);
        let bb = self.c(LN2_B);
        let r = self.fma(nn, bb, r);
        let p = self.poly(r, &coeffs::EXP, &coeffs::EXP);
        let (s1, s2) = self.pow2_split(n);
        let y = self.b.ins().fmul(p, s1);
        let y = self.b.ins().fmul(y, s2);
        self.keep_nan(x, y)
    }

    /// Splits x > 0 into (e as float, t = (m-1)/(m+1)) with m in [sqrt(1/2), sqrt 2).
    fn log_reduce(&mut self, x: Value) -> (Value, Value) {
        let xb = self.bits(x);
        let e = self.b.ins().ushr_imm_u(xb, 23);
        let bias = self.ci(127, types::I32X4);
        let e = self.b.ins().isub(e, bias);
        let mant = self.ci(0x007f_ffff, types::I32X4);
        let one = self.ci(0x3f80_0000, types::I32X4);
        let mb = self.b.ins().band(xb, mant);
        let mb = self.b.ins().bor(mb, one);
        let m = self.float(mb);
        let sqrt2 = self.c(std::f32::consts::SQRT_2);
        let big = self.b.ins().fcmp(FloatCC::GreaterThan, m, sqrt2);
        let half = self.c(0.5);
        let mh = self.b.ins().fmul(m, half);
        let m = self.blend(big, mh, m);
        let e = self.b.ins().isub(e, big);
        let ef = self.b.ins().fcvt_from_sint(types::F32X4, e);
        let onef = self.c(1.0);
        let num = self.b.ins().fsub(m, onef);
        let den = self.b.ins().fadd(m, onef);
        let t = self.b.ins().fdiv(num, den);
        (ef, t)
    }

    /// The special values of a logarithm: -inf at 0, NaN below 0 and for NaN, +inf at +inf.
    fn log_specials(&mut self, x: Value, r: Value) -> Value {
        let zero = self.c(0.0);
        let inf = self.c(f32::INFINITY);
        let is_zero = self.b.ins().fcmp(FloatCC::Equal, x, zero);
        let ninf = self.c(f32::NEG_INFINITY);
        let r = self.blend(is_zero, ninf, r);
        let is_inf = self.b.ins().fcmp(FloatCC::Equal, x, inf);
        let r = self.blend(is_inf, inf, r);
        let bad = self.b.ins().fcmp(FloatCC::UnorderedOrLessThan, x, zero);
        let nan = self.c(f32::NAN);
        self.blend(bad, nan, r)
    }

    /// log2 x.
    pub fn log2(&mut self, x: Value) -> Value {
        let (e, t) = self.log_reduce(x);
        let u = self.b.ins().fmul(t, t);
        let p = self.poly(u, &coeffs::LOG2, &coeffs::fast::LOG2);
        let r = self.fma(t, p, e);
        if self.fast() {
            return r;
        }
        self.log_specials(x, r)
    }

    /// ln x.
    pub fn ln(&mut self, x: Value) -> Value {
        if self.fast() {
            let l = self.log2(x);
            let ln2 = self.c(std::f32::consts::LN_2);
            return self.b.ins().fmul(l, ln2);
        }
        let (e, t) = self.log_reduce(x);
        let u = self.b.ins().fmul(t, t);
        let p = self.poly(u, &coeffs::LN, &coeffs::LN);
        let tp = self.b.ins().fmul(t, p);
        let b = self.c(LN2_B);
        let r = self.fma(e, b, tp);
        let a = self.c(LN2_A);
        let r = self.fma(e, a, r);
        self.log_specials(x, r)
    }

    /// x^y = exp2(y log2 x), with C's exact cases `pow(x, 0) = pow(1, y) = 1` (even for NaN),
    /// which the reference interpreter also gives.
    pub fn pow(&mut self, x: Value, y: Value) -> Value {
        let l = self.log2(x);
        let p = self.b.ins().fmul(y, l);
        let r = self.exp2(p);
        let one = self.c(1.0);
        let zero = self.c(0.0);
        let y0 = self.b.ins().fcmp(FloatCC::Equal, y, zero);
        let x1 = self.b.ins().fcmp(FloatCC::Equal, x, one);
        let exact = self.b.ins().bor(y0, x1);
        self.blend(exact, one, r)
    }

    /// Reduces by pi/2: (quadrant as i32, sin r, cos r).
    fn trig_reduce(&mut self, x: Value) -> (Value, Value, Value) {
        let tpi = self.c(std::f32::consts::FRAC_2_PI);
        let t = self.b.ins().fmul(x, tpi);
        let k = self.b.ins().nearest(t);
        let nk = self.b.ins().fneg(k);
        let (a, b, c) = (self.c(PIO2_A), self.c(PIO2_B), self.c(PIO2_C));
        let r = self.fma(nk, a, x);
        let r = self.fma(nk, b, r);
        // The fast tier's reduction stops at two parts: an absolute error of |k| 7.5e-8.
        let r = if self.fast() { r } else { self.fma(nk, c, r) };
        // Beyond |x 2/pi| = 2^24 the f32 `k` is no longer the nearest integer and `r` can be
        // far outside [-pi/4, pi/4], where the polynomials explode (sin(1e10) came out as
        // 2e20). Bounding `r` keeps every result in [-1, 1] (accuracy is gone there anyway:
        // the reduction is not Payne-Hanek); NaN (from infinite or NaN x) passes through.
        let r = self.clamp_keep_nan(r, -TRIG_R_MAX, TRIG_R_MAX);
        let q = self.b.ins().x86_cvtt2dq(types::I32X4, k);
        let u = self.b.ins().fmul(r, r);
        let ps = self.poly(u, &coeffs::SIN, &coeffs::fast::SIN);
        let ru = self.b.ins().fmul(r, u);
        let s = self.fma(ru, ps, r);
        let pc = self.poly(u, &coeffs::COS, &coeffs::fast::COS);
        let mhalf = self.c(-0.5);
        let one = self.c(1.0);
        let c0 = self.fma(u, mhalf, one);
        let uu = self.b.ins().fmul(u, u);
        let c = self.fma(uu, pc, c0);
        (q, s, c)
    }

    fn sin_cos(&mut self, x: Value, shift: i32) -> Value {
        let (q, s, c) = self.trig_reduce(x);
        let q = if shift != 0 {
            let k = self.ci(shift, types::I32X4);
            self.b.ins().iadd(q, k)
        } else {
            q
        };
        let one = self.ci(1, types::I32X4);
        let odd = self.b.ins().band(q, one);
        let zero = self.ci(0, types::I32X4);
        let swap = self
            .b
            .ins()
            .icmp(cranelift_codegen::ir::condcodes::IntCC::NotEqual, odd, zero);
        let r = self.blend(swap, c, s);
        let two = self.ci(2, types::I32X4);
        let neg = self.b.ins().band(q, two);
        let sign = self.b.ins().ishl_imm_u(neg, 30);
        let r = self.xor_sign(r, sign);
        // Past |x| = 2^24 pi/2 the reduced argument reaches pi/2, where the polynomials
        // overshoot 1 slightly (by 2e-6, or 3e-3 in the fast tier).
        self.clamp_keep_nan(r, -1.0, 1.0)
    }

    /// sin x.
    pub fn sin(&mut self, x: Value) -> Value {
        self.sin_cos(x, 0)
    }

    /// cos x = sin(x + pi/2), one quadrant on.
    pub fn cos(&mut self, x: Value) -> Value {
        self.sin_cos(x, 1)
    }

    /// tan x = sin r / cos r, or -cos r / sin r in odd quadrants.
    pub fn tan(&mut self, x: Value) -> Value {
        let (q, s, c) = self.trig_reduce(x);
        let one = self.ci(1, types::I32X4);
        let odd = self.b.ins().band(q, one);
        let zero = self.ci(0, types::I32X4);
        let swap = self
            .b
            .ins()
            .icmp(cranelift_codegen::ir::condcodes::IntCC::NotEqual, odd, zero);
        let num = self.blend(swap, c, s);
        let den = self.blend(swap, s, c);
        let t = self.b.ins().fdiv(num, den);
        let sign = self.b.ins().ishl_imm_u(odd, 31);
        self.xor_sign(t, sign)
    }

    /// atan of `a >= 0` (finite or +inf), with `big` reduction when `allow_big`.
    fn atan_pos(&mut self, a: Value, allow_big: bool) -> Value {
        let t38 = self.c(2.414_213_6);
        let t8 = self.c(0.414_213_57);
        let one = self.c(1.0);
        let mid = self.b.ins().fcmp(FloatCC::GreaterThan, a, t8);
        let am1 = self.b.ins().fsub(a, one);
        let ap1 = self.b.ins().fadd(a, one);
        let mut num = self.blend(mid, am1, a);
        let mut den = self.blend(mid, ap1, one);
        let zero = self.c(0.0);
        let pi4 = self.c(std::f32::consts::FRAC_PI_4);
        let mut y0 = self.blend(mid, pi4, zero);
        if allow_big {
            let big = self.b.ins().fcmp(FloatCC::GreaterThan, a, t38);
            let mone = self.c(-1.0);
            num = self.blend(big, mone, num);
            den = self.blend(big, a, den);
            let pi2 = self.c(std::f32::consts::FRAC_PI_2);
            y0 = self.blend(big, pi2, y0);
        }
        let z = self.b.ins().fdiv(num, den);
        let u = self.b.ins().fmul(z, z);
        let p = self.poly(u, &coeffs::ATAN, &coeffs::fast::ATAN);
        let zu = self.b.ins().fmul(z, u);
        let r = self.fma(zu, p, z);
        self.b.ins().fadd(y0, r)
    }

    /// atan x.
    pub fn atan(&mut self, x: Value) -> Value {
        let a = self.b.ins().fabs(x);
        let sign = self.sign_bits(x);
        let r = self.atan_pos(a, true);
        self.xor_sign(r, sign)
    }

    /// atan(y, x) with the quadrant from the signs (undefined, here NaN, at x = y = 0).
    pub fn atan2(&mut self, y: Value, x: Value) -> Value {
        let ax = self.b.ins().fabs(x);
        let ay = self.b.ins().fabs(y);
        let mn = pmin(self.b, ax, ay);
        let mx = pmax(self.b, ax, ay);
        let a = self.b.ins().fdiv(mn, mx);
        let r = self.atan_pos(a, false);
        let pi2 = self.c(std::f32::consts::FRAC_PI_2);
        let steep = self.b.ins().fcmp(FloatCC::GreaterThan, ay, ax);
        let r2 = self.b.ins().fsub(pi2, r);
        let r = self.blend(steep, r2, r);
        let zero = self.c(0.0);
        let left = self.b.ins().fcmp(FloatCC::LessThan, x, zero);
        let pi = self.c(std::f32::consts::PI);
        let r3 = self.b.ins().fsub(pi, r);
        let r = self.blend(left, r3, r);
        let sign = self.sign_bits(y);
        self.xor_sign(r, sign)
    }

    /// asin of |x| pieces: (is |x| > 1/2, asin(s) where s = |x| or sqrt((1-|x|)/2)).
    fn asin_core(&mut self, a: Value) -> (Value, Value) {
        let half = self.c(0.5);
        let one = self.c(1.0);
        let big = self.b.ins().fcmp(FloatCC::GreaterThan, a, half);
        let om = self.b.ins().fsub(one, a);
        let zb = self.b.ins().fmul(om, half);
        let zs = self.b.ins().fmul(a, a);
        let z = self.blend(big, zb, zs);
        let sq = self.b.ins().sqrt(z);
        let s = self.blend(big, sq, a);
        let p = self.poly(z, &coeffs::ASIN, &coeffs::fast::ASIN);
        let sz = self.b.ins().fmul(s, z);
        (big, self.fma(sz, p, s))
    }

    /// asin x.
    pub fn asin(&mut self, x: Value) -> Value {
        let a = self.b.ins().fabs(x);
        let sign = self.sign_bits(x);
        let (big, r) = self.asin_core(a);
        let pi2 = self.c(std::f32::consts::FRAC_PI_2);
        let two = self.c(-2.0);
        let rb = self.fma(r, two, pi2);
        let r = self.blend(big, rb, r);
        self.xor_sign(r, sign)
    }

    /// acos x.
    pub fn acos(&mut self, x: Value) -> Value {
        let a = self.b.ins().fabs(x);
        let sign = self.sign_bits(x);
        let (big, r) = self.asin_core(a);
        // |x| <= 1/2: pi/2 - asin x.
        let pi2 = self.c(std::f32::consts::FRAC_PI_2);
        let rs = self.xor_sign(r, sign);
        let small = self.b.ins().fsub(pi2, rs);
        // |x| > 1/2: 2 asin(s), or pi - 2 asin(s) for negative x.
        let two = self.c(2.0);
        let r2 = self.b.ins().fmul(r, two);
        let pi = self.c(std::f32::consts::PI);
        let rneg = self.b.ins().fsub(pi, r2);
        let zero = self.c(0.0);
        let neg = self.b.ins().fcmp(FloatCC::LessThan, x, zero);
        let bigr = self.blend(neg, rneg, r2);
        self.blend(big, bigr, small)
    }

    /// 1 / sqrt x; in the fast tier the bit-trick seed `0x5f375a86 - (bits >> 1)` (Lomont's
    /// constant, 3.4e-2 relative) refined by two Newton steps `y (3/2 - x/2 y^2)` to 4.7e-6,
    /// in 13 cheap instructions against the 26-cycle latency of `sqrtps` + `divps`, with
    /// inversesqrt(0) = inf and inversesqrt(inf) = 0 as in the precise tier.
    pub fn inversesqrt(&mut self, x: Value) -> Value {
        if self.fast() {
            let xb = self.bits(x);
            let half_bits = self.b.ins().ushr_imm_u(xb, 1);
            let magic = self.ci(0x5f37_5a86, types::I32X4);
            let yb = self.b.ins().isub(magic, half_bits);
            let mut y = self.float(yb);
            let mhalf = self.c(-0.5);
            let xh = self.b.ins().fmul(x, mhalf);
            let three_halves = self.c(1.5);
            for _ in 0..2 {
                // (x y) y, not x (y y): y^2 is below the normal range (and flushed to zero)
                // for x above 1e38.
                let xy = self.b.ins().fmul(xh, y);
                let t = self.fma(xy, y, three_halves);
                y = self.b.ins().fmul(y, t);
            }
            // The precise tier's values at the ends, so that normalize(0) is NaN in both.
            let (zero, inf) = (self.c(0.0), self.c(f32::INFINITY));
            let at_zero = self.b.ins().fcmp(FloatCC::Equal, x, zero);
            let y = self.blend(at_zero, inf, y);
            let at_inf = self.b.ins().fcmp(FloatCC::Equal, x, inf);
            return self.blend(at_inf, zero, y);
        }
        let s = self.b.ins().sqrt(x);
        let one = self.c(1.0);
        self.b.ins().fdiv(one, s)
    }
}

/// GLSL `min(x, y)` = `x < y ? x : y`, written so that x64 selects one `minps`.
pub(crate) fn pmin(b: &mut FunctionBuilder, x: Value, y: Value) -> Value {
    let m = b.ins().fcmp(FloatCC::LessThan, x, y);
    let mf = b.ins().bitcast(types::F32X4, MemFlagsData::new(), m);
    b.ins().bitselect(mf, x, y)
}

/// GLSL `max(x, y)` = `y < x ? x : y`, written so that x64 selects one `maxps`.
pub(crate) fn pmax(b: &mut FunctionBuilder, x: Value, y: Value) -> Value {
    let m = b.ins().fcmp(FloatCC::LessThan, y, x);
    let mf = b.ins().bitcast(types::F32X4, MemFlagsData::new(), m);
    b.ins().bitselect(mf, x, y)
}
