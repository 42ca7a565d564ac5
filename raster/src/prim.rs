//! Primitive assembly: the GL 2.x modes as random-access sequences of points, lines and
//! triangles over element positions, so that setup tasks can start anywhere.
//!
//! Quads, quad strips and polygons are split into triangles fanned from their first vertex
//! (GL leaves non-planar and concave polygons undefined). Provoking vertices follow GL 2.1
//! table 2.12: the last vertex of each primitive, except the first for `GL_POLYGON` and
//! vertex 1 for the closing segment of a line loop.

use crate::pipeline_state::PrimitiveMode;

/// The shape a mode assembles.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Shape {
    Point,
    Line,
    Triangle,
}

/// One assembled primitive: element positions of its vertices, in winding order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Assembled {
    /// Element positions; only the first `shape`-many are meaningful.
    pub verts: [usize; 3],
    /// Element position of the provoking vertex.
    pub provoking: usize,
}

/// The shape of `mode`'s primitives.
pub(crate) fn shape(mode: PrimitiveMode) -> Shape {
    use PrimitiveMode::*;
    match mode {
        Points => Shape::Point,
        Lines | LineStrip | LineLoop => Shape::Line,
        Triangles | TriangleStrip | TriangleFan | Quads | QuadStrip | Polygon => Shape::Triangle,
    }
}

/// Number of primitives `n` elements make (incomplete trailing primitives are ignored).
pub(crate) fn count(mode: PrimitiveMode, n: usize) -> usize {
    use PrimitiveMode::*;
    match mode {
        Points => n,
        Lines => n / 2,
        LineStrip => n.saturating_sub(1),
        LineLoop if n >= 2 => n,
        LineLoop => 0,
        Triangles => n / 3,
        TriangleStrip | TriangleFan | Polygon => n.saturating_sub(2),
        Quads => n / 4 * 2,
        QuadStrip if n >= 4 => (n / 2 - 1) * 2,
        QuadStrip => 0,
    }
}

/// Primitive `i` (`i < count(mode, n)`).
#[inline]
pub(crate) fn get(mode: PrimitiveMode, n: usize, i: usize) -> Assembled {
    use PrimitiveMode::*;
    let (verts, provoking) = match mode {
        Points => ([i, 0, 0], i),
        Lines => ([2 * i, 2 * i + 1, 0], 2 * i + 1),
        LineStrip => ([i, i + 1, 0], i + 1),
        LineLoop if i + 1 == n => ([i, 0, 0], 0),
        LineLoop => ([i, i + 1, 0], i + 1),
        Triangles => ([3 * i, 3 * i + 1, 3 * i + 2], 3 * i + 2),
        // Odd triangles swap their first two vertices so that the whole strip keeps one
        // winding.
        TriangleStrip if i % 2 == 1 => ([i + 1, i, i + 2], i + 2),
        TriangleStrip => ([i, i + 1, i + 2], i + 2),
        TriangleFan => ([0, i + 1, i + 2], i + 2),
        Polygon => ([0, i + 1, i + 2], 0),
        Quads => {
            let q = 4 * (i / 2);
            let v = if i.is_multiple_of(2) {
                [q, q + 1, q + 2]
            } else {
                [q, q + 2, q + 3]
            };
            (v, q + 3)
        }
        QuadStrip => {
            // Quad q is the polygon (2q, 2q+1, 2q+3, 2q+2).
            let q = 2 * (i / 2);
            let v = if i.is_multiple_of(2) {
                [q, q + 1, q + 3]
            } else {
                [q, q + 3, q + 2]
            };
            (v, q + 3)
        }
    };
    Assembled { verts, provoking }
}

