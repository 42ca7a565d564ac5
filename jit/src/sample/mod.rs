//! Textures and sampling: texture storage, GL 2.1 sampler state, the per-draw sampler table
//! that `KernelEnv::samplers` points to, and the entry point JIT code calls once per 8 lanes.
//!
//! The same Rust code serves the JIT and any other caller (the reference interpreter's
//! sampler), so both sample identically. Filtering follows GL 2.1 section 3.8.8: the scale
//! factor rho is the larger of the lengths of the texel-space derivative vectors along x and
//! y, `lambda = log2(rho) + bias`, clamped to [MIN_LOD, MAX_LOD]; minification vs.
//! magnification with the `c` switch-over point; the four mipmap filters; wrap modes REPEAT,
//! CLAMP (clamp to [0,1], so LINEAR blends in the border), CLAMP_TO_EDGE, CLAMP_TO_BORDER and
//! MIRRORED_REPEAT; cube faces by table 3.21; depth comparison and DEPTH_TEXTURE_MODE.
//!
//! Derivatives are taken per 2x2 quad of the 4x2 block (lanes {0,1,4,5} and {2,3,6,7}), as
//! the kernel ABI defines them, so a quad shares one base LOD; a per-lane shader bias is
//! added to it.

mod filter;

use std::arch::x86_64::__m128;
use std::sync::Arc;

use tessera_glsl::ir::TexDim;

pub use filter::{
    lod_from_derivatives, CompareFunc, DepthMode, Filter, SamplerState, Wrap, UNORM8,
};

/// Name under which the JIT imports [`sample_entry`].
pub(crate) const SAMPLE_SYMBOL: &str = "tessera_sample";
/// LOD from the quad's derivatives (fragment stage).
pub(crate) const LOD_IMPLICIT: u32 = 0;
/// Derivatives plus a per-lane bias (fragment stage).
pub(crate) const LOD_BIAS: u32 = 1;
/// A per-lane explicit level (the `*Lod` functions, and level 0 in the vertex stage).
pub(crate) const LOD_EXPLICIT: u32 = 2;
/// Per-lane derivatives after the coordinates and shadow reference (`*GradARB`): d/dx of
/// each coordinate, then d/dy; only through [`sample_block_entry`].
pub(crate) const LOD_GRAD: u32 = 3;
/// Name under which the JIT imports [`sample_block_entry`].
pub(crate) const SAMPLE_BLOCK_SYMBOL: &str = "tessera_sample_block";
/// The most operands a lookup has: 3 coordinates, a reference, 3 + 3 derivatives.
const MAX_OPERANDS: usize = 10;

/// Packs a sampler-table index and an LOD mode into the entry point's `desc` argument; the
/// kernel may add [`SKIP_LANES_SHIFT`] bits at run time.
pub(crate) fn descriptor(index: u32, mode: u32) -> u32 {
    (index & 0xffff) | (mode << 24)
}

/// Bits 16-23 of `desc`: lanes whose lookups nothing can observe (see
/// [`SamplerTable::sample_lanes`]), which the sampler skips.
pub(crate) const SKIP_LANES_SHIFT: u32 = 16;

/// Texture targets.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TexTarget {
    /// `GL_TEXTURE_1D`.
    D1,
    /// `GL_TEXTURE_2D`.
    D2,
    /// `GL_TEXTURE_3D`.
    D3,
    /// `GL_TEXTURE_CUBE_MAP`: six layers per level, in the order +X, -X, +Y, -Y, +Z, -Z.
    Cube,
    /// `GL_TEXTURE_RECTANGLE_ARB`: unnormalised coordinates, one level.
    Rect,
}

impl TexTarget {
    /// The target a sampler of dimensionality `dim` reads.
    pub fn of(dim: TexDim) -> Self {
        match dim {
            TexDim::D1 => TexTarget::D1,
            TexDim::D2 => TexTarget::D2,
            TexDim::D3 => TexTarget::D3,
            TexDim::Cube => TexTarget::Cube,
            TexDim::Rect => TexTarget::Rect,
        }
    }
}

