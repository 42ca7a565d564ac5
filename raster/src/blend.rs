//! Blending (GL 2.1 section 4.1.8 with the GL 2.0 separate functions and equations).
//!
//! Colours are in [0, 1] for RGBA8 buffers (source clamped, destination divided by 255) and
//! unclamped for float buffers; the caller prepares both and converts the result.

use crate::pipeline_state::{BlendEquation, BlendFactor, BlendState};

/// The factor `f` for RGB and for alpha, given source `s`, destination `d`, constant `c`.
#[inline]
fn factor(f: BlendFactor, s: &[f32; 4], d: &[f32; 4], c: &[f32; 4]) -> ([f32; 3], f32) {
    use BlendFactor::*;
    let rgb = |v: &[f32; 4]| [v[0], v[1], v[2]];
    let inv = |v: [f32; 3]| v.map(|x| 1.0 - x);
    match f {
        Zero => ([0.0; 3], 0.0),
        One => ([1.0; 3], 1.0),
        SrcColor => (rgb(s), s[3]),
        OneMinusSrcColor => (inv(rgb(s)), 1.0 - s[3]),
        DstColor => (rgb(d), d[3]),
        OneMinusDstColor => (inv(rgb(d)), 1.0 - d[3]),
        SrcAlpha => ([s[3]; 3], s[3]),
        OneMinusSrcAlpha => ([1.0 - s[3]; 3], 1.0 - s[3]),
        DstAlpha => ([d[3]; 3], d[3]),
        OneMinusDstAlpha => ([1.0 - d[3]; 3], 1.0 - d[3]),
        ConstantColor => (rgb(c), c[3]),
        OneMinusConstantColor => (inv(rgb(c)), 1.0 - c[3]),
        ConstantAlpha => ([c[3]; 3], c[3]),
        OneMinusConstantAlpha => ([1.0 - c[3]; 3], 1.0 - c[3]),
        SrcAlphaSaturate => ([s[3].min(1.0 - d[3]); 3], 1.0),
    }
}

#[inline]
fn combine(eq: BlendEquation, s: f32, sf: f32, d: f32, df: f32) -> f32 {
    match eq {
        BlendEquation::Add => s * sf + d * df,
        BlendEquation::Subtract => s * sf - d * df,
        BlendEquation::ReverseSubtract => d * df - s * sf,
        BlendEquation::Min => s.min(d),
        BlendEquation::Max => s.max(d),
    }
}

/// The blended colour of source `s` over destination `d` with constant colour `c`.
#[inline]
pub(crate) fn blend(b: &BlendState, s: &[f32; 4], d: &[f32; 4], c: &[f32; 4]) -> [f32; 4] {
    // Each factor has an RGB and an alpha form; RGB factors use the first, alpha the second.
    let (srgb, _) = factor(b.src_rgb, s, d, c);
    let (drgb, _) = factor(b.dst_rgb, s, d, c);
    let (_, sfa) = factor(b.src_alpha, s, d, c);
    let (_, dfa) = factor(b.dst_alpha, s, d, c);
    [
        combine(b.eq_rgb, s[0], srgb[0], d[0], drgb[0]),
        combine(b.eq_rgb, s[1], srgb[1], d[1], drgb[1]),
        combine(b.eq_rgb, s[2], srgb[2], d[2], drgb[2]),
        combine(b.eq_alpha, s[3], sfa, d[3], dfa),
    ]
}

