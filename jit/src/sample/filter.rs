//! Sampler state and the filtering arithmetic of GL 2.1 section 3.8.8, per lane in f32, and
//! (with the `fixed_filter` knob) in 8-bit fixed point for unorm8 textures ([`fixed`]).

mod fixed;

use tessera_glsl::ir::TexDim;

use tessera_glsl::interp::LodInput;

use super::{BoundTexture, Entry, Image, Lod, TexelData};

/// Texture wrap modes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Wrap {
    /// `GL_REPEAT`.
    Repeat,
    /// `GL_CLAMP`: clamp to [0, 1]; LINEAR filtering then blends the border colour in.
    Clamp,
    /// `GL_CLAMP_TO_EDGE`.
    ClampToEdge,
    /// `GL_CLAMP_TO_BORDER`.
    ClampToBorder,
    /// `GL_MIRRORED_REPEAT`.
    MirroredRepeat,
}

/// Minification and magnification filters.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Filter {
    /// `GL_NEAREST`.
    Nearest,
    /// `GL_LINEAR`.
    Linear,
    /// `GL_NEAREST_MIPMAP_NEAREST`.
    NearestMipmapNearest,
    /// `GL_LINEAR_MIPMAP_NEAREST`.
    LinearMipmapNearest,
    /// `GL_NEAREST_MIPMAP_LINEAR`.
    NearestMipmapLinear,
    /// `GL_LINEAR_MIPMAP_LINEAR`.
    LinearMipmapLinear,
}

impl Filter {
    /// Whether the filter reads more than the base level.
    pub fn uses_mipmaps(self) -> bool {
        !matches!(self, Filter::Nearest | Filter::Linear)
    }

    fn linear_texels(self) -> bool {
        matches!(
            self,
            Filter::Linear | Filter::LinearMipmapNearest | Filter::LinearMipmapLinear
        )
    }
}

/// Depth comparison functions (`GL_TEXTURE_COMPARE_FUNC`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[allow(missing_docs)]
pub enum CompareFunc {
    Never,
    Less,
    Equal,
    LEqual,
    Greater,
    NotEqual,
    GEqual,
    Always,
}

/// `GL_DEPTH_TEXTURE_MODE`: how a depth value (or comparison result) becomes RGBA.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum DepthMode {
    /// (d, d, d, 1).
    Luminance,
    /// (d, d, d, d).
    Intensity,
    /// (0, 0, 0, d).
    Alpha,
}

/// Texture parameters and texture-unit state that affect sampling.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SamplerState {
    /// `GL_TEXTURE_WRAP_S`, `_T`, `_R`.
    pub wrap: [Wrap; 3],
    /// `GL_TEXTURE_MIN_FILTER`.
    pub min_filter: Filter,
    /// `GL_TEXTURE_MAG_FILTER` (Nearest or Linear).
    pub mag_filter: Filter,
    /// `GL_TEXTURE_BORDER_COLOR`.
    pub border: [f32; 4],
    /// `GL_TEXTURE_LOD_BIAS` of the object plus that of the texture unit.
    pub lod_bias: f32,
    /// `GL_TEXTURE_MIN_LOD`.
    pub min_lod: f32,
    /// `GL_TEXTURE_MAX_LOD`.
    pub max_lod: f32,
    /// `GL_TEXTURE_BASE_LEVEL`.
    pub base_level: u32,
    /// `GL_TEXTURE_MAX_LEVEL`.
    pub max_level: u32,
    /// `GL_TEXTURE_COMPARE_MODE` = `GL_COMPARE_R_TO_TEXTURE`, with this function.
    pub compare: Option<CompareFunc>,
    /// `GL_DEPTH_TEXTURE_MODE`.
    pub depth_mode: DepthMode,
}

impl Default for SamplerState {
    /// GL's initial state (REPEAT, NEAREST_MIPMAP_LINEAR / LINEAR, LOD range [-1000, 1000]).
    fn default() -> Self {
        SamplerState {
            wrap: [Wrap::Repeat; 3],
            min_filter: Filter::NearestMipmapLinear,
            mag_filter: Filter::Linear,
            border: [0.0; 4],
            lod_bias: 0.0,
            min_lod: -1000.0,
            max_lod: 1000.0,
            base_level: 0,
            max_level: 1000,
            compare: None,
            depth_mode: DepthMode::Luminance,
        }
    }
}

/// `log2(rho)` for texel-space derivatives `(du/dx, dv/dx, dw/dx)` and `(du/dy, ...)`: rho
/// is the larger of the two vectors' lengths (GL 2.1 equation 3.19's maximum form).
pub fn lod_from_derivatives(dx: [f32; 3], dy: [f32; 3]) -> f32 {
    let lx = (dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2]).sqrt();
    let ly = (dy[0] * dy[0] + dy[1] * dy[1] + dy[2] * dy[2]).sqrt();
    lx.max(ly).log2()
}

