//! Helpers for fragment kernels written in Rust (tests, benches, embedders): the plane
//! formula of the ABI evaluated for a 4x2 block, so that no kernel re-derives it.

use crate::abi::{FragPrim, FragQuad, Plane, LANES};

/// `plane` at the eight lanes of the block at `(x, y)`: lane `l` is pixel
/// `(x + (l & 3), y + (l >> 2))`, evaluated relative to the primitive's reference pixel.
#[inline]
pub fn block_plane(plane: &Plane, prim: &FragPrim, x: i32, y: i32) -> [f32; LANES] {
    let (fx, fy) = ((x - prim.ref_x) as f32, (y - prim.ref_y) as f32);
    std::array::from_fn(|l| plane.at(fx + (l & 3) as f32, fy + (l >> 2) as f32))
}

/// The input planes of a primitive.
///
/// # Safety
/// `prim` must be one the rasterizer passed to a fragment kernel (its `inputs` points to
/// `n_inputs` planes), used during that call.
#[inline]
pub unsafe fn input_planes(prim: &FragPrim) -> &[Plane] {
    if prim.n_inputs == 0 {
        return &[];
    }
    // SAFETY: the caller guarantees `inputs` points to `n_inputs` live planes.
    unsafe { std::slice::from_raw_parts(prim.inputs, prim.n_inputs as usize) }
}

/// Perspective-correct input `slot` for the block of `quad`: `inputs[slot] / w_plane` per
/// lane; zeros if `slot` is out of range.
///
/// # Safety
/// As for [`input_planes`].
#[inline]
pub unsafe fn block_input(prim: &FragPrim, quad: &FragQuad, slot: usize) -> [f32; LANES] {
    // SAFETY: forwarded to the caller.
    let Some(plane) = (unsafe { input_planes(prim) }).get(slot) else {
        return [0.0; LANES];
    };
    let v = block_plane(plane, prim, quad.x, quad.y);
    let w = block_plane(&prim.w_plane, prim, quad.x, quad.y);
    std::array::from_fn(|l| v[l] / w[l])
}