/// A blend state for unorm8 arithmetic: the `integer_color` approximation
/// ([`crate::pipeline_state::RasterState::integer_color`]) on RGBA8 colour buffers.
///
/// Source, destination, constant colour and factors are unorm8 values (the source converted
/// once by `block::rgba8_nearest`, `trunc(clamp(c) * 255 + 1/2)` in f32; the constant
/// by GL's `round(clamp(c) * 255)`); each channel's
/// `s * fs (+|-) d * fd` is computed exactly in 16 bits (each product is at most 255 * 255,
/// the sum saturates at 65535 and the difference at 0, which are the clamps to [0, 1]) and
/// divided by 255 once, rounding to nearest: the only roundings besides the reference's are
/// those of the source colour and of the factors made from it or from the constant.
///
/// Error against GL's formula evaluated exactly on the float source (clamped), the stored
/// destination and the clamped constant, then rounded by `round(x * 255)`: at most 2/255
/// per channel. With `s8 = 255 s + e_s`, `fs8 = 255 fs + e_f` (`|e| <= 1/2`, and `e_f = 0`
/// for `ZERO`, `ONE` and destination factors), `s8 * fs8 / 255` is off by at most
/// `(|e_s| fs + |e_f| s) + 1/1020 <= 1 + 1/1020` units of 1/255; the destination term by at
/// most 1/2 (only its factor may be rounded); so the exact quotient is within 1.5 + 1/1020
/// of the reference's unrounded value and the two roundings differ by at most 2. `MIN` and
/// `MAX` are as exact as the source's conversion (rounding is monotonic and the destination
/// is already unorm8), and every state is exact when source and constant are unorm8 values
/// (the factors are then exact and no quotient is a tie, 255 being odd). Every factor and
/// equation of GL 2.0 is covered.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct IntBlend {
    pub(crate) src_rgb: BlendFactor,
    pub(crate) dst_rgb: BlendFactor,
    pub(crate) src_alpha: BlendFactor,
    pub(crate) dst_alpha: BlendFactor,
    pub(crate) eq_rgb: BlendEquation,
    pub(crate) eq_alpha: BlendEquation,
    /// The constant colour in unorm8, per channel.
    pub(crate) color: [u16; 4],
}

/// Bytes of a 4x2 block of RGBA8 pixels: element `4 * l + k` is channel `k` of lane `l`.
const BYTES: usize = 4 * crate::abi::LANES;

impl IntBlend {
    /// `b` with its constant colour (already clamped to [0, 1]) converted to unorm8.
    pub(crate) fn new(b: &BlendState, color_clamped: &[f32; 4]) -> Self {
        Self {
            src_rgb: b.src_rgb,
            dst_rgb: b.dst_rgb,
            src_alpha: b.src_alpha,
            dst_alpha: b.dst_alpha,
            eq_rgb: b.eq_rgb,
            eq_alpha: b.eq_alpha,
            color: color_clamped.map(|c| u16::from(crate::framebuffer::unorm8(c))),
        }
    }

    /// The blended block of source pixels `src` over destination pixels `dst` (RGBA8 words
    /// in memory order, as `block::rgba8` makes them).
    ///
    /// One byte at a time: the definition the SIMD builds ([`sse2::blend`],
    /// `crate::avx2::blend_rgba8`) are tested against, and the build on other targets (LLVM
    /// does not vectorize these loops well: the alpha broadcasts defeat it).
    #[cfg_attr(target_arch = "x86_64", allow(dead_code))]
    pub(crate) fn apply(
        &self,
        src: &[u32; crate::abi::LANES],
        dst: &[u32; crate::abi::LANES],
    ) -> [u32; crate::abi::LANES] {
        let s = widen(src);
        let d = widen(dst);
        let fs = self.factors(self.src_rgb, self.src_alpha, &s, &d);
        let fd = self.factors(self.dst_rgb, self.dst_alpha, &s, &d);
        let out = if self.eq_rgb == self.eq_alpha {
            combine8(self.eq_rgb, &s, &fs, &d, &fd)
        } else {
            let rgb = combine8(self.eq_rgb, &s, &fs, &d, &fd);
            let alpha = combine8(self.eq_alpha, &s, &fs, &d, &fd);
            merge(&rgb, &alpha)
        };
        narrow(&out)
    }

    /// The factors of every byte: `rgb`'s form for R, G, B and `alpha`'s for A.
    #[inline(always)]
    fn factors(
        &self,
        rgb: BlendFactor,
        alpha: BlendFactor,
        s: &[u16; BYTES],
        d: &[u16; BYTES],
    ) -> [u16; BYTES] {
        // One factor serves all four channels unless their forms differ: `SRC_ALPHA_SATURATE`
        // is 1 for alpha.
        if rgb == alpha && rgb != BlendFactor::SrcAlphaSaturate {
            self.factor8(rgb, s, d)
        } else {
            let alpha = if alpha == BlendFactor::SrcAlphaSaturate {
                [255; BYTES]
            } else {
                self.factor8(alpha, s, d)
            };
            merge(&self.factor8(rgb, s, d), &alpha)
        }
    }