/// Face (0..6 = +X, -X, +Y, -Y, +Z, -Z) and face coordinates (s, t) of a cube direction,
/// GL 2.1 table 3.21.
pub(crate) fn cube_face(rx: f32, ry: f32, rz: f32) -> (usize, f32, f32) {
    let (ax, ay, az) = (rx.abs(), ry.abs(), rz.abs());
    let (face, sc, tc, ma) = if ax >= ay && ax >= az {
        if rx >= 0.0 {
            (0, -rz, -ry, ax)
        } else {
            (1, rz, -ry, ax)
        }
    } else if ay >= az {
        if ry >= 0.0 {
            (2, rx, rz, ay)
        } else {
            (3, rx, -rz, ay)
        }
    } else if rz >= 0.0 {
        (4, rx, -ry, az)
    } else {
        (5, -rx, -ry, az)
    };
    (face, (sc / ma + 1.0) * 0.5, (tc / ma + 1.0) * 0.5)
}

/// `x.floor()` without the libm call that `f32::floor` is on a baseline x86-64 target (8 %
/// of a textured frame): below 2^23 in magnitude through an integer conversion, above it
/// every f32 is integral already (and infinities and NaN pass through).
#[inline]
fn floor(x: f32) -> f32 {
    if x.abs() < 8_388_608.0 {
        let t = x as i32 as f32;
        let f = if t > x { t - 1.0 } else { t };
        // Keeps floor(-0) = -0.
        if f == 0.0 {
            f.copysign(x)
        } else {
            f
        }
    } else {
        x
    }
}

/// Texel coordinate(s) along one axis: `(i0, i1, weight of i1)`; an index of -1 means
/// "border texel". `u` is in texels already for rectangle textures.
fn axis(s: f32, n: u32, wrap: Wrap, linear: bool, normalized: bool) -> (i64, i64, f32) {
    let nf = n as f32;
    let ni = n as i64;
    let u = match (wrap, normalized) {
        // GL 2.1 3.8.7: REPEAT ignores the integer part of s. Dropping it before scaling
        // keeps the fraction's bits: s * n for s = 1e10 is off by whole texels in f32
        // (3e10 is a multiple of 2048 away from an integer multiple of 3), and for
        // s = 1e30 the texel index would saturate.
        (Wrap::Repeat, true) => (s - floor(s)) * nf,
        (Wrap::MirroredRepeat, true) => {
            let f = floor(s);
            let fr = s - f;
            // The parity of floor(s) in f32 (exact): `as i64` saturates for |s| >= 2^63,
            // and i64::MAX is odd.
            let m = if f.rem_euclid(2.0) == 0.0 {
                fr
            } else {
                1.0 - fr
            };
            m * nf
        }
        (Wrap::Clamp, true) => s.clamp(0.0, 1.0) * nf,
        (Wrap::ClampToEdge, true) => s.clamp(0.5 / nf, 1.0 - 0.5 / nf) * nf,
        (Wrap::ClampToBorder, true) => s.clamp(-0.5 / nf, 1.0 + 0.5 / nf) * nf,
        // Rectangle textures: unnormalised; REPEAT and MIRRORED_REPEAT are not allowed, so
        // they act as CLAMP_TO_EDGE.
        (Wrap::Clamp, false) => s.clamp(0.0, nf),
        (Wrap::ClampToBorder, false) => s.clamp(-0.5, nf + 0.5),
        (_, false) => s.clamp(0.5, nf - 0.5),
    };
    let fix = |i: i64| -> i64 {
        match wrap {
            // The reduced coordinate keeps `i` within one period of [0, n); the division
            // of `rem_euclid` is for anything else.
            Wrap::Repeat if normalized => {
                if (0..ni).contains(&i) {
                    i
                } else if (-ni..0).contains(&i) {
                    i + ni
                } else if (ni..2 * ni).contains(&i) {
                    i - ni
                } else {
                    i.rem_euclid(ni)
                }
            }
            Wrap::Clamp | Wrap::ClampToBorder => {
                if i < 0 || i >= ni {
                    -1
                } else {
                    i
                }
            }
            _ => i.clamp(0, ni - 1),
        }
    };
    if !u.is_finite() {
        return (fix(0), fix(0), 0.0);
    }
    if linear {
        let v = u - 0.5;
        let f = floor(v);
        let i0 = f as i64;
        (fix(i0), fix(i0 + 1), v - f)
    } else {
        let mut i = floor(u) as i64;
        // CLAMP with NEAREST: s = 1 maps to the last texel, not the border.
        if wrap == Wrap::Clamp && i == ni {
            i = ni - 1;
        }
        (fix(i), fix(i), 0.0)
    }
}

/// Fetches texel (x, y, z) of `img`, or the border colour for index -1. Depth textures
/// return the depth in R (compared against `cmp` when given).
fn texel(
    img: &Image,
    x: i64,
    y: i64,
    z: i64,
    border: [f32; 4],
    cmp: Option<(CompareFunc, f32)>,
) -> [f32; 4] {
    let raw = if x < 0 || y < 0 || z < 0 {
        border
    } else {
        let i = ((z as usize * img.height as usize) + y as usize) * img.width as usize + x as usize;
        match &img.data {
            TexelData::Rgba32F(v) => v.get(i).copied().unwrap_or(border),
            TexelData::Rgba8(v) => v.get(i).map_or(border, |t| t.map(|c| c as f32 / 255.0)),
            TexelData::Depth(v) => v.get(i).map_or(border, |&d| [d, d, d, 1.0]),
        }
    };
    match cmp {
        Some((f, r)) => {
            let d = raw[0];
            let pass = match f {
                CompareFunc::Never => false,
                CompareFunc::Less => r < d,
                CompareFunc::Equal => r == d,
                CompareFunc::LEqual => r <= d,
                CompareFunc::Greater => r > d,
                CompareFunc::NotEqual => r != d,
                CompareFunc::GEqual => r >= d,
                CompareFunc::Always => true,
            };
            let v = if pass { 1.0 } else { 0.0 };
            [v, v, v, 1.0]
        }
        None => raw,
    }
}

