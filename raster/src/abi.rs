//! The kernel ABI: how the rasterizer calls vertex and fragment kernels. JIT-compiled kernels
//! (`jit` crate) and kernels written in Rust (this crate's tests and benches) implement the
//! same `extern "C"` signatures over these `#[repr(C)]` types. `docs/kernel-abi.md` is the
//! prose version of this module; keep them in step.
//!
//! Lane order: a call shades [`LANES`] = 8 items. For fragments these are a 4x2 block of
//! pixels: lane `l` is pixel `(x + (l & 3), y + (l >> 2))` in GL window coordinates (y up),
//! so lanes 0-3 are row `y` and lanes 4-7 row `y + 1`; the two 2x2 quads are lanes
//! {0, 1, 4, 5} and {2, 3, 6, 7}. A value is stored as `[f32; 8]` in lane order, which a JIT
//! holds as two `f32x4` (lo = lanes 0-3, hi = lanes 4-7).

use std::ffi::c_void;

/// Items per kernel call.
pub const LANES: usize = 8;

/// Maximum number of colour outputs (`gl_MaxDrawBuffers`).
pub const MAX_COLOR_OUTPUTS: usize = 8;

/// Status bit: a loop exhausted [`ThreadCtx::loop_budget`]; the kernel stopped early and its
/// outputs for this call are undefined. The draw reports "loop iteration limit exceeded".
pub const STATUS_LOOP_LIMIT: u32 = 1;

/// Read-only state of one draw, shared by all threads.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct KernelEnv {
    /// The program's packed uniform block (16-byte aligned), `Program::block_words` words.
    pub uniforms: *const f32,
    /// Per-draw values the JIT's scalar prologue computed from uniforms; owned by the JIT
    /// (may be null for kernels that have none).
    pub derived: *const f32,
    /// The JIT's sampler table for this draw (opaque to the rasterizer; may be null).
    pub samplers: *const c_void,
}

// SAFETY: the pointers refer to data that is immutable for the duration of a draw; the
// rasterizer only hands the struct to kernels.
unsafe impl Send for KernelEnv {}
// SAFETY: as above, shared read-only.
unsafe impl Sync for KernelEnv {}

/// Per-thread mutable state of a draw. Each worker thread owns one.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct ThreadCtx {
    /// Loop back-edges this thread may still take in this draw; every back-edge decrements it
    /// and when it is not positive the kernel sets [`STATUS_LOOP_LIMIT`] and returns.
    pub loop_budget: i64,
    /// `STATUS_*` bits, sticky (kernels only set bits).
    pub status: u32,
    /// Reserved, zero.
    pub reserved: u32,
}

/// A batch of vertices for the vertex kernel: `count` groups of 8 vertices, structure of
/// arrays inside each group. Input slot `s`, lane `l` of group `g` is at
/// `inputs[g * in_stride + s * 8 + l]`; outputs likewise with `out_stride`.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct VertexBatch {
    /// Attribute values, already converted to f32 (ints are converted by the engine).
    pub inputs: *const f32,
    /// Where the kernel writes its output slots.
    pub outputs: *mut f32,
    /// Number of 8-vertex groups.
    pub count: u32,
    /// Floats per group in `inputs` (`n_inputs * 8`).
    pub in_stride: u32,
    /// Floats per group in `outputs` (`n_outputs * 8`).
    pub out_stride: u32,
    /// Reserved, zero.
    pub reserved: u32,
}

/// A vertex kernel: shades every group of `batch`.
pub type VertexKernelFn =
    unsafe extern "C" fn(env: *const KernelEnv, tc: *mut ThreadCtx, batch: *const VertexBatch);

/// An affine function of window position: `a + dx * (px - ref_x) + dy * (py - ref_y)` where
/// `(px, py)` are the integer pixel coordinates of a fragment and `(ref_x, ref_y)` the
/// primitive's reference pixel; `a` is the value at the centre of the reference pixel.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Plane {
    /// Value at the reference pixel's centre.
    pub a: f32,
    /// Change per pixel in x.
    pub dx: f32,
    /// Change per pixel in y.
    pub dy: f32,
}

impl Plane {
    /// A constant.
    pub const fn constant(a: f32) -> Self {
        Self {
            a,
            dx: 0.0,
            dy: 0.0,
        }
    }