    /// Factor `f` of every byte in its RGB form (which is also the alpha form of every
    /// factor but `SRC_ALPHA_SATURATE`).
    #[inline(always)]
    fn factor8(&self, f: BlendFactor, s: &[u16; BYTES], d: &[u16; BYTES]) -> [u16; BYTES] {
        use BlendFactor::*;
        let c = &self.color;
        match f {
            Zero => [0; BYTES],
            One => [255; BYTES],
            SrcColor => *s,
            OneMinusSrcColor => each(|i| 255 - s[i]),
            DstColor => *d,
            OneMinusDstColor => each(|i| 255 - d[i]),
            SrcAlpha => each(|i| s[i | 3]),
            OneMinusSrcAlpha => each(|i| 255 - s[i | 3]),
            DstAlpha => each(|i| d[i | 3]),
            OneMinusDstAlpha => each(|i| 255 - d[i | 3]),
            ConstantColor => each(|i| c[i & 3]),
            OneMinusConstantColor => each(|i| 255 - c[i & 3]),
            ConstantAlpha => [c[3]; BYTES],
            OneMinusConstantAlpha => [255 - c[3]; BYTES],
            SrcAlphaSaturate => each(|i| s[i | 3].min(255 - d[i | 3])),
        }
    }
}

/// The per-register steps of [`IntBlend::apply`] in SSE2 (x86-64's baseline): a register
/// holds two pixels as eight 16-bit lanes (R, G, B, A, R, G, B, A). `crate::avx2` has the
/// same steps on 256-bit registers.
#[cfg(target_arch = "x86_64")]
pub(crate) mod sse2 {
    use super::IntBlend;
    use crate::pipeline_state::{BlendEquation, BlendFactor};
    use std::arch::x86_64::*;

    /// Lane `k` of every pixel is channel `k` of `c`.
    #[inline]
    #[target_feature(enable = "sse2")]
    fn channels(c: &[u16; 4]) -> __m128i {
        let [r, g, b, a] = c.map(|v| v as i16);
        _mm_setr_epi16(r, g, b, a, r, g, b, a)
    }

    /// Each pixel's alpha in all four of its lanes.
    #[inline]
    #[target_feature(enable = "sse2")]
    fn alpha(v: __m128i) -> __m128i {
        _mm_shufflehi_epi16::<0xff>(_mm_shufflelo_epi16::<0xff>(v))
    }

    /// `255 - v` (lanes are at most 255).
    #[inline]
    #[target_feature(enable = "sse2")]
    fn inv(v: __m128i) -> __m128i {
        _mm_xor_si128(v, _mm_set1_epi16(255))
    }

    /// R, G, B from `rgb`, A from `a`.
    #[inline]
    #[target_feature(enable = "sse2")]
    fn merge(rgb: __m128i, a: __m128i) -> __m128i {
        let m = _mm_setr_epi16(0, 0, 0, -1, 0, 0, 0, -1);
        _mm_or_si128(_mm_and_si128(m, a), _mm_andnot_si128(m, rgb))
    }

    /// `IntBlend::factor8` of two pixels.
    #[inline]
    #[target_feature(enable = "sse2")]
    fn factor(f: BlendFactor, s: __m128i, d: __m128i, c: __m128i) -> __m128i {
        use BlendFactor::*;
        match f {
            Zero => _mm_setzero_si128(),
            One => _mm_set1_epi16(255),
            SrcColor => s,
            OneMinusSrcColor => inv(s),
            DstColor => d,
            OneMinusDstColor => inv(d),
            SrcAlpha => alpha(s),
            OneMinusSrcAlpha => inv(alpha(s)),
            DstAlpha => alpha(d),
            OneMinusDstAlpha => inv(alpha(d)),
            ConstantColor => c,
            OneMinusConstantColor => inv(c),
            ConstantAlpha => alpha(c),
            OneMinusConstantAlpha => inv(alpha(c)),
            // Lanes are at most 255, so the signed minimum is the unsigned one.
            SrcAlphaSaturate => _mm_min_epi16(alpha(s), inv(alpha(d))),
        }
    }