/// Filters one level at normalised (or rect) coordinates.
fn filter_level(
    img: &Image,
    dim: TexDim,
    st: &SamplerState,
    c: [f32; 3],
    layer: i64,
    linear: bool,
    cmp: Option<(CompareFunc, f32)>,
) -> [f32; 4] {
    let normalized = dim != TexDim::Rect;
    let wrap = if dim == TexDim::Cube {
        [super::Wrap::ClampToEdge; 3]
    } else {
        st.wrap
    };
    let (x0, x1, ax) = axis(c[0], img.width, wrap[0], linear, normalized);
    let (y0, y1, ay) = if matches!(dim, TexDim::D1) {
        (0, 0, 0.0)
    } else {
        axis(c[1], img.height, wrap[1], linear, normalized)
    };
    let (z0, z1, az) = if dim == TexDim::D3 {
        axis(c[2], img.depth, wrap[2], linear, normalized)
    } else {
        (layer, layer, 0.0)
    };
    let b = st.border;
    if !linear {
        return texel(img, x0, y0, z0, b, cmp);
    }
    let mut acc = [0.0f32; 4];
    for (z, wz) in [(z0, 1.0 - az), (z1, az)] {
        if wz == 0.0 {
            continue;
        }
        for (y, wy) in [(y0, 1.0 - ay), (y1, ay)] {
            if wy == 0.0 {
                continue;
            }
            for (x, wx) in [(x0, 1.0 - ax), (x1, ax)] {
                if wx == 0.0 {
                    continue;
                }
                let t = texel(img, x, y, z, b, cmp);
                let w = wx * wy * wz;
                for k in 0..4 {
                    acc[k] += w * t[k];
                }
            }
        }
    }
    acc
}

/// The levels a lookup at one level of detail reads (GL 2.1 sections 3.8.8 and 3.8.9), as
/// indices into the texture's levels (callers clamp them to the last one), and whether each
/// is filtered LINEAR.
#[derive(Clone, Copy, Debug, PartialEq)]
enum LevelPick {
    /// One level.
    One { level: usize, linear: bool },
    /// `(1 - f) * lo + f * hi` (the `*_MIPMAP_LINEAR` filters).
    Two {
        lo: usize,
        hi: usize,
        f: f32,
        linear: bool,
    },
}

/// The levels a lookup at level-of-detail `lambda` (already biased and clamped) reads.
fn pick_levels(bt: &BoundTexture, lambda: f32) -> LevelPick {
    let st = &bt.state;
    let base = st.base_level as usize;
    // Switch-over point c (GL 2.1 section 3.8.9).
    let c0 = if st.mag_filter == Filter::Linear
        && matches!(
            st.min_filter,
            Filter::NearestMipmapNearest | Filter::NearestMipmapLinear
        ) {
        0.5
    } else {
        0.0
    };
    if lambda <= c0 || !lambda.is_finite() && lambda < 0.0 {
        return LevelPick::One {
            level: base,
            linear: st.mag_filter == Filter::Linear,
        };
    }
    let q = bt.max_level;
    let linear = st.min_filter.linear_texels();
    match st.min_filter {
        Filter::Nearest | Filter::Linear => LevelPick::One {
            level: base,
            linear,
        },
        Filter::NearestMipmapNearest | Filter::LinearMipmapNearest => {
            let d = if lambda <= 0.5 {
                base
            } else {
                (base as f32 + (lambda + 0.5).ceil() - 1.0) as usize
            };
            LevelPick::One {
                level: d.min(q),
                linear,
            }
        }
        Filter::NearestMipmapLinear | Filter::LinearMipmapLinear => {
            let top = q as f32 - base as f32;
            if lambda >= top {
                return LevelPick::One { level: q, linear };
            }
            let d1 = base + lambda.floor() as usize;
            LevelPick::Two {
                lo: d1,
                hi: (d1 + 1).min(q),
                f: lambda - lambda.floor(),
                linear,
            }
        }
    }
}

/// Samples one lane at level-of-detail `lambda` (already biased and clamped).
fn sample_lane(
    bt: &BoundTexture,
    dim: TexDim,
    c: [f32; 3],
    layer: i64,
    lambda: f32,
    cmp: Option<(CompareFunc, f32)>,
) -> [f32; 4] {
    let st = &bt.state;
    let levels = bt.texture.levels();
    let img = |l: usize| &levels[l.min(levels.len() - 1)];
    match pick_levels(bt, lambda) {
        LevelPick::One { level, linear } => {
            filter_level(img(level), dim, st, c, layer, linear, cmp)
        }
        LevelPick::Two { lo, hi, f, linear } => {
            let t1 = filter_level(img(lo), dim, st, c, layer, linear, cmp);
            let t2 = filter_level(img(hi), dim, st, c, layer, linear, cmp);
            [0, 1, 2, 3].map(|k| (1.0 - f) * t1[k] + f * t2[k])
        }
    }
}