/// Texel storage of one image.
#[derive(Clone, Debug, PartialEq)]
pub enum TexelData {
    /// RGBA, 32-bit float per channel.
    Rgba32F(Vec<[f32; 4]>),
    /// RGBA, 8-bit unsigned normalised per channel.
    Rgba8(Vec<[u8; 4]>),
    /// Depth component in [0, 1] (a depth texture).
    Depth(Vec<f32>),
}

impl TexelData {
    fn len(&self) -> usize {
        match self {
            TexelData::Rgba32F(v) => v.len(),
            TexelData::Rgba8(v) => v.len(),
            TexelData::Depth(v) => v.len(),
        }
    }

    fn same_format(&self, o: &TexelData) -> bool {
        std::mem::discriminant(self) == std::mem::discriminant(o)
    }
}

/// One mipmap level: `width * height * depth` texels, x fastest, then y, then the layer (z
/// slice, or cube face).
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    /// Width in texels.
    pub width: u32,
    /// Height (1 for 1D).
    pub height: u32,
    /// Depth (1 for 1D/2D/rect, 6 faces for cube maps).
    pub depth: u32,
    /// The texels.
    pub data: TexelData,
}

/// Why a texture could not be created.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum TextureError {
    /// A level's texel count is not `width * height * depth`.
    SizeMismatch {
        /// The level.
        level: usize,
    },
    /// Levels mix storage formats.
    MixedFormats,
    /// No levels, a zero dimension, or a shape the target does not allow.
    BadShape(&'static str),
}

impl std::fmt::Display for TextureError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            TextureError::SizeMismatch { level } => {
                write!(f, "level {level}: texel count does not match its size")
            }
            TextureError::MixedFormats => f.write_str("levels have different formats"),
            TextureError::BadShape(s) => f.write_str(s),
        }
    }
}

impl std::error::Error for TextureError {}

/// A texture object's images.
#[derive(Clone, Debug, PartialEq)]
pub struct Texture {
    target: TexTarget,
    levels: Vec<Image>,
}

impl Texture {
    /// A texture with the given levels (level 0 first).
    pub fn new(target: TexTarget, levels: Vec<Image>) -> Result<Self, TextureError> {
        let first = levels
            .first()
            .ok_or(TextureError::BadShape("a texture needs at least one level"))?;
        for (i, l) in levels.iter().enumerate() {
            if l.width == 0 || l.height == 0 || l.depth == 0 {
                return Err(TextureError::BadShape("zero-sized level"));
            }
            let n = l.width as u64 * l.height as u64 * l.depth as u64;
            if n != l.data.len() as u64 {
                return Err(TextureError::SizeMismatch { level: i });
            }
            if !l.data.same_format(&first.data) {
                return Err(TextureError::MixedFormats);
            }
            let ok = match target {
                TexTarget::D1 => l.height == 1 && l.depth == 1,
                TexTarget::D2 | TexTarget::Rect => l.depth == 1,
                TexTarget::D3 => true,
                TexTarget::Cube => l.depth == 6 && l.width == l.height,
            };
            if !ok {
                return Err(TextureError::BadShape(
                    "level shape does not fit the target",
                ));
            }
        }
        Ok(Texture { target, levels })
    }

    /// The target.
    pub fn target(&self) -> TexTarget {
        self.target
    }

    /// The levels.
    pub fn levels(&self) -> &[Image] {
        &self.levels
    }

    /// Whether this is a depth texture.
    pub fn is_depth(&self) -> bool {
        matches!(self.levels[0].data, TexelData::Depth(_))
    }
}

/// A texture with the sampler state it is sampled with.
#[derive(Clone, Debug)]
pub struct BoundTexture {
    texture: Arc<Texture>,
    state: SamplerState,
    /// GL's completeness rule for this state: sampling an incomplete texture returns
    /// (0, 0, 0, 1).
    complete: bool,
    /// Last level the mipmap filters may use (`q` in GL 2.1 section 3.8.8).
    max_level: usize,
}