    /// `IntBlend::factors` of two pixels.
    #[inline]
    #[target_feature(enable = "sse2")]
    fn factors(rgb: BlendFactor, a: BlendFactor, s: __m128i, d: __m128i, c: __m128i) -> __m128i {
        if rgb == a && rgb != BlendFactor::SrcAlphaSaturate {
            factor(rgb, s, d, c)
        } else {
            let fa = if a == BlendFactor::SrcAlphaSaturate {
                _mm_set1_epi16(255)
            } else {
                factor(a, s, d, c)
            };
            merge(factor(rgb, s, d, c), fa)
        }
    }

    /// `super::div255` of every lane.
    #[inline]
    #[target_feature(enable = "sse2")]
    fn div255(t: __m128i) -> __m128i {
        let x = _mm_adds_epu16(t, _mm_set1_epi16(128));
        _mm_srli_epi16::<8>(_mm_adds_epu16(x, _mm_srli_epi16::<8>(x)))
    }

    /// `super::combine8` of two pixels.
    #[inline]
    #[target_feature(enable = "sse2")]
    fn combine(eq: BlendEquation, s: __m128i, fs: __m128i, d: __m128i, fd: __m128i) -> __m128i {
        let (p, q) = (_mm_mullo_epi16(s, fs), _mm_mullo_epi16(d, fd));
        match eq {
            BlendEquation::Add => div255(_mm_adds_epu16(p, q)),
            BlendEquation::Subtract => div255(_mm_subs_epu16(p, q)),
            BlendEquation::ReverseSubtract => div255(_mm_subs_epu16(q, p)),
            BlendEquation::Min => _mm_min_epi16(s, d),
            BlendEquation::Max => _mm_max_epi16(s, d),
        }
    }

    /// `IntBlend::apply` of two pixels widened to 16 bits.
    #[inline]
    #[target_feature(enable = "sse2")]
    fn pixels(b: &IntBlend, s: __m128i, d: __m128i) -> __m128i {
        let c = channels(&b.color);
        let fs = factors(b.src_rgb, b.src_alpha, s, d, c);
        let fd = factors(b.dst_rgb, b.dst_alpha, s, d, c);
        if b.eq_rgb == b.eq_alpha {
            combine(b.eq_rgb, s, fs, d, fd)
        } else {
            merge(
                combine(b.eq_rgb, s, fs, d, fd),
                combine(b.eq_alpha, s, fs, d, fd),
            )
        }
    }

    /// [`IntBlend::apply`] of four RGBA8 pixels (a row of a block).
    #[inline]
    #[target_feature(enable = "sse2")]
    pub(crate) fn blend(b: &IntBlend, src: __m128i, dst: __m128i) -> __m128i {
        let z = _mm_setzero_si128();
        let lo = pixels(b, _mm_unpacklo_epi8(src, z), _mm_unpacklo_epi8(dst, z));
        let hi = pixels(b, _mm_unpackhi_epi8(src, z), _mm_unpackhi_epi8(dst, z));
        _mm_packus_epi16(lo, hi)
    }
}

/// `[g(0), g(1), ...]` over the block's bytes.
#[inline(always)]
fn each(g: impl Fn(usize) -> u16) -> [u16; BYTES] {
    std::array::from_fn(g)
}

/// The block's bytes as 16-bit values.
#[inline(always)]
fn widen(px: &[u32; crate::abi::LANES]) -> [u16; BYTES] {
    std::array::from_fn(|i| u16::from(px[i >> 2].to_le_bytes()[i & 3]))
}

/// Bytes (each at most 255) back into RGBA8 words.
#[inline(always)]
fn narrow(v: &[u16; BYTES]) -> [u32; crate::abi::LANES] {
    std::array::from_fn(|l| u32::from_le_bytes([0, 1, 2, 3].map(|k| v[4 * l + k] as u8)))
}

/// R, G and B from `rgb`, A from `alpha`.
#[inline(always)]
fn merge(rgb: &[u16; BYTES], alpha: &[u16; BYTES]) -> [u16; BYTES] {
    std::array::from_fn(|i| if i & 3 == 3 { alpha[i] } else { rgb[i] })
}

/// `round(t / 255)` for every `t` in [0, 65535] that is at most 255 * 255, and 255 above
/// that (the saturating steps keep 16 bits): `x = t + 128`, then `(x + (x >> 8)) >> 8`.
#[inline(always)]
pub(crate) fn div255(t: u16) -> u16 {
    let x = t.saturating_add(128);
    x.saturating_add(x >> 8) >> 8
}