/// Texel-space LOD of one lane from the derivatives of its raw coordinates. Cube maps
/// project the neighbouring directions `c + ddx`, `c + ddy` to face coordinates first.
fn implicit_lambda(dim: TexDim, c: [f32; 3], ddx: [f32; 3], ddy: [f32; 3], scale: [f32; 3]) -> f32 {
    let (dx, dy) = if dim == TexDim::Cube {
        let (_, s0, t0) = cube_face(c[0], c[1], c[2]);
        let (_, sx, tx) = cube_face(c[0] + ddx[0], c[1] + ddx[1], c[2] + ddx[2]);
        let (_, sy, ty) = cube_face(c[0] + ddy[0], c[1] + ddy[1], c[2] + ddy[2]);
        ([sx - s0, tx - t0, 0.0], [sy - s0, ty - t0, 0.0])
    } else {
        (ddx, ddy)
    };
    let used = match dim {
        TexDim::D1 => 1,
        TexDim::D2 | TexDim::Rect | TexDim::Cube => 2,
        TexDim::D3 => 3,
    };
    let mut sx = [0.0; 3];
    let mut sy = [0.0; 3];
    for k in 0..used {
        sx[k] = dx[k] * scale[k];
        sy[k] = dy[k] * scale[k];
    }
    lod_from_derivatives(sx, sy)
}

/// The level of detail of one lane at raw coordinates `c`: from `lod`, plus the texture's
/// bias, clamped to [MIN_LOD, MAX_LOD] (GL 2.1 section 3.8.8).
fn lane_lambda(bt: &BoundTexture, dim: TexDim, c: [f32; 3], lod: LodInput) -> f32 {
    let st = &bt.state;
    let levels = bt.texture.levels();
    let base = &levels[(st.base_level as usize).min(levels.len() - 1)];
    let scale = if dim == TexDim::Rect {
        [1.0, 1.0, 1.0]
    } else {
        [base.width as f32, base.height as f32, base.depth as f32]
    };
    let lambda = match lod {
        LodInput::Implicit { ddx, ddy } => implicit_lambda(dim, c, ddx, ddy, scale),
        LodInput::Bias { ddx, ddy, bias } => implicit_lambda(dim, c, ddx, ddy, scale) + bias,
        LodInput::Explicit(l) => l,
    };
    (lambda + st.lod_bias).clamp(st.min_lod, st.max_lod)
}

/// Samples one lane: coordinates (unused ones 0), the depth reference of a shadow lookup, and
/// the LOD input (derivatives of the raw coordinates, or an explicit level).
pub(crate) fn sample_one(
    dim: TexDim,
    shadow: bool,
    bound: Option<&BoundTexture>,
    c: [f32; 3],
    shadow_ref: Option<f32>,
    lod: LodInput,
) -> [f32; 4] {
    let Some(bt) = bound.filter(|b| b.complete) else {
        return [0.0, 0.0, 0.0, 1.0];
    };
    let st = &bt.state;
    let lam = lane_lambda(bt, dim, c, lod);
    let (coords, layer) = if dim == TexDim::Cube {
        let (f, s, t) = cube_face(c[0], c[1], c[2]);
        ([s, t, 0.0], f as i64)
    } else {
        (c, 0)
    };
    let cmp = match (shadow, st.compare, shadow_ref) {
        (true, Some(f), Some(r)) => Some((f, r.clamp(0.0, 1.0))),
        _ => None,
    };
    let t = sample_lane(bt, dim, coords, layer, lam, cmp);
    if bt.texture.is_depth() {
        let d = t[0];
        match st.depth_mode {
            DepthMode::Luminance => [d, d, d, 1.0],
            DepthMode::Intensity => [d, d, d, d],
            DepthMode::Alpha => [0.0, 0.0, 0.0, d],
        }
    } else {
        t
    }
}

/// `k / 255` for every byte `k` (exactly `k as f32 / 255.0`): the unorm8 conversion of the
/// texel fetch without a division per channel; the engine's texture upload uses it too.
pub static UNORM8: [f32; 256] = {
    let mut t = [0.0f32; 256];
    let mut i = 0;
    while i < 256 {
        t[i] = i as f32 / 255.0;
        i += 1;
    }
    t
};

/// [`floor`] in float arithmetic only, so that a loop over lanes vectorises: adding and
/// subtracting 2^23 (with the sign of `x`) rounds a float below 2^23 in magnitude to the
/// nearest integer exactly, and the nearer integer is the floor unless it is above `x`. The
/// same value as [`floor`] for every input, signed zeros, infinities and NaN included.
#[inline]
fn floor_select(x: f32) -> f32 {
    let m = 8_388_608.0f32.copysign(x);
    let r = (x + m) - m;
    let f = if r > x { r - 1.0 } else { r };
    let f = if f == 0.0 { f.copysign(x) } else { f };
    if x.abs() < 8_388_608.0 {
        f
    } else {
        x
    }
}

/// The wrap modes [`bilinear8_rgba8`] handles itself.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Axis2 {
    Repeat,
    ClampToEdge,
}

impl Axis2 {
    fn of(w: Wrap) -> Option<Axis2> {
        match w {
            Wrap::Repeat => Some(Axis2::Repeat),
            Wrap::ClampToEdge => Some(Axis2::ClampToEdge),
            _ => None,
        }
    }