impl BoundTexture {
    /// Binds `texture` with `state`, checking completeness (mipmap chain sizes from
    /// BASE_LEVEL to MAX_LEVEL when the minification filter uses mipmaps).
    pub fn new(texture: Arc<Texture>, state: SamplerState) -> Self {
        let base = state.base_level as usize;
        let levels = texture.levels();
        let mut complete = base < levels.len();
        let mut max_level = base;
        if complete && state.min_filter.uses_mipmaps() && state.max_level < state.base_level {
            // GL: BASE_LEVEL above MAX_LEVEL makes a mipmapped texture incomplete.
            complete = false;
        } else if complete && state.min_filter.uses_mipmaps() && texture.target != TexTarget::Rect {
            let b = &levels[base];
            let mut want = (b.width, b.height, b.depth);
            let top = (state.max_level as usize).min(levels.len() - 1);
            let mut l = base;
            loop {
                let img = &levels[l];
                if (img.width, img.height, img.depth) != want {
                    complete = false;
                    break;
                }
                max_level = l;
                if want.0 == 1 && want.1 == 1 && (want.2 == 1 || texture.target != TexTarget::D3) {
                    break;
                }
                if l == top {
                    // GL: the chain must reach 1x1 unless MAX_LEVEL stops it.
                    if (state.max_level as usize) >= levels.len() {
                        complete = false;
                    }
                    break;
                }
                l += 1;
                want = (
                    (want.0 / 2).max(1),
                    (want.1 / 2).max(1),
                    if texture.target == TexTarget::D3 {
                        (want.2 / 2).max(1)
                    } else {
                        want.2
                    },
                );
            }
        }
        BoundTexture {
            texture,
            state,
            complete,
            max_level,
        }
    }

    /// Whether GL would consider the texture complete for its state.
    pub fn is_complete(&self) -> bool {
        self.complete
    }

    /// Whether the level of detail cannot change what a lookup returns: no mipmaps in the
    /// filter and the same filter for minification and magnification (the LOD then chooses
    /// nothing). Coarse shading (`Knobs::coarse_shading`) doubles implicit LODs' derivatives
    /// and is exact in the LOD only for such textures.
    pub fn lod_independent(&self) -> bool {
        !self.state.min_filter.uses_mipmaps() && self.state.min_filter == self.state.mag_filter
    }
}

/// A sampler the compiled program uses, in sampler-table order.
#[derive(Clone, Debug, PartialEq)]
pub struct SamplerUse {
    /// The stage whose module declares it.
    pub stage: tessera_glsl::Stage,
    /// GL name of the sampler uniform.
    pub name: String,
    /// Uniform entry (of `Program::uniforms`) holding the texture unit.
    pub unit_entry: u32,
    /// Element of that entry.
    pub element: u32,
    /// Dimensionality.
    pub dim: TexDim,
    /// Depth-comparison sampler.
    pub shadow: bool,
}

/// One sampler-table entry.
#[derive(Clone, Debug)]
struct Entry {
    dim: TexDim,
    shadow: bool,
    bound: Option<BoundTexture>,
    path: filter::Path,
}

/// The per-draw sampler table: one entry per [`SamplerUse`] of the program. The engine
/// builds it before a draw and passes its address (`SamplerTable::as_ptr`) in
/// `KernelEnv::samplers`.
#[derive(Clone, Debug)]
pub struct SamplerTable {
    entries: Vec<Entry>,
}

impl SamplerTable {
    /// Builds the table for `uses` (from `CompiledProgram::samplers`), asking `bind` for the
    /// texture and state of each; `None` (no texture, or one of another target) samples as
    /// (0, 0, 0, 1).
    pub fn new(
        uses: &[SamplerUse],
        mut bind: impl FnMut(&SamplerUse) -> Option<BoundTexture>,
    ) -> Self {
        let entries = uses
            .iter()
            .map(|u| {
                let bound = bind(u).filter(|b| b.texture.target == TexTarget::of(u.dim));
                Entry {
                    dim: u.dim,
                    shadow: u.shadow,
                    path: filter::path(bound.as_ref(), u.dim, u.shadow, false),
                    bound,
                }
            })
            .collect();
        SamplerTable { entries }
    }

    /// The table with the `fixed_filter` knob set to `on` (it starts off): the kernels then
    /// filter complete 2D RGBA8 colour textures whose wrap modes never read the border in
    /// 8-bit fixed point, as llvmpipe does, within 2/255 of the float filter bilinearly and
    /// 3/255 trilinearly (module `filter::fixed`); the interpreter's view
    /// ([`Self::for_stage`]) stays exact. Off, every lookup is the spec-exact float one.
    pub fn with_fixed_filter(mut self, on: bool) -> Self {
        for e in &mut self.entries {
            e.path = filter::path(e.bound.as_ref(), e.dim, e.shadow, on);
        }
        self
    }