/// `eq` of every byte, in unorm8.
#[inline(always)]
fn combine8(
    eq: BlendEquation,
    s: &[u16; BYTES],
    fs: &[u16; BYTES],
    d: &[u16; BYTES],
    fd: &[u16; BYTES],
) -> [u16; BYTES] {
    // The products are at most 255 * 255 = 65025, so 16 bits hold them exactly.
    match eq {
        BlendEquation::Add => each(|i| div255((s[i] * fs[i]).saturating_add(d[i] * fd[i]))),
        BlendEquation::Subtract => each(|i| div255((s[i] * fs[i]).saturating_sub(d[i] * fd[i]))),
        BlendEquation::ReverseSubtract => {
            each(|i| div255((d[i] * fd[i]).saturating_sub(s[i] * fs[i])))
        }
        BlendEquation::Min => each(|i| s[i].min(d[i])),
        BlendEquation::Max => each(|i| s[i].max(d[i])),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::abi::LANES;
    use crate::block;
    use BlendEquation as E;
    use BlendFactor as F;

    const FACTORS: [BlendFactor; 15] = [
        F::Zero,
        F::One,
        F::SrcColor,
        F::OneMinusSrcColor,
        F::DstColor,
        F::OneMinusDstColor,
        F::SrcAlpha,
        F::OneMinusSrcAlpha,
        F::DstAlpha,
        F::OneMinusDstAlpha,
        F::ConstantColor,
        F::OneMinusConstantColor,
        F::ConstantAlpha,
        F::OneMinusConstantAlpha,
        F::SrcAlphaSaturate,
    ];
    const EQUATIONS: [BlendEquation; 5] = [E::Add, E::Subtract, E::ReverseSubtract, E::Min, E::Max];

    /// A small xorshift generator.
    struct Rng(u64);

    impl Rng {
        fn next(&mut self) -> u64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            self.0
        }

        fn below(&mut self, n: usize) -> usize {
            (self.next() % n as u64) as usize
        }

        /// Colours in and around [0, 1], some next to a half step of the 8-bit conversion.
        fn colour(&mut self) -> f32 {
            let r = self.next();
            match r % 8 {
                0 => [0.0, 1.0, -0.5, 1.5, f32::NAN][(r >> 8) as usize % 5],
                1 => (((r >> 20) % 256) as f32 + 0.5) / 255.0,
                _ => (r >> 11) as f32 / (1u64 << 53) as f32 * 1.2 - 0.1,
            }
        }
    }

    /// GL 2.1's factor (table 4.1 with the GL 2.0 additions) for channel `k`, in f64.
    fn spec_factor(f: BlendFactor, k: usize, s: [f64; 4], d: [f64; 4], c: [f64; 4]) -> f64 {
        match f {
            F::Zero => 0.0,
            F::One => 1.0,
            F::SrcColor => s[k],
            F::OneMinusSrcColor => 1.0 - s[k],
            F::DstColor => d[k],
            F::OneMinusDstColor => 1.0 - d[k],
            F::SrcAlpha => s[3],
            F::OneMinusSrcAlpha => 1.0 - s[3],
            F::DstAlpha => d[3],
            F::OneMinusDstAlpha => 1.0 - d[3],
            F::ConstantColor => c[k],
            F::OneMinusConstantColor => 1.0 - c[k],
            F::ConstantAlpha => c[3],
            F::OneMinusConstantAlpha => 1.0 - c[3],
            F::SrcAlphaSaturate if k == 3 => 1.0,
            F::SrcAlphaSaturate => s[3].min(1.0 - d[3]),
        }
    }

    /// The RGBA8 result GL's blend gives in exact arithmetic: the source and constant
    /// clamped (NaN as 0), the destination its stored value / 255, the result clamped and
    /// rounded.
    fn reference(b: &BlendState, src: [f32; 4], dst: [u8; 4]) -> [i32; 4] {
        let clamp = |v: f32| {
            if v.is_nan() {
                0.0
            } else {
                f64::from(v).clamp(0.0, 1.0)
            }
        };
        let s = src.map(clamp);
        let d = dst.map(|v| f64::from(v) / 255.0);
        let c = b.color.map(clamp);
        std::array::from_fn(|k| {
            let (sf, df, eq) = if k < 3 {
                (b.src_rgb, b.dst_rgb, b.eq_rgb)
            } else {
                (b.src_alpha, b.dst_alpha, b.eq_alpha)
            };
            let (sf, df) = (spec_factor(sf, k, s, d, c), spec_factor(df, k, s, d, c));
            let v = match eq {
                E::Add => s[k] * sf + d[k] * df,
                E::Subtract => s[k] * sf - d[k] * df,
                E::ReverseSubtract => d[k] * df - s[k] * sf,
                E::Min => s[k].min(d[k]),
                E::Max => s[k].max(d[k]),
            };
            (v.clamp(0.0, 1.0) * 255.0).round() as i32
        })
    }

    /// A random state; `exact` draws the constant from unorm8 values.
    fn state(rng: &mut Rng, exact: bool) -> BlendState {
        let mut c = || {
            if exact {
                rng.below(256) as f32 / 255.0
            } else {
                rng.colour()
            }
        };
        BlendState {
            src_rgb: FACTORS[0],
            dst_rgb: FACTORS[0],
            src_alpha: FACTORS[0],
            dst_alpha: FACTORS[0],
            eq_rgb: E::Add,
            eq_alpha: E::Add,
            color: [c(), c(), c(), c()],
        }
    }

    /// Runs `b` on a block of `src` colours over `dst` through the baseline build; returns
    /// each lane's bytes, after checking that [`IntBlend::apply`] gives the same.
    fn run(b: &BlendState, src: &[[f32; 4]; LANES], dst: &[[u8; 4]; LANES]) -> [[u8; 4]; LANES] {
        let ib = IntBlend::new(b, &b.color.map(crate::framebuffer::saturate));
        let color: [[f32; LANES]; 4] = std::array::from_fn(|k| std::array::from_fn(|l| src[l][k]));
        let mut buf: Vec<u32> = dst.iter().map(|&d| u32::from_le_bytes(d)).collect();
        let bytes_in: [u32; LANES] = std::array::from_fn(|l| buf[l]);
        // SAFETY: two rows of four words.
        unsafe { block::blend_masked(buf.as_mut_ptr(), 4, &color, 0xff, &ib) };
        // The SIMD build (SSE2 on x86-64) gives the bytes of the one-byte-at-a-time one.
        assert_eq!(
            buf,
            ib.apply(&block::rgba8_nearest(&color), &bytes_in),
            "{b:?}"
        );
        std::array::from_fn(|l| buf[l].to_le_bytes())
    }

    #[test]
    fn div255_rounds_to_nearest_and_saturates() {
        for t in 0..=u16::MAX {
            let want = ((2 * u32::from(t) + 255) / 510).min(255);
            assert_eq!(u32::from(div255(t)), want, "{t}");
        }
    }

    /// `MIN` or `MAX` of the source converted by the knob's conversion (`trunc(v + 1/2)` of
    /// the f32 product, the sum in f32) and the stored destination, per channel.
    fn min_max(b: &BlendState, src: [f32; 4], dst: [u8; 4]) -> [u8; 4] {
        std::array::from_fn(|k| {
            let v = crate::framebuffer::saturate(src[k]) * 255.0;
            let s8 = (v + 0.5).floor() as u8;
            match if k < 3 { b.eq_rgb } else { b.eq_alpha } {
                E::Max => s8.max(dst[k]),
                _ => s8.min(dst[k]),
            }
        })
    }

    /// Every source and destination factor pair, with random alpha factors and equations,
    /// on random colours: within the documented 2/255 of the exact formula on every
    /// channel; `MIN` and `MAX` exactly the minimum or maximum of the converted source and
    /// the destination (the conversion's product is f32, so a source within 2^-24 of a half
    /// step may round the other way than f64 would). Also checks that the bound is not loose by much:
    /// the inputs reach an error of 2 somewhere.
    #[test]
    fn unorm8_blend_is_within_two_of_the_exact_formula() {
        let mut rng = Rng(0x5851_f42d_4c95_7f2d);
        let mut worst = 0;
        let mut histogram = [0u64; 3];
        for &src_rgb in &FACTORS {
            for &dst_rgb in &FACTORS {
                for _ in 0..400 {
                    let mut b = state(&mut rng, false);
                    b.src_rgb = src_rgb;
                    b.dst_rgb = dst_rgb;
                    b.src_alpha = FACTORS[rng.below(15)];
                    b.dst_alpha = FACTORS[rng.below(15)];
                    b.eq_rgb = EQUATIONS[rng.below(5)];
                    b.eq_alpha = if rng.below(2) == 0 {
                        b.eq_rgb
                    } else {
                        EQUATIONS[rng.below(5)]
                    };
                    let src: [[f32; 4]; LANES] =
                        std::array::from_fn(|_| std::array::from_fn(|_| rng.colour()));
                    let dst: [[u8; 4]; LANES] =
                        std::array::from_fn(|_| std::array::from_fn(|_| rng.next() as u8));
                    let got = run(&b, &src, &dst);
                    for l in 0..LANES {
                        let want = reference(&b, src[l], dst[l]);
                        let exact = min_max(&b, src[l], dst[l]);
                        for k in 0..4 {
                            let err = (i32::from(got[l][k]) - want[k]).abs();
                            let eq = if k < 3 { b.eq_rgb } else { b.eq_alpha };
                            if matches!(eq, E::Min | E::Max) {
                                assert_eq!(got[l][k], exact[k], "{b:?} {:?} {:?}", src[l], dst[l]);
                            }
                            assert!(
                                err <= 2,
                                "{b:?} src {:?} dst {:?} channel {k}: {} vs {}",
                                src[l],
                                dst[l],
                                got[l][k],
                                want[k]
                            );
                            worst = worst.max(err);
                            histogram[err as usize] += 1;
                        }
                    }
                }
            }
        }
        eprintln!("errors 0/1/2: {histogram:?}");
        assert_eq!(worst, 2, "{histogram:?}");
    }

    /// Sources and constants that are unorm8 values make every factor exact, and then the
    /// unorm8 blend is exactly GL's (the one division by 255 rounds what the reference
    /// rounds; no tie occurs, as 255 is odd).
    #[test]
    fn unorm8_blend_is_exact_for_unorm8_inputs() {
        let mut rng = Rng(0x1405_7b7e_f767_814f);
        for _ in 0..100_000 {
            let mut b = state(&mut rng, true);
            b.src_rgb = FACTORS[rng.below(15)];
            b.dst_rgb = FACTORS[rng.below(15)];
            b.src_alpha = FACTORS[rng.below(15)];
            b.dst_alpha = FACTORS[rng.below(15)];
            b.eq_rgb = EQUATIONS[rng.below(5)];
            b.eq_alpha = EQUATIONS[rng.below(5)];
            let src: [[f32; 4]; LANES] =
                std::array::from_fn(|_| std::array::from_fn(|_| rng.below(256) as f32 / 255.0));
            let dst: [[u8; 4]; LANES] =
                std::array::from_fn(|_| std::array::from_fn(|_| rng.next() as u8));
            let got = run(&b, &src, &dst);
            for l in 0..LANES {
                assert_eq!(
                    got[l].map(i32::from),
                    reference(&b, src[l], dst[l]),
                    "{b:?}"
                );
            }
        }
    }

    /// The edges of the range: sources of 0 and 1 (and beyond) over destinations of 0 and
    /// 255 with the factors that reach the clamps of `ADD` and `SUBTRACT`.
    #[test]
    fn unorm8_blend_clamps_at_0_and_255() {
        let mut b = state(&mut Rng(1), true);
        for (sf, df, eq) in [
            (F::One, F::One, E::Add),
            (F::One, F::One, E::Subtract),
            (F::One, F::One, E::ReverseSubtract),
            (F::SrcAlpha, F::OneMinusSrcAlpha, E::Add),
            (F::DstColor, F::SrcColor, E::Add),
        ] {
            (
                b.src_rgb,
                b.dst_rgb,
                b.src_alpha,
                b.dst_alpha,
                b.eq_rgb,
                b.eq_alpha,
            ) = (sf, df, sf, df, eq, eq);
            for s in [-1.0f32, 0.0, 1.0, 2.0] {
                for d in [0u8, 1, 254, 255] {
                    let got = run(&b, &[[s; 4]; LANES], &[[d; 4]; LANES]);
                    assert_eq!(
                        got[5].map(i32::from),
                        reference(&b, [s; 4], [d; 4]),
                        "{b:?} {s} {d}"
                    );
                }
            }
        }
    }
}