    /// [`axis`] for LINEAR filtering of normalised coordinates of 8 lanes, specialised to the
    /// mode and without branches or integer conversions so that it vectorises: the same
    /// arithmetic lane by lane, so the same texels and weights. The texel indices come back
    /// as floats holding integers in `[0, n - 1]` (0 and weight 0 for a non-finite
    /// coordinate); `f32::clamp` is spelled as its two comparisons, which keep NaN as it does.
    // Always inlined, so that inside `bilinear8_rgba8_avx2` the lane loops compile to AVX2.
    #[inline(always)]
    fn linear8(self, s: &[f32; 8], n: u32) -> ([f32; 8], [f32; 8], [f32; 8]) {
        let nf = n as f32;
        let (lo, hi) = (0.5 / nf, 1.0 - 0.5 / nf);
        let mut u = [0.0f32; 8];
        match self {
            Axis2::Repeat => {
                for l in 0..8 {
                    u[l] = (s[l] - floor_select(s[l])) * nf;
                }
            }
            Axis2::ClampToEdge => {
                for l in 0..8 {
                    let c = if s[l] < lo { lo } else { s[l] };
                    u[l] = if c > hi { hi } else { c } * nf;
                }
            }
        }
        // Texture sizes are far below 2^24, so these integers are exact in f32.
        let last = nf - 1.0;
        let (mut a, mut b, mut w) = ([0.0f32; 8], [0.0f32; 8], [0.0f32; 8]);
        for l in 0..8 {
            let finite = u[l].is_finite();
            let v = u[l] - 0.5;
            let f = floor_select(v);
            let (i0, i1) = match self {
                Axis2::Repeat => (
                    if f < 0.0 { last } else { f },
                    if f >= last { 0.0 } else { f + 1.0 },
                ),
                Axis2::ClampToEdge => (f.max(0.0).min(last), (f + 1.0).max(0.0).min(last)),
            };
            a[l] = if finite { i0 } else { 0.0 };
            b[l] = if finite { i1 } else { 0.0 };
            w[l] = if finite { v - f } else { 0.0 };
        }
        (a, b, w)
    }
}

/// Bilinear lookup of a 2D RGBA8 level with REPEAT or CLAMP_TO_EDGE wrapping for the lanes
/// set in `lanes` (the others are left alone): what [`filter_level`] computes for them, bit
/// for bit, without its dispatch on dimension, wrap mode and texel format. The texel
/// coordinates of all 8 lanes come at once ([`Axis2::linear8`]), then per lane the four
/// texels are converted and weighted four channels at a time, in `filter_level`'s order;
/// it skips zero weights, but adding their `+0` products changes no bit, as the sum starts
/// at `+0` and every product is non-negative.
fn bilinear8_rgba8(
    img: &Image,
    texels: &[[u8; 4]],
    (ws, wt): (Axis2, Axis2),
    (s, t): (&[f32; 8], &[f32; 8]),
    lanes: u32,
    out: &mut [[f32; 8]; 4],
) {
    use std::arch::x86_64::*;
    let (x0, x1, ax) = ws.linear8(s, img.width);
    let (y0, y1, ay) = wt.linear8(t, img.height);
    let w = img.width as usize;
    for l in (0..8).filter(|&l| lanes & (1 << l) != 0) {
        let mut a = [0.0f32; 4];
        // SAFETY: SSE2 is part of x86-64, the only target of this crate; `a` has room for the
        // four floats `_mm_storeu_ps` writes, with no alignment requirement.
        unsafe {
            let zero = _mm_setzero_si128();
            let mut acc = _mm_setzero_ps();
            for (y, wy) in [(y0[l], 1.0 - ay[l]), (y1[l], ay[l])] {
                for (x, wx) in [(x0[l], 1.0 - ax[l]), (x1[l], ax[l])] {
                    let i = y as usize * w + x as usize;
                    let tx = texels.get(i).copied().unwrap_or([0; 4]);
                    // The four channels at once: bytes to i32 to f32, then k / 255 by a
                    // correctly rounded division, which is exactly UNORM8[k].
                    let bytes = _mm_cvtsi32_si128(i32::from_le_bytes(tx));
                    let ints = _mm_unpacklo_epi16(_mm_unpacklo_epi8(bytes, zero), zero);
                    let c = _mm_div_ps(_mm_cvtepi32_ps(ints), _mm_set1_ps(255.0));
                    acc = _mm_add_ps(acc, _mm_mul_ps(_mm_set1_ps(wx * wy), c));
                }
            }
            _mm_storeu_ps(a.as_mut_ptr(), acc);
        }
        for k in 0..4 {
            out[k][l] = a[k];
        }
    }
}

/// Whether [`bilinear8_rgba8_avx2`] may run: the CPU has AVX2 and `TESSERA_CPU=baseline` does
/// not force the SSE2 path (both give the same bits; CI runs the suites on each).
fn avx2_sampling() -> bool {
    static AVX2: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *AVX2.get_or_init(|| {
        std::arch::is_x86_feature_detected!("avx2") && !crate::isa::baseline_forced()
    })
}