    /// The pointer to put in `KernelEnv::samplers`; valid while the table lives.
    pub fn as_ptr(&self) -> *const std::ffi::c_void {
        self as *const Self as *const std::ffi::c_void
    }

    /// Samples 8 lanes of entry `index` (what the kernels call). `comps` holds the coordinates (`dim.coords()` of
    /// them), then the shadow reference for shadow samplers, then the bias or explicit LOD, or
    /// for [`Lod::Grad`] the d/dx then the d/dy of each coordinate; `lod` says how the level
    /// of detail is chosen. With [`Lod::Implicit`]/[`Lod::Bias`] the
    /// lanes must be a 4x2 block in kernel-ABI order. Returns RGBA per lane.
    pub fn sample(&self, index: usize, comps: &[[f32; 8]], lod: Lod) -> [[f32; 8]; 4] {
        self.sample_lanes(index, comps, lod, 0xff)
    }

    /// [`Self::sample`] for the lanes set in `lanes` only (bit `l` = lane `l`); the other
    /// lanes read 0. The kernels leave out the lanes nothing can observe: pixels the primitive
    /// does not cover, unless the program takes derivatives of texture results
    /// ([`tessera_glsl::analysis::helpers_observe_textures`]), and then whole 2x2 quads that cover no
    /// pixel. The coordinates of every lane are still read for implicit levels of detail.
    pub fn sample_lanes(
        &self,
        index: usize,
        comps: &[[f32; 8]],
        lod: Lod,
        lanes: u32,
    ) -> [[f32; 8]; 4] {
        let mut out = [[0.0; 8]; 4];
        let Some(e) = self.entries.get(index) else {
            out[3] = [1.0; 8];
            return out;
        };
        filter::sample8(e, comps, lod, lanes, &mut out);
        out
    }

    /// The reference interpreter's view of this table for one stage of the program: its
    /// module-local sampler `i` is table entry `base + i` (`base` = 0 for the vertex stage,
    /// the vertex stage's sampler count for the fragment stage). Lookups go through the same
    /// per-lane code as the kernels', so interpreter and JIT sample identically.
    pub fn for_stage(&self, base: usize) -> StageSampler<'_> {
        StageSampler { table: self, base }
    }
}

/// A [`SamplerTable`] seen from one stage, as a [`tessera_glsl::interp::Sampler`].
#[derive(Clone, Copy, Debug)]
pub struct StageSampler<'a> {
    table: &'a SamplerTable,
    base: usize,
}

impl tessera_glsl::interp::Sampler for StageSampler<'_> {
    fn sample(
        &self,
        sampler: u32,
        dim: TexDim,
        coords: [f32; 3],
        shadow_ref: Option<f32>,
        lod: tessera_glsl::interp::LodInput,
    ) -> [f32; 4] {
        match self.table.entries.get(self.base + sampler as usize) {
            Some(e) if e.dim == dim => {
                filter::sample_one(e.dim, e.shadow, e.bound.as_ref(), coords, shadow_ref, lod)
            }
            _ => [0.0, 0.0, 0.0, 1.0],
        }
    }
}

/// How a lookup chooses its level of detail.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Lod {
    /// From the derivatives of the coordinates within each 2x2 quad.
    Implicit,
    /// Derivatives plus the per-lane bias in the component after the coordinates.
    Bias,
    /// The per-lane level in the component after the coordinates (0 when absent).
    Explicit,
    /// The derivatives of the coordinates, per lane, after the coordinates and the shadow
    /// reference: d/dx of each coordinate, then d/dy (GL's implicit rule on them).
    Grad,
}