/// Which edges of triangle `i` (edge `k` runs from `verts[k]` to `verts[(k + 1) % 3]`) are
/// edges of the polygon it was split from, and whether the element flags (`glEdgeFlag`) mark
/// them: GL 2.1 section 2.6.2 flags only the edges of separate triangles, separate quads and
/// polygons; strips and fans have boundary edges only. The fan diagonals of quads and
/// polygons are interior.
#[inline]
pub(crate) fn boundary_edges(mode: PrimitiveMode, n: usize, i: usize) -> ([bool; 3], bool) {
    use PrimitiveMode::*;
    match mode {
        Triangles => ([true; 3], true),
        Quads if i.is_multiple_of(2) => ([true, true, false], true),
        Quads => ([false, true, true], true),
        QuadStrip if i.is_multiple_of(2) => ([true, true, false], false),
        QuadStrip => ([false, true, true], false),
        Polygon => ([i == 0, true, i + 1 == count(mode, n)], true),
        _ => ([true; 3], false),
    }
}

/// Whether triangle `i` is the first of the polygon it was split from (where a polygon
/// drawn as lines restarts its line stipple).
#[inline]
pub(crate) fn starts_polygon(mode: PrimitiveMode, i: usize) -> bool {
    use PrimitiveMode::*;
    match mode {
        Quads | QuadStrip => i.is_multiple_of(2),
        Polygon => i == 0,
        _ => true,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use PrimitiveMode::*;

    fn all(mode: PrimitiveMode, n: usize) -> Vec<([usize; 3], usize)> {
        (0..count(mode, n))
            .map(|i| get(mode, n, i))
            .map(|a| (a.verts, a.provoking))
            .collect()
    }

    // Expected values transcribed from GL 2.1 section 2.6.1 and table 2.12 (1-based there).
    #[test]
    fn modes_follow_gl_2_1() {
        assert_eq!(
            all(LineLoop, 3),
            vec![([0, 1, 0], 1), ([1, 2, 0], 2), ([2, 0, 0], 0)]
        );
        assert_eq!(all(LineStrip, 1), vec![]);
        assert_eq!(all(Lines, 5).len(), 2);
        assert_eq!(
            all(TriangleStrip, 5),
            vec![([0, 1, 2], 2), ([2, 1, 3], 3), ([2, 3, 4], 4)]
        );
        assert_eq!(all(TriangleFan, 4), vec![([0, 1, 2], 2), ([0, 2, 3], 3)]);
        assert_eq!(all(Polygon, 4), vec![([0, 1, 2], 0), ([0, 2, 3], 0)]);
        assert_eq!(
            all(Quads, 9),
            vec![
                ([0, 1, 2], 3),
                ([0, 2, 3], 3),
                ([4, 5, 6], 7),
                ([4, 6, 7], 7)
            ]
        );
        assert_eq!(
            all(QuadStrip, 7),
            vec![
                ([0, 1, 3], 3),
                ([0, 3, 2], 3),
                ([2, 3, 5], 5),
                ([2, 5, 4], 5)
            ]
        );
        assert_eq!(all(QuadStrip, 3), vec![]);
        assert_eq!(all(Triangles, 2), vec![]);
    }

    // Every edge of the polygon (quad 0-1-2-3, pentagon 0-..-4) exactly once, none of the
    // diagonals: the boundary edges of the triangles, as vertex pairs.
    #[test]
    fn boundary_edges_are_the_polygon_outline() {
        let outline = |mode: PrimitiveMode, n: usize| -> Vec<(usize, usize)> {
            let mut e = Vec::new();
            for i in 0..count(mode, n) {
                let a = get(mode, n, i);
                let (b, _) = boundary_edges(mode, n, i);
                for (k, &boundary) in b.iter().enumerate() {
                    if boundary {
                        e.push((a.verts[k], a.verts[(k + 1) % 3]));
                    }
                }
            }
            e
        };
        assert_eq!(outline(Quads, 4), vec![(0, 1), (1, 2), (2, 3), (3, 0)]);
        assert_eq!(
            outline(Polygon, 5),
            vec![(0, 1), (1, 2), (2, 3), (3, 4), (4, 0)]
        );
        // Quad strip quad 0 is the polygon 0-1-3-2.
        assert_eq!(outline(QuadStrip, 4), vec![(0, 1), (1, 3), (3, 2), (2, 0)]);
        assert_eq!(outline(Triangles, 3), vec![(0, 1), (1, 2), (2, 0)]);
    }
}