/// [`bilinear8_rgba8`] with the 8 lanes in 256-bit registers: each of the four taps is one
/// gather of 8 texels, its channels are converted and divided by 255 eight at a time, and the
/// weighted sum runs in the same order with the same roundings (multiply, then add; no FMA),
/// so the result is the same bit for bit. Lanes outside `lanes` keep their values in `out`.
///
/// # Safety
/// The CPU must have AVX2, and `texels` must hold `img.width * img.height` texels (the texel
/// coordinates [`Axis2::linear8`] returns are inside the level, so every gathered index is).
#[target_feature(enable = "avx2")]
unsafe fn bilinear8_rgba8_avx2(
    img: &Image,
    texels: &[[u8; 4]],
    (ws, wt): (Axis2, Axis2),
    (s, t): (&[f32; 8], &[f32; 8]),
    lanes: u32,
    out: &mut [[f32; 8]; 4],
) {
    use std::arch::x86_64::*;
    let (x0, x1, ax) = ws.linear8(s, img.width);
    let (y0, y1, ay) = wt.linear8(t, img.height);
    // SAFETY: AVX2 is present (the caller's contract); every load and store below is an
    // unaligned access of exactly 8 floats inside the arrays named, and every gathered index
    // is `y * width + x` with x and y inside the level, so below `texels.len()`.
    unsafe {
        let load = |a: &[f32; 8]| _mm256_loadu_ps(a.as_ptr());
        let (x0, x1, ax) = (load(&x0), load(&x1), load(&ax));
        let (y0, y1, ay) = (load(&y0), load(&y1), load(&ay));
        let one = _mm256_set1_ps(1.0);
        let width = _mm256_set1_epi32(img.width as i32);
        let row = |y: __m256| _mm256_mullo_epi32(_mm256_cvttps_epi32(y), width);
        let (r0, r1) = (row(y0), row(y1));
        let (c0, c1) = (_mm256_cvttps_epi32(x0), _mm256_cvttps_epi32(x1));
        let byte = _mm256_set1_epi32(0xff);
        let scale = _mm256_set1_ps(255.0);
        let base = texels.as_ptr().cast::<i32>();
        let mut acc = [_mm256_setzero_ps(); 4];
        for (r, wy) in [(r0, _mm256_sub_ps(one, ay)), (r1, ay)] {
            for (c, wx) in [(c0, _mm256_sub_ps(one, ax)), (c1, ax)] {
                let texel = _mm256_i32gather_epi32::<4>(base, _mm256_add_epi32(r, c));
                let w = _mm256_mul_ps(wx, wy);
                let channel = |k: i32| {
                    let v =
                        _mm256_and_si256(_mm256_srlv_epi32(texel, _mm256_set1_epi32(8 * k)), byte);
                    _mm256_div_ps(_mm256_cvtepi32_ps(v), scale)
                };
                for (k, a) in acc.iter_mut().enumerate() {
                    *a = _mm256_add_ps(*a, _mm256_mul_ps(w, channel(k as i32)));
                }
            }
        }
        let bit = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
        let keep = _mm256_castsi256_ps(_mm256_cmpeq_epi32(
            _mm256_and_si256(_mm256_set1_epi32(lanes as i32), bit),
            bit,
        ));
        for (o, a) in out.iter_mut().zip(acc) {
            let old = _mm256_loadu_ps(o.as_ptr());
            _mm256_storeu_ps(o.as_mut_ptr(), _mm256_blendv_ps(old, a, keep));
        }
    }
}

/// [`bilinear8_rgba8`] on the widest path this CPU runs ([`bilinear8_rgba8_avx2`] or the
/// SSE2 one).
fn bilinear8_rgba8_best(
    img: &Image,
    texels: &[[u8; 4]],
    wrap: (Axis2, Axis2),
    st: (&[f32; 8], &[f32; 8]),
    lanes: u32,
    out: &mut [[f32; 8]; 4],
) {
    if avx2_sampling() && texels.len() >= img.width as usize * img.height as usize {
        // SAFETY: AVX2 was detected, and the level holds its width x height texels.
        unsafe { bilinear8_rgba8_avx2(img, texels, wrap, st, lanes, out) }
    } else {
        bilinear8_rgba8(img, texels, wrap, st, lanes, out)
    }
}

/// How [`sample8`] serves one sampler-table entry, decided once per draw from the bound
/// texture and its state (per block it would be the same answer every time).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Path {
    /// Derivatives, LOD and GL's full level selection per lane.
    General,
    /// No level of detail can change the lookup: a complete colour texture (not cube, not
    /// shadow) whose minification filter reads only the base level with the same texel
    /// filter as magnification, so both sides of GL's switch-over point (section 3.8.9)
    /// sample the base level alike; `linear` is that filter.
    LodFree {
        /// LINEAR (else NEAREST).
        linear: bool,
    },
    /// [`Path::LodFree`] with LINEAR filtering of a 2D RGBA8 base level wrapped with these
    /// modes along s and t: [`bilinear8_rgba8`].
    Bilinear8(Axis2, Axis2),
    /// The `fixed_filter` knob's [`Path::Bilinear8`]: [`fixed::bilinear8_fixed`].
    Fixed8Bilinear(Axis2, Axis2),
    /// The `fixed_filter` knob on a complete 2D RGBA8 colour texture with any filters whose
    /// wrap modes along s and t never read the border: GL's level of detail per lane, then
    /// [`fixed::sample_lane8`]; or, when the level of detail cannot change the lookup (as
    /// for [`Path::LodFree`]), the base level's LINEAR filter per lane at once.
    Fixed8 {
        /// No level of detail needed.
        lod_free: bool,
    },
}