    /// The value at pixel offset `(fx, fy)` from the reference pixel.
    #[inline]
    pub fn at(&self, fx: f32, fy: f32) -> f32 {
        self.a + self.dx * fx + self.dy * fy
    }
}

/// What the fragment kernel knows of the primitive being shaded.
///
/// Varying input slot `s` has the value `inputs[s](p) / w_plane(p)` at pixel `p`: the planes
/// interpolate `value / w_clip` and `1 / w_clip`, which is perspective-correct interpolation.
/// Flat and screen-linear inputs are expressed in the same form (the rasterizer multiplies the
/// constant or linear value by the `w` plane), so the kernel has one formula.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct FragPrim {
    /// Reference pixel x of all planes.
    pub ref_x: i32,
    /// Reference pixel y of all planes.
    pub ref_y: i32,
    /// `1 / w_clip`; also `gl_FragCoord.w`.
    pub w_plane: Plane,
    /// Window depth in [0, 1] (after the depth-range transform); `gl_FragCoord.z`.
    pub z_plane: Plane,
    /// `gl_PointCoord.s` and `.t` (screen-linear, not divided by `w_plane`); zero planes
    /// for non-point primitives.
    pub point_coord: [Plane; 2],
    /// One plane per fragment input slot.
    pub inputs: *const Plane,
    /// Number of planes at `inputs`.
    pub n_inputs: u32,
    /// 1 if the primitive is front-facing (`gl_FrontFacing`), 0 otherwise.
    pub front_facing: u32,
}

/// One fragment kernel call: a 4x2 block in, shaded colours out.
#[repr(C, align(16))]
#[derive(Clone, Copy, Debug)]
pub struct FragQuad {
    /// Window x of lane 0 (a multiple of 4).
    pub x: i32,
    /// Window y of lane 0 (a multiple of 2).
    pub y: i32,
    /// In: bit `l` set = lane `l` is covered (and passed early tests); the other lanes still
    /// execute as helpers. Out: the covered lanes that were not discarded.
    pub mask: u32,
    /// Reserved, zero.
    pub reserved: u32,
    /// Out: colour output `c`, channel `k` (RGBA), lane `l` at `color[c * 4 + k][l]`;
    /// unclamped. Only the program's colour outputs are written.
    pub color: [[f32; LANES]; 4 * MAX_COLOR_OUTPUTS],
    /// Out: `gl_FragDepth` per lane, written only by programs that write it.
    pub depth: [f32; LANES],
}

impl Default for FragQuad {
    fn default() -> Self {
        Self {
            x: 0,
            y: 0,
            mask: 0,
            reserved: 0,
            color: [[0.0; LANES]; 4 * MAX_COLOR_OUTPUTS],
            depth: [0.0; LANES],
        }
    }
}

/// A fragment kernel: shades one 4x2 block of one primitive.
pub type FragmentKernelFn = unsafe extern "C" fn(
    env: *const KernelEnv,
    tc: *mut ThreadCtx,
    prim: *const FragPrim,
    quad: *mut FragQuad,
);

#[cfg(test)]
mod tests {
    use super::*;
    use std::mem::{align_of, offset_of, size_of};

    // The JIT hard-codes these offsets; a change here must be a change there too.
    #[test]
    fn layout_is_stable() {
        assert_eq!(size_of::<Plane>(), 12);
        assert_eq!(offset_of!(FragPrim, w_plane), 8);
        assert_eq!(offset_of!(FragPrim, z_plane), 20);
        assert_eq!(offset_of!(FragPrim, point_coord), 32);
        assert_eq!(offset_of!(FragPrim, inputs), 56);
        assert_eq!(offset_of!(FragPrim, n_inputs), 64);
        assert_eq!(offset_of!(FragPrim, front_facing), 68);
        assert_eq!(offset_of!(FragQuad, mask), 8);
        assert_eq!(offset_of!(FragQuad, color), 16);
        assert_eq!(
            offset_of!(FragQuad, depth),
            16 + 4 * 8 * 4 * MAX_COLOR_OUTPUTS
        );
        assert_eq!(align_of::<FragQuad>(), 16);
        assert_eq!(offset_of!(ThreadCtx, status), 8);
        assert_eq!(offset_of!(VertexBatch, count), 16);
        assert_eq!(offset_of!(KernelEnv, samplers), 16);
    }
}
