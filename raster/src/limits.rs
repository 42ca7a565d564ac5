//! Every fixed limit of the rasterizer, in one place (after llvmpipe's `lp_limits.h`).
//!
//! The fixed-point budget: window coordinates are clipped to ±[`GUARD_BAND`] pixels, which
//! in 24.8 fixed point is ±2^23 (plus the margin below); edge-function coefficients are
//! differences of two such numbers (< 2^25), and edge values are products of two differences
//! plus a constant (< 2^51), far inside `i64`. The guard band is 4x the largest target, so
//! only triangles reaching more than 24 000 pixels past the viewport are clipped in x/y.

/// log2 of the tile size.
pub const TILE_ORDER: u32 = 6;
/// Tiles are `TILE_SIZE` x `TILE_SIZE` pixels; each is rasterized by one task.
pub const TILE_SIZE: i32 = 1 << TILE_ORDER;
/// Side of the middle level of the in-tile descent (64 → 16 → 4).
pub const SUBTILE_SIZE: i32 = 16;
/// Side of the smallest level of the descent; each 4x4 block is two 4x2 kernel calls.
pub const BLOCK_SIZE: i32 = 4;
/// Pixels (x, y) one coarse-shaded lane covers (`FragmentKernel::coarse`): a kernel call's
/// 4x2 lanes then cover a region of `4 * x` by `2 * y` pixels.
pub const COARSE_PIXEL: (i32, i32) = (2, 2);

/// Sub-pixel precision of vertex positions (as llvmpipe and most GPUs).
pub const SUBPIXEL_BITS: u32 = 8;
/// One pixel in fixed point.
pub const FIXED_ONE: i64 = 1 << SUBPIXEL_BITS;

/// Largest framebuffer width or height.
pub const MAX_TARGET_SIZE: u32 = 8192;
/// Largest viewport width or height (`GL_MAX_VIEWPORT_DIMS`).
pub const MAX_VIEWPORT_SIZE: u32 = MAX_TARGET_SIZE;
/// Window x/y after clipping stay within ±`GUARD_BAND` pixels.
pub const GUARD_BAND: f64 = 32768.0;
/// Window coordinates are clamped to ±`COORD_LIMIT` before conversion to fixed point, to
/// absorb the rounding of clipping against the guard band; the fixed-point budget above is
/// computed for this bound.
pub const COORD_LIMIT: f64 = 2.0 * GUARD_BAND;

/// Clipped vertices must have `w` at least this large: it keeps `1/w` finite and the guard
/// band planes (which scale with `w`) meaningful for vertices at the eye. It is an absolute
/// bound, so it must stay below any `w` a whole scene may legitimately have: clip
/// coordinates scaled by 1e-30 are the same points and must draw the same pixels (test
/// `tests/extremes/coords-tiny.shader_test`). At 1e-33, `1/w` and the attribute planes
/// (`a/w`, f32 in the kernel) stay finite for attributes up to about 3e5.
pub const MIN_CLIP_W: f64 = 1e-33;

/// User clip planes (`GL_MAX_CLIP_PLANES`).
pub const MAX_CLIP_PLANES: usize = 8;
/// Planes a primitive can be clipped against: near, far, `w > 0`, four guard planes and the
/// user planes.
pub const MAX_CLIP_EQUATIONS: usize = 7 + MAX_CLIP_PLANES;
/// A triangle clipped against `n` planes has at most `3 + n` vertices.
pub const MAX_CLIPPED_VERTICES: usize = 3 + MAX_CLIP_EQUATIONS;

/// Largest number of vertex kernel input or output slots (floats per vertex).
pub const MAX_VERTEX_SLOTS: u32 = 256;
/// Largest number of fragment input slots (`GL_MAX_VARYING_FLOATS` is 32-64 on GL 2.x
/// hardware; front and back colours count separately here).
pub const MAX_FRAGMENT_INPUTS: usize = 64;
/// Largest number of colour buffers in a framebuffer (`GL_MAX_DRAW_BUFFERS`).
pub const MAX_DRAW_BUFFERS: usize = crate::abi::MAX_COLOR_OUTPUTS;

/// Largest non-antialiased point size, in pixels (`GL_ALIASED_POINT_SIZE_RANGE`).
pub const MAX_POINT_SIZE: f32 = 255.0;
/// Largest line width, in pixels (`GL_ALIASED_LINE_WIDTH_RANGE`, `GL_LINE_WIDTH_RANGE`).
pub const MAX_LINE_WIDTH: f32 = 255.0;

/// Vertex groups of 8 shaded by one rayon task.
pub const VERTEX_GROUPS_PER_TASK: usize = 64;
/// Target number of primitives set up and binned by one rayon task.
pub const PRIMS_PER_SETUP_TASK: usize = 2048;
/// Vertices referenced by a draw (index count or vertex count) at most; bounds the memory a
/// draw may allocate for shaded vertices.
pub const MAX_DRAW_VERTICES: usize = 1 << 26;