/// The path of an entry of dimension `dim` (a shadow sampler when `shadow`) bound to `bound`;
/// `fixed_filter` is the knob of that name (filter unorm8 textures in fixed point).
pub(crate) fn path(
    bound: Option<&BoundTexture>,
    dim: TexDim,
    shadow: bool,
    fixed_filter: bool,
) -> Path {
    let Some(bt) = bound else {
        return Path::General;
    };
    let st = &bt.state;
    let linear = st.mag_filter == Filter::Linear;
    let same = matches!(
        (st.min_filter, linear),
        (Filter::Nearest, false) | (Filter::Linear, true)
    );
    let colour = bt.complete && !shadow && dim != TexDim::Cube && !bt.texture.is_depth();
    let levels = bt.texture.levels();
    let base = &levels[(st.base_level as usize).min(levels.len() - 1)];
    let rgba8_2d = dim == TexDim::D2 && matches!(base.data, TexelData::Rgba8(_));
    let (ws, wt) = (Axis2::of(st.wrap[0]), Axis2::of(st.wrap[1]));
    if fixed_filter && colour && rgba8_2d && fixed::size_ok(base) {
        if let (true, true, Some(ws), Some(wt)) = (same, linear, ws, wt) {
            return Path::Fixed8Bilinear(ws, wt);
        }
        // NEAREST without mipmaps is exact in float already (and cheaper on its own path).
        let nearest_only = same && !linear;
        if !nearest_only && fixed::wrap_ok(st.wrap[0]) && fixed::wrap_ok(st.wrap[1]) {
            return Path::Fixed8 { lod_free: same };
        }
    }
    if !(colour && same) {
        return Path::General;
    }
    match (rgba8_2d, linear, ws, wt) {
        (true, true, Some(ws), Some(wt)) => Path::Bilinear8(ws, wt),
        _ => Path::LodFree { linear },
    }
}