/// The function JIT code calls: `desc` = table index | LOD mode << 24, RGBA results to
/// `out[c * 8 + lane]`, four 8-lane components as (lanes 0-3, lanes 4-7) `__m128` pairs in
/// xmm0-7 (passing them in registers avoids the store-forwarding stall that a memory block
/// read by wider loads costs, `docs/cranelift.md` section 4).
///
/// # Safety
/// `table` must be null or point to a live [`SamplerTable`]; `out` must be valid for 32
/// `f32` writes.
// `__m128` has no `repr(C)`, but the System V ABI passes it in one xmm register, exactly like
// the `f32x4` parameters Cranelift emits for this signature.
#[allow(clippy::too_many_arguments, improper_ctypes_definitions)]
pub(crate) unsafe extern "C" fn sample_entry(
    table: *const SamplerTable,
    desc: u32,
    out: *mut f32,
    a0: __m128,
    a1: __m128,
    b0: __m128,
    b1: __m128,
    c0: __m128,
    c1: __m128,
    d0: __m128,
    d1: __m128,
) {
    let lanes = |lo: __m128, hi: __m128| -> [f32; 8] {
        // SAFETY: __m128 and [f32; 4] have the same size and every bit pattern is a valid f32.
        let (l, h): ([f32; 4], [f32; 4]) = unsafe {
            (
                std::mem::transmute::<__m128, [f32; 4]>(lo),
                std::mem::transmute::<__m128, [f32; 4]>(hi),
            )
        };
        [l[0], l[1], l[2], l[3], h[0], h[1], h[2], h[3]]
    };
    let comps = [lanes(a0, a1), lanes(b0, b1), lanes(c0, c1), lanes(d0, d1)];
    let lod = match desc >> 24 {
        LOD_BIAS => Lod::Bias,
        LOD_EXPLICIT => Lod::Explicit,
        _ => Lod::Implicit,
    };
    // SAFETY: the caller guarantees `table` is null or live.
    let result = match unsafe { table.as_ref() } {
        Some(t) => {
            let lanes = !(desc >> SKIP_LANES_SHIFT) & 0xff;
            t.sample_lanes((desc & 0xffff) as usize, &comps, lod, lanes)
        }
        None => {
            let mut r = [[0.0; 8]; 4];
            r[3] = [1.0; 8];
            r
        }
    };
    for (c, ch) in result.iter().enumerate() {
        for (l, &v) in ch.iter().enumerate() {
            // SAFETY: the caller guarantees 32 writable floats at `out`.
            unsafe { *out.add(c * 8 + l) = v };
        }
    }
}

/// [`sample_entry`] for lookups whose operands do not fit the registers: `count` 8-lane
/// components at `block` (lane `l` of component `k` at `block[k * 8 + l]`).
///
/// # Safety
/// As [`sample_entry`]; `block` must be valid for `count * 8` `f32` reads.
pub(crate) unsafe extern "C" fn sample_block_entry(
    table: *const SamplerTable,
    desc: u32,
    out: *mut f32,
    block: *const f32,
    count: u32,
) {
    let n = (count as usize).min(MAX_OPERANDS);
    let mut comps = [[0.0f32; 8]; MAX_OPERANDS];
    for (k, c) in comps.iter_mut().enumerate().take(n) {
        // SAFETY: the caller guarantees `count * 8` readable floats at `block`.
        *c = unsafe { std::ptr::read_unaligned(block.add(k * 8).cast::<[f32; 8]>()) };
    }
    let lod = match desc >> 24 {
        LOD_BIAS => Lod::Bias,
        LOD_EXPLICIT => Lod::Explicit,
        LOD_GRAD => Lod::Grad,
        _ => Lod::Implicit,
    };
    // SAFETY: the caller guarantees `table` is null or live.
    let result = match unsafe { table.as_ref() } {
        Some(t) => {
            let lanes = !(desc >> SKIP_LANES_SHIFT) & 0xff;
            t.sample_lanes((desc & 0xffff) as usize, &comps[..n], lod, lanes)
        }
        None => {
            let mut r = [[0.0; 8]; 4];
            r[3] = [1.0; 8];
            r
        }
    };
    for (c, lanes) in result.iter().enumerate() {
        for (l, v) in lanes.iter().enumerate() {
            // SAFETY: the caller guarantees `out` is valid for 32 writes.
            unsafe { *out.add(c * 8 + l) = *v };
        }
    }
}

/// The address of [`sample_block_entry`] for `JITBuilder::symbol`.
pub(crate) fn sample_block_entry_ptr() -> *const u8 {
    sample_block_entry as *const u8
}

/// The address of [`sample_entry`] for `JITBuilder::symbol`.
pub(crate) fn sample_entry_ptr() -> *const u8 {
    sample_entry as *const u8
}