/// Samples 8 lanes (see `SamplerTable::sample`). Implicit-LOD derivatives are the coarse
/// quad derivatives of `docs/kernel-abi.md` (dFdx per row, dFdy per column of each 2x2 quad),
/// exactly what the reference interpreter hands its sampler.
pub(crate) fn sample8(
    e: &Entry,
    comps: &[[f32; 8]],
    lod: Lod,
    lanes: u32,
    out: &mut [[f32; 8]; 4],
) {
    let (dim, shadow, bound, path) = (e.dim, e.shadow, e.bound.as_ref(), e.path);
    let wanted = |l: usize| lanes & (1 << l) != 0;
    let n = dim.coords();
    let extra = n + shadow as usize;
    let comp = |k: usize, l: usize| comps.get(k).map_or(0.0, |c| c[l]);
    let coord = |l: usize| {
        let mut c = [0.0f32; 3];
        for (k, x) in c.iter_mut().enumerate().take(n) {
            *x = comp(k, l);
        }
        c
    };
    let lod_free = match path {
        Path::General | Path::Fixed8 { lod_free: false } => None,
        Path::LodFree { linear } => Some(linear),
        Path::Bilinear8(..) | Path::Fixed8Bilinear(..) | Path::Fixed8 { lod_free: true } => {
            Some(true)
        }
    };
    if let (Some(linear), Some(bt)) = (lod_free, bound) {
        // The level of detail cannot change the result: skip the derivatives, the
        // logarithm and the per-lane dispatch (they were a third of a textured frame).
        let st = &bt.state;
        let levels = bt.texture.levels();
        let img = &levels[(st.base_level as usize).min(levels.len() - 1)];
        if let (TexelData::Rgba8(texels), [s, t, ..]) = (&img.data, comps) {
            match path {
                Path::Bilinear8(ws, wt) => {
                    bilinear8_rgba8_best(img, texels, (ws, wt), (s, t), lanes, out);
                    return;
                }
                Path::Fixed8Bilinear(ws, wt) => {
                    fixed::bilinear8_fixed_best(img, texels, (ws, wt), (s, t), lanes, out);
                    return;
                }
                Path::Fixed8 { .. } => {
                    for l in (0..8).filter(|&l| wanted(l)) {
                        let v = fixed::filter_level8(img, texels, st, s[l], t[l], true);
                        for k in 0..4 {
                            out[k][l] = UNORM8[v[k] as usize];
                        }
                    }
                    return;
                }
                _ => {}
            }
        }
        for l in (0..8).filter(|&l| wanted(l)) {
            let t = filter_level(img, dim, st, coord(l), 0, linear, None);
            for k in 0..4 {
                out[k][l] = t[k];
            }
        }
        return;
    }
    for l in (0..8).filter(|&l| wanted(l)) {
        let c = coord(l);
        let left = (l & 4) | (l & 2);
        let col = l & 3;
        let deriv = || {
            let (a, b, lo, hi) = (coord(left), coord(left + 1), coord(col), coord(col + 4));
            (
                [0, 1, 2].map(|k| b[k] - a[k]),
                [0, 1, 2].map(|k| hi[k] - lo[k]),
            )
        };
        let extra_v = comp(extra, l);
        let li = match lod {
            Lod::Implicit => {
                let (ddx, ddy) = deriv();
                LodInput::Implicit { ddx, ddy }
            }
            Lod::Bias => {
                let (ddx, ddy) = deriv();
                LodInput::Bias {
                    ddx,
                    ddy,
                    bias: extra_v,
                }
            }
            Lod::Explicit => LodInput::Explicit(extra_v),
            Lod::Grad => LodInput::Implicit {
                ddx: [0, 1, 2].map(|k| if k < n { comp(extra + k, l) } else { 0.0 }),
                ddy: [0, 1, 2].map(|k| if k < n { comp(extra + n + k, l) } else { 0.0 }),
            },
        };
        let t = match (path, bound) {
            (Path::Fixed8 { .. }, Some(bt)) => fixed::sample_lane8(bt, c, li),
            _ => {
                let r = if shadow { Some(comp(n, l)) } else { None };
                sample_one(dim, shadow, bound, c, r, li)
            }
        };
        for k in 0..4 {
            out[k][l] = t[k];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The vectorisable floor is the scalar one, bit for bit, around every power of two (where
    /// the rounding trick could go wrong), at halves, signed zeros, subnormals and non-finite
    /// values.
    #[test]
    fn floor_select_is_floor() {
        let mut xs = vec![
            0.0f32, -0.0, 0.5, -0.5, 1.5, -1.5, 1e-45, -1e-45, 1e-38, -1e-38,
        ];
        xs.extend([
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::NAN,
            f32::MAX,
            f32::MIN,
        ]);
        for e in -30..40 {
            let p = 2f32.powi(e);
            for x in [p, p.next_up(), p.next_down(), p + 0.5, p - 0.5, p * 1.5] {
                xs.extend([x, -x]);
            }
        }
        for x in xs {
            assert_eq!(
                floor_select(x).to_bits(),
                floor(x).to_bits(),
                "floor({x:e})"
            );
        }
    }

    /// The specialised 8-lane bilinear path gives what the general `filter_level` gives, bit
    /// for bit, in every lane, for both of its wrap modes, odd and power-of-two sizes, and
    /// coordinates from inside the texture to far outside it (integers, halves, huge values).
    #[test]
    fn bilinear8_rgba8_is_filter_level() {
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            seed
        };
        for (w, h) in [(1, 1), (2, 2), (5, 3), (64, 32)] {
            let texels: Vec<[u8; 4]> = (0..w * h)
                .map(|_| next().to_le_bytes()[..4].try_into().unwrap_or([0; 4]))
                .collect();
            let img = Image {
                width: w,
                height: h,
                depth: 1,
                data: TexelData::Rgba8(texels.clone()),
            };
            for wrap in [Axis2::Repeat, Axis2::ClampToEdge] {
                let st = SamplerState {
                    wrap: [match wrap {
                        Axis2::Repeat => Wrap::Repeat,
                        Axis2::ClampToEdge => Wrap::ClampToEdge,
                    }; 3],
                    min_filter: Filter::Linear,
                    ..SamplerState::default()
                };
                let mut coords = vec![0.0f32, 1.0, -1.0, 0.5, 1e10, -1e10, 1e30, f32::NAN];
                coords.extend((0..400).map(|_| (next() as i64 as f64 / 2f64.powi(60)) as f32));
                for &s in &coords {
                    for &t in coords.iter().step_by(7) {
                        // The lookup in a lane chosen by the coordinates, the other lanes
                        // on other coordinates.
                        let lane = (s.to_bits() ^ t.to_bits()) as usize % 8;
                        let mut ss = [0.25, 1e30, -3.5, f32::NAN, 0.0, -0.0, 7.75, 1e-30];
                        let mut ts = ss;
                        ts.reverse();
                        (ss[lane], ts[lane]) = (s, t);
                        let mut out = [[-1.0; 8]; 4];
                        bilinear8_rgba8(&img, &texels, (wrap, wrap), (&ss, &ts), 0xff, &mut out);
                        if std::arch::is_x86_feature_detected!("avx2") {
                            // Half the lanes asked for: the others must keep their values.
                            let mut wide = [[-2.0; 8]; 4];
                            // SAFETY: AVX2 is present and the level holds w x h texels.
                            unsafe {
                                bilinear8_rgba8_avx2(
                                    &img,
                                    &texels,
                                    (wrap, wrap),
                                    (&ss, &ts),
                                    0x5a,
                                    &mut wide,
                                )
                            };
                            for l in 0..8 {
                                for k in 0..4 {
                                    let want = if 0x5a & (1 << l) != 0 {
                                        out[k][l]
                                    } else {
                                        -2.0
                                    };
                                    assert_eq!(
                                        wide[k][l].to_bits(),
                                        want.to_bits(),
                                        "AVX2, {w}x{h} {wrap:?} at ({}, {}) lane {l}",
                                        ss[l],
                                        ts[l]
                                    );
                                }
                            }
                        }
                        for l in 0..8 {
                            let want = filter_level(
                                &img,
                                TexDim::D2,
                                &st,
                                [ss[l], ts[l], 0.0],
                                0,
                                true,
                                None,
                            );
                            let got = [0, 1, 2, 3].map(|k| out[k][l]);
                            assert_eq!(
                                got.map(f32::to_bits),
                                want.map(f32::to_bits),
                                "8 lanes, {w}x{h} {wrap:?} at ({}, {}) in lane {l}",
                                ss[l],
                                ts[l]
                            );
                        }
                    }
                }
            }
        }
    }
}
