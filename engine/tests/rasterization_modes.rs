//! Polygon modes, edge flags, polygon offset, wide and stippled lines, wide points, polygon
//! stipple and antialiasing, through the whole pipeline (engine, JIT, rasterizer), against
//! results computed here by hand from the GL 2.1 specification (sections 3.3 to 3.6):
//! every expectation below is exact where GL defines the pixels exactly (aliased lines and
//! points by the diamond-exit and square rules, stipple patterns, depth offsets to one step of
//! the 24-bit buffer), and states its tolerance where it does not.
//!
//! The 64x64 window has identity matrices, so NDC `x` is window `32 * (x + 1)`; helpers take
//! window coordinates.

mod common;

use common::program;
use tessera_engine::{gl, ClientArray, Context, Pointer};

const W: u32 = 64;
const BLACK: [u8; 4] = [0, 0, 0, 255];

/// A 64x64 context cleared to opaque black, depth 1, drawing in white.
fn ctx() -> Context {
    let mut ctx = Context::with_framebuffer(W, W, true);
    ctx.clear_color(0.0, 0.0, 0.0, 1.0);
    ctx.clear(gl::COLOR_BUFFER_BIT | gl::DEPTH_BUFFER_BIT | gl::STENCIL_BUFFER_BIT);
    ctx.color_3f(1.0, 1.0, 1.0);
    ctx
}

/// Window coordinates to NDC.
fn ndc(v: f32) -> f32 {
    v / 32.0 - 1.0
}

fn vertex(ctx: &mut Context, x: f32, y: f32) {
    ctx.vertex_2f(ndc(x), ndc(y));
}

/// Window pixels whose colour is not black, sorted by row then column.
fn covered(ctx: &Context) -> Vec<(u32, u32)> {
    let all = ctx.read_pixels_rgba8(0, 0, W, W);
    (0..W * W)
        .filter(|&i| all[i as usize * 4..i as usize * 4 + 4] != BLACK)
        .map(|i| (i % W, i / W))
        .collect()
}

fn sorted(mut v: Vec<(u32, u32)>) -> Vec<(u32, u32)> {
    v.sort_by_key(|&(x, y)| (y, x));
    v.dedup();
    v
}

fn draw_ok(ctx: &mut Context) {
    assert_eq!(ctx.last_draw_failure(), None);
    assert_eq!(ctx.get_error(), None);
}

/// The square with corners at the pixel centres (8.5, 8.5) and (40.5, 40.5),
/// counter-clockwise from the lower left, as one `GL_QUADS`; `flags[i]` is vertex `i`'s edge
/// flag.
fn square(ctx: &mut Context, flags: [bool; 4]) {
    let corners = [(8.5, 8.5), (40.5, 8.5), (40.5, 40.5), (8.5, 40.5)];
    ctx.begin(gl::QUADS);
    for ((x, y), f) in corners.into_iter().zip(flags) {
        ctx.edge_flag(f);
        vertex(ctx, x, y);
    }
    ctx.end();
    ctx.edge_flag(true);
}

/// The outline of `square` by the diamond-exit rule (GL 2.1 section 3.4.1): each edge runs
/// from one pixel centre to another, so it produces the pixel it starts in and not the one it
/// ends in. Edge 0 (bottom, +x) is row 8, x 8..=39; edge 1 (right, +y) column 40, y 8..=39;
/// edge 2 (top, -x) row 40, x 9..=40; edge 3 (left, -y) column 8, y 9..=40.
fn outline(edges: [bool; 4]) -> Vec<(u32, u32)> {
    let mut v = Vec::new();
    if edges[0] {
        v.extend((8..40).map(|x| (x, 8)));
    }
    if edges[1] {
        v.extend((8..40).map(|y| (40, y)));
    }
    if edges[2] {
        v.extend((9..41).map(|x| (x, 40)));
    }
    if edges[3] {
        v.extend((9..41).map(|y| (8, y)));
    }
    sorted(v)
}

#[test]
fn polygon_mode_line_draws_the_flagged_boundary_edges() {
    let mut ctx = ctx();
    ctx.polygon_mode(gl::FRONT_AND_BACK, gl::LINE);
    square(&mut ctx, [true; 4]);
    draw_ok(&mut ctx);
    // The quad's two triangles share a diagonal, which is not a polygon edge.
    assert_eq!(covered(&ctx), outline([true; 4]));

    // Vertex 1 begins the right edge.
    let mut ctx = self::ctx();
    ctx.polygon_mode(gl::FRONT_AND_BACK, gl::LINE);
    square(&mut ctx, [true, false, true, true]);
    draw_ok(&mut ctx);
    assert_eq!(covered(&ctx), outline([true, false, true, true]));

    // The same through glEdgeFlagPointer and glDrawArrays.
    let mut ctx = self::ctx();
    ctx.polygon_mode(gl::FRONT_AND_BACK, gl::LINE);
    let pos: Vec<f32> = [(8.5, 8.5), (40.5, 8.5), (40.5, 40.5), (8.5, 40.5)]
        .iter()
        .flat_map(|&(x, y)| [ndc(x), ndc(y)])
        .collect();
    ctx.vertex_pointer(2, gl::FLOAT, 0, Pointer::floats(&pos));
    ctx.enable_client_state(gl::VERTEX_ARRAY);
    let flags = [1u8, 1, 0, 1];
    ctx.edge_flag_pointer(0, Pointer::Client(ClientArray::from_slice(&flags)));
    ctx.enable_client_state(gl::EDGE_FLAG_ARRAY);
    assert!(ctx.is_enabled(gl::EDGE_FLAG_ARRAY));
    ctx.draw_arrays(gl::QUADS, 0, 4);
    draw_ok(&mut ctx);
    assert_eq!(covered(&ctx), outline([true, true, false, true]));

    // Strips ignore edge flags (GL 2.1 section 2.6.2): a two-triangle strip over the same
    // square draws both triangles' outlines, the diagonal from (40.5, 8.5) to (8.5, 40.5)
    // included.
    let mut ctx = self::ctx();
    ctx.polygon_mode(gl::FRONT_AND_BACK, gl::LINE);
    ctx.edge_flag(false);
    ctx.begin(gl::TRIANGLE_STRIP);
    for (x, y) in [(8.5, 8.5), (40.5, 8.5), (8.5, 40.5), (40.5, 40.5)] {
        vertex(&mut ctx, x, y);
    }
    ctx.end();
    draw_ok(&mut ctx);
    let got = covered(&ctx);
    assert!(outline([true; 4]).iter().all(|p| got.contains(p)));
    // The diagonal's pixels (x + y = 48 or 49 around it) are drawn too.
    assert!(
        got.contains(&(24, 24)) || got.contains(&(24, 25)),
        "{got:?}"
    );
    assert!(ctx.get_booleanv(gl::EDGE_FLAG) == vec![false]);
}

#[test]
fn polygon_mode_point_draws_the_vertices_that_begin_boundary_edges() {
    let mut ctx = ctx();
    ctx.polygon_mode(gl::FRONT_AND_BACK, gl::POINT);
    square(&mut ctx, [true, false, true, true]);
    draw_ok(&mut ctx);
    // Size-1 points at the pixels holding the vertices (GL 2.1 section 3.3), vertex 1 not.
    assert_eq!(covered(&ctx), sorted(vec![(8, 8), (40, 40), (8, 40)]));

    // Size 3 centres on the pixel holding the vertex: 3x3 squares.
    let mut ctx = self::ctx();
    ctx.polygon_mode(gl::FRONT_AND_BACK, gl::POINT);
    ctx.point_size(3.0);
    square(&mut ctx, [true; 4]);
    draw_ok(&mut ctx);
    let mut want = Vec::new();
    for (cx, cy) in [(8, 8), (40, 8), (40, 40), (8, 40)] {
        for dy in 0..3 {
            for dx in 0..3 {
                want.push((cx + dx - 1, cy + dy - 1));
            }
        }
    }
    assert_eq!(covered(&ctx), sorted(want));
}

#[test]
fn facing_picks_the_mode_and_culling_still_applies() {
    // Counter-clockwise is front: front as lines, back filled.
    let mut ctx = ctx();
    ctx.polygon_mode(gl::FRONT, gl::LINE);
    ctx.polygon_mode(gl::BACK, gl::FILL);
    square(&mut ctx, [true; 4]);
    draw_ok(&mut ctx);
    assert_eq!(covered(&ctx), outline([true; 4]));
    assert_eq!(
        ctx.get_integerv(gl::POLYGON_MODE),
        vec![gl::LINE as i32, gl::FILL as i32]
    );
    // Clockwise winding: back-facing, filled: every centre in [8.5, 40.5) by the fill rule.
    let mut ctx = self::ctx();
    ctx.polygon_mode(gl::FRONT, gl::LINE);
    ctx.front_face(gl::CW);
    square(&mut ctx, [true; 4]);
    draw_ok(&mut ctx);
    assert_eq!(covered(&ctx).len(), 32 * 32);
    // Culled back faces are not drawn in any mode.
    let mut ctx = self::ctx();
    ctx.polygon_mode(gl::FRONT_AND_BACK, gl::LINE);
    ctx.front_face(gl::CW);
    ctx.enable(gl::CULL_FACE);
    square(&mut ctx, [true; 4]);
    draw_ok(&mut ctx);
    assert_eq!(covered(&ctx), vec![]);
}

#[test]
fn clipping_adds_boundary_edges_along_the_clip_plane() {
    // The square's right half lies beyond the far plane (z_ndc from -0.5 at x = 8.5 to 1.5
    // at x = 40.5 crosses 1 at x = 32.5): clipped, the polygon ends at the window column
    // x = 32.5, and the new edge along the far plane is a boundary edge (GL 2.1 section
    // 2.14.8), drawn as a line from (32.5, 8.5) up to (32.5, 40.5): column 32, rows 8..=39.
    let mut ctx = ctx();
    ctx.polygon_mode(gl::FRONT_AND_BACK, gl::LINE);
    let z = |x: f32| -0.5 + 2.0 * (x - 8.5) / 32.0;
    ctx.begin(gl::QUADS);
    for (x, y) in [(8.5, 8.5), (40.5, 8.5), (40.5, 40.5), (8.5, 40.5)] {
        ctx.vertex_3f(ndc(x), ndc(y), z(x));
    }
    ctx.end();
    draw_ok(&mut ctx);
    let got = covered(&ctx);
    for y in 8..40 {
        assert!(got.contains(&(32, y)), "row {y}: {got:?}");
    }
    assert!(got.iter().all(|&(x, _)| x <= 32), "{got:?}");
}

/// Depth (as read back) at the centre of pixel (x, 20) of a quad over the whole window whose
/// NDC depth is `x_ndc / 2`: window depth 0.5 + x_ndc / 4 (GL 2.1 section 2.11.1), so
/// dz/dx = 1/128 per pixel and dz/dy = 0.
fn sloped_depth(x: u32) -> f64 {
    0.5 + (f64::from(x) + 0.5 - 32.0) / 128.0
}

/// One step of the 24-bit depth buffer: GL's r (the offset `units` multiplies), and the
/// read-back tolerance (the fragment depth is an f32 plane value rounded to 24 bits).
const R24: f64 = 1.0 / 16_777_215.0;

fn sloped_quad(ctx: &mut Context) {
    ctx.begin(gl::QUADS);
    for (x, y) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
        ctx.vertex_3f(x, y, x / 2.0);
    }
    ctx.end();
}

#[test]
fn polygon_offset_adds_factor_times_slope_plus_r_times_units() {
    for (factor, units) in [
        (0.0, 0.0),
        (2.0, 3.0),
        (-1.0, 0.0),
        (0.0, -100.0),
        (0.5, 7.0),
    ] {
        let mut ctx = ctx();
        ctx.enable(gl::DEPTH_TEST);
        ctx.depth_func(gl::ALWAYS);
        ctx.enable(gl::POLYGON_OFFSET_FILL);
        ctx.polygon_offset(factor, units);
        sloped_quad(&mut ctx);
        draw_ok(&mut ctx);
        for x in [1, 20, 33, 62] {
            // GL 2.1 eq. 3.9: o = m * factor + r * units, with m = 1/128 here (the depth
            // plane's only slope).
            let want = sloped_depth(x) + f64::from(factor) / 128.0 + R24 * f64::from(units);
            let got = f64::from(ctx.read_depth(x, 20));
            assert!(
                (got - want).abs() <= R24,
                "factor {factor} units {units} x {x}: {got} vs {want} ({} steps)",
                (got - want) / R24
            );
        }
    }
}

#[test]
fn polygon_offset_follows_the_mode_the_polygon_is_drawn_in() {
    // Offset on for lines only: the filled quad is not offset, its outline is.
    let (factor, units) = (4.0, 1000.0);
    let offset = factor / 128.0 + R24 * units;
    let depth_at = |mode: u32, enable: u32| -> f64 {
        let mut ctx = ctx();
        ctx.enable(gl::DEPTH_TEST);
        ctx.depth_func(gl::ALWAYS);
        ctx.enable(enable);
        ctx.polygon_offset(factor as f32, units as f32);
        ctx.polygon_mode(gl::FRONT_AND_BACK, mode);
        // The bottom edge of a quad from (4.5, 8.5) to (60.5, 40.5) in window coordinates.
        ctx.begin(gl::QUADS);
        for (x, y) in [(4.5, 8.5), (60.5, 8.5), (60.5, 40.5), (4.5, 40.5)] {
            ctx.vertex_3f(ndc(x), ndc(y), ndc(x) / 2.0);
        }
        ctx.end();
        draw_ok(&mut ctx);
        // Row 8 is the bottom edge's as a line; filled, the row's centres lie on the edge,
        // which the fill rule leaves out, so read inside (depth does not change with y).
        let y = if mode == gl::LINE { 8 } else { 20 };
        f64::from(ctx.read_depth(20, y))
    };
    let base = sloped_depth(20);
    for (mode, enable, want) in [
        (gl::FILL, gl::POLYGON_OFFSET_FILL, base + offset),
        (gl::FILL, gl::POLYGON_OFFSET_LINE, base),
        (gl::LINE, gl::POLYGON_OFFSET_LINE, base + offset),
        (gl::LINE, gl::POLYGON_OFFSET_FILL, base),
    ] {
        let got = depth_at(mode, enable);
        // Lines interpolate depth by the projection on the segment, the same plane here.
        assert!(
            (got - want).abs() <= R24,
            "mode {mode:#x} enable {enable:#x}: {got} vs {want}"
        );
    }
    // Points: the vertex at (4.5, 8.5) has depth 0.5 + (4.5 - 32) / 128.
    let mut ctx = ctx();
    ctx.enable(gl::DEPTH_TEST);
    ctx.depth_func(gl::ALWAYS);
    ctx.enable(gl::POLYGON_OFFSET_POINT);
    ctx.polygon_offset(factor as f32, units as f32);
    ctx.polygon_mode(gl::FRONT_AND_BACK, gl::POINT);
    ctx.begin(gl::QUADS);
    for (x, y) in [(4.5, 8.5), (60.5, 8.5), (60.5, 40.5), (4.5, 40.5)] {
        ctx.vertex_3f(ndc(x), ndc(y), ndc(x) / 2.0);
    }
    ctx.end();
    draw_ok(&mut ctx);
    let want = 0.5 + (4.5 - 32.0) / 128.0 + offset;
    let got = f64::from(ctx.read_depth(4, 8));
    assert!((got - want).abs() <= R24, "{got} vs {want}");
}

/// A line through window points `ends` in `mode` (`GL_LINES` or `GL_LINE_STRIP`).
fn lines(ctx: &mut Context, mode: u32, ends: &[(f32, f32)]) {
    ctx.begin(mode);
    for &(x, y) in ends {
        vertex(ctx, x, y);
    }
    ctx.end();
    draw_ok(ctx);
}

#[test]
fn wide_aliased_lines_replicate_in_the_minor_direction() {
    // GL 2.1 section 3.4.2.1: the segment moved by -(w - 1)/2 in the minor direction is
    // rasterized at width 1, each fragment the lowest (leftmost) of w. The horizontal line
    // at y = 10.5 from x = 4.5 to 20.5 produces x = 4..=19 at every width; moved down it
    // is at y = 10.5 (w 1), 10 (w 2: on the boundary, the perturbed line is below it, so
    // row 9), 9.5 (w 3), 9 (w 4, row 8).
    for (width, rows) in [
        (1.0, 10..11),
        (2.0, 9..11),
        (3.0, 9..12),
        (4.0, 8..12),
        (2.4, 9..11),
    ] {
        let mut ctx = ctx();
        ctx.line_width(width);
        lines(&mut ctx, gl::LINES, &[(4.5, 10.5), (20.5, 10.5)]);
        let want: Vec<_> = rows
            .clone()
            .flat_map(|y| (4..20).map(move |x| (x, y)))
            .collect();
        assert_eq!(covered(&ctx), want, "width {width}");
    }
    // y-major, width 3: the vertical line at x = 10.5 moved left to 9.5: columns 9..=11,
    // rows 4..=19 (it starts in pixel row 4 and ends in row 20).
    let mut ctx = self::ctx();
    ctx.line_width(3.0);
    lines(&mut ctx, gl::LINES, &[(10.5, 4.5), (10.5, 20.5)]);
    let want: Vec<_> = (4..20).flat_map(|y| (9..12).map(move |x| (x, y))).collect();
    assert_eq!(covered(&ctx), want);
    // The segment is clipped to the view volume before it is widened (GL 2.1 sections
    // 2.14 and 3.4.2.1): in a 32x32 viewport, a width-5 line at window y = 30.5 covers rows
    // 28..=32, row 32 outside the viewport but inside the window; a line just above the
    // viewport (y = 33.5) is clipped away entirely.
    let mut ctx = self::ctx();
    ctx.viewport(0, 0, 32, 32);
    ctx.line_width(5.0);
    let to_vp = |v: f32| v / 16.0 - 1.0;
    ctx.begin(gl::LINES);
    ctx.vertex_2f(to_vp(4.5), to_vp(30.5));
    ctx.vertex_2f(to_vp(20.5), to_vp(30.5));
    ctx.vertex_2f(to_vp(4.5), to_vp(33.5));
    ctx.vertex_2f(to_vp(20.5), to_vp(33.5));
    ctx.end();
    draw_ok(&mut ctx);
    let want: Vec<_> = (28..33)
        .flat_map(|y| (4..20).map(move |x| (x, y)))
        .collect();
    assert_eq!(covered(&ctx), want);
    // A diagonal x-major line of width 3 is three fragments tall in every column.
    let mut ctx = self::ctx();
    ctx.line_width(3.0);
    lines(&mut ctx, gl::LINES, &[(4.5, 10.5), (44.5, 30.5)]);
    let got = covered(&ctx);
    for x in 4..44 {
        let n = got.iter().filter(|p| p.0 == x).count();
        assert_eq!(n, 3, "column {x}: {got:?}");
    }
    assert!(got.iter().all(|p| (4..44).contains(&p.0)));
}

#[test]
fn line_stipple_counts_fragments_through_a_strip_and_restarts_per_segment() {
    let row = |ctx: &Context| -> Vec<u32> { covered(ctx).into_iter().map(|p| p.0).collect() };
    // A line from x = 4.5 to 36.5 produces 32 fragments, x = 4..=35, fragment n at x = 4 + n.
    // Pattern 0x00ff, factor 1: n mod 16 < 8 is drawn.
    let mut ctx = self::ctx();
    ctx.enable(gl::LINE_STIPPLE);
    ctx.line_stipple(1, 0x00ff);
    lines(&mut ctx, gl::LINES, &[(4.5, 10.5), (36.5, 10.5)]);
    assert_eq!(row(&ctx), (4..12).chain(20..28).collect::<Vec<_>>());
    // Factor 3, pattern 0b11: n / 3 in {0, 1}, so n < 6.
    let mut ctx = self::ctx();
    ctx.enable(gl::LINE_STIPPLE);
    ctx.line_stipple(3, 0x0003);
    lines(&mut ctx, gl::LINES, &[(4.5, 10.5), (36.5, 10.5)]);
    assert_eq!(row(&ctx), (4..10).collect::<Vec<_>>());
    assert_eq!(ctx.get_integerv(gl::LINE_STIPPLE_REPEAT), vec![3]);
    assert_eq!(ctx.get_integerv(gl::LINE_STIPPLE_PATTERN), vec![3]);
    // Drawn right to left, fragment 0 is at x = 36.
    let mut ctx = self::ctx();
    ctx.enable(gl::LINE_STIPPLE);
    ctx.line_stipple(1, 0x00ff);
    lines(&mut ctx, gl::LINES, &[(36.5, 10.5), (4.5, 10.5)]);
    assert_eq!(row(&ctx), (13..21).chain(29..37).collect::<Vec<_>>());
    // A strip of two 8-fragment segments counts on (the second is fragments 8..=15, all
    // off); as separate lines, the counter restarts and both are drawn.
    let pts = [(4.5, 10.5), (12.5, 10.5), (20.5, 10.5)];
    let mut ctx = self::ctx();
    ctx.enable(gl::LINE_STIPPLE);
    ctx.line_stipple(1, 0x00ff);
    lines(&mut ctx, gl::LINE_STRIP, &pts);
    assert_eq!(row(&ctx), (4..12).collect::<Vec<_>>());
    let mut ctx = self::ctx();
    ctx.enable(gl::LINE_STIPPLE);
    ctx.line_stipple(1, 0x00ff);
    lines(&mut ctx, gl::LINES, &[pts[0], pts[1], pts[1], pts[2]]);
    assert_eq!(row(&ctx), (4..20).collect::<Vec<_>>());
    // Wide lines stipple whole columns: width 3 keeps rows 9..=11 of the drawn columns.
    let mut ctx = self::ctx();
    ctx.enable(gl::LINE_STIPPLE);
    ctx.line_stipple(1, 0x00ff);
    ctx.line_width(3.0);
    lines(&mut ctx, gl::LINES, &[(4.5, 10.5), (36.5, 10.5)]);
    let want: Vec<_> = (9..12)
        .flat_map(|y| (4..12).chain(20..28).map(move |x| (x, y)))
        .collect();
    assert_eq!(covered(&ctx), want);
    // A polygon outline counts on from edge to edge: the square's bottom edge is fragments
    // 0..=31 (x 8..=39), the right edge 32..=63 (y 8..=39).
    let mut ctx = self::ctx();
    ctx.enable(gl::LINE_STIPPLE);
    ctx.line_stipple(1, 0x00ff);
    ctx.polygon_mode(gl::FRONT_AND_BACK, gl::LINE);
    square(&mut ctx, [true, true, false, false]);
    draw_ok(&mut ctx);
    let mut want: Vec<_> = (0..32u32)
        .filter(|n| n % 16 < 8)
        .map(|n| (8 + n, 8))
        .collect();
    want.extend((32..64u32).filter(|n| n % 16 < 8).map(|n| (40, 8 + n - 32)));
    assert_eq!(covered(&ctx), sorted(want));
    // Points and filled polygons are not stippled.
    let mut ctx = self::ctx();
    ctx.enable(gl::LINE_STIPPLE);
    ctx.line_stipple(1, 0);
    square(&mut ctx, [true; 4]);
    assert_eq!(covered(&ctx).len(), 32 * 32);
}

#[test]
fn wide_points_and_program_point_size() {
    let points = |size: f32, at: (f32, f32)| -> Vec<(u32, u32)> {
        let mut ctx = ctx();
        ctx.point_size(size);
        ctx.begin(gl::POINTS);
        vertex(&mut ctx, at.0, at.1);
        ctx.end();
        draw_ok(&mut ctx);
        covered(&ctx)
    };
    let square_of = |x0: u32, y0: u32, n: u32| -> Vec<(u32, u32)> {
        (y0..y0 + n)
            .flat_map(|y| (x0..x0 + n).map(move |x| (x, y)))
            .collect()
    };
    // GL 2.1 section 3.3: odd sizes centre on the pixel holding the point, even sizes on the
    // nearest pixel corner; the size is rounded (2.6 -> 3).
    assert_eq!(points(3.0, (10.3, 10.7)), square_of(9, 9, 3));
    assert_eq!(points(2.6, (10.3, 10.7)), square_of(9, 9, 3));
    assert_eq!(points(4.0, (10.3, 10.7)), square_of(8, 9, 4));
    // POINT_SIZE_MAX clamps glPointSize's size (the derived size of GL 2.1 section 3.3).
    let mut ctx = self::ctx();
    ctx.point_parameter_f(gl::POINT_SIZE_MAX, 3.0);
    ctx.point_size(7.0);
    ctx.begin(gl::POINTS);
    vertex(&mut ctx, 10.3, 10.7);
    ctx.end();
    draw_ok(&mut ctx);
    assert_eq!(covered(&ctx), square_of(9, 9, 3));
    // gl_PointSize under GL_VERTEX_PROGRAM_POINT_SIZE; glPointSize without it.
    let mut ctx = self::ctx();
    let vs = "void main() { gl_Position = gl_Vertex; gl_PointSize = 5.0; }";
    let fs = "void main() { gl_FragColor = vec4(1.0); }";
    let p = program(&mut ctx, Some(vs), Some(fs));
    ctx.use_program(p);
    ctx.point_size(1.0);
    ctx.begin(gl::POINTS);
    vertex(&mut ctx, 20.5, 20.5);
    ctx.end();
    draw_ok(&mut ctx);
    assert_eq!(covered(&ctx), vec![(20, 20)]);
    ctx.enable(gl::VERTEX_PROGRAM_POINT_SIZE);
    ctx.begin(gl::POINTS);
    vertex(&mut ctx, 40.5, 40.5);
    ctx.end();
    draw_ok(&mut ctx);
    let mut want = vec![(20, 20)];
    want.extend(square_of(38, 38, 5));
    assert_eq!(covered(&ctx), sorted(want));
}

#[test]
fn polygon_stipple_is_window_aligned_and_unpacked_as_a_bitmap() {
    // A checkerboard: bit x of row y is set when x + y is even. Unpacked MSB first (the
    // default), the first byte of an even row holds x = 0..=7 as 0b1010_1010.
    let mut mask = Vec::new();
    for y in 0..32 {
        mask.extend([if y % 2 == 0 { 0xaa } else { 0x55 }; 4]);
    }
    let mut ctx = ctx();
    ctx.polygon_stipple(&mask);
    ctx.enable(gl::POLYGON_STIPPLE);
    // A quad over the whole window, and one offset by (3, 5): the pattern stays put.
    for (dx, dy) in [(0.0, 0.0), (3.0, 5.0)] {
        ctx.clear(gl::COLOR_BUFFER_BIT);
        ctx.begin(gl::QUADS);
        for (x, y) in [(0.0, 0.0), (64.0, 0.0), (64.0, 64.0), (0.0, 64.0)] {
            vertex(&mut ctx, x + dx, y + dy);
        }
        ctx.end();
        draw_ok(&mut ctx);
        let want: Vec<_> = (dy as u32..64)
            .flat_map(|y| (dx as u32..64).map(move |x| (x, y)))
            .filter(|&(x, y)| (x + y) % 2 == 0)
            .collect();
        assert_eq!(covered(&ctx), want, "offset ({dx}, {dy})");
    }
    assert_eq!(ctx.polygon_stipple_len(false), 128);
    let mut back = vec![0u8; ctx.polygon_stipple_len(true)];
    ctx.get_polygon_stipple(&mut back);
    assert_eq!(back, mask);
    // LSB first: the same bytes are the other checkerboard.
    ctx.pixel_store_i(gl::UNPACK_LSB_FIRST, 1);
    ctx.polygon_stipple(&mask);
    ctx.clear(gl::COLOR_BUFFER_BIT);
    ctx.begin(gl::QUADS);
    for (x, y) in [(0.0, 0.0), (64.0, 0.0), (64.0, 64.0), (0.0, 64.0)] {
        vertex(&mut ctx, x, y);
    }
    ctx.end();
    let got = covered(&ctx);
    assert!(got.iter().all(|&(x, y)| (x + y) % 2 == 1));
    assert_eq!(got.len(), 64 * 32);
    // Lines are not polygon-stippled; a short mask is GL_INVALID_OPERATION.
    ctx.clear(gl::COLOR_BUFFER_BIT);
    lines(&mut ctx, gl::LINES, &[(4.5, 10.5), (36.5, 10.5)]);
    assert_eq!(covered(&ctx).len(), 32);
    ctx.polygon_stipple(&mask[..100]);
    assert_eq!(
        ctx.get_error(),
        Some(tessera_engine::GlError::InvalidOperation)
    );
    ctx.pixel_store_i(gl::UNPACK_SKIP_ROWS, i32::MAX);
    ctx.pixel_store_i(gl::UNPACK_ROW_LENGTH, i32::MAX);
    ctx.polygon_stipple(&mask);
    assert_eq!(
        ctx.get_error(),
        Some(tessera_engine::GlError::InvalidOperation)
    );
}

/// Alpha of pixel (x, y), blended as SRC_ALPHA, ONE_MINUS_SRC_ALPHA in white over black:
/// the red channel is 255 * coverage.
fn coverage_at(ctx: &Context, x: u32, y: u32) -> f64 {
    f64::from(ctx.read_pixels_rgba8(x, y, 1, 1)[0]) / 255.0
}

fn smooth_ctx() -> Context {
    let mut ctx = ctx();
    ctx.enable(gl::BLEND);
    ctx.blend_func(gl::SRC_ALPHA, gl::ONE_MINUS_SRC_ALPHA);
    ctx
}

#[test]
fn smooth_lines_cover_the_pixel_area_of_their_rectangle() {
    // GL 2.1 section 3.4.2: the line is a rectangle of the line's width centred on the
    // segment. Width 1 at y = 10.5 from x = 4.5 to 20.5: row 10 is covered fully from x = 5
    // to 19, half at x = 4 and 20; nothing above or below. Tolerance: half a step of the
    // 8-bit colour buffer.
    let mut ctx = smooth_ctx();
    ctx.enable(gl::LINE_SMOOTH);
    lines(&mut ctx, gl::LINES, &[(4.5, 10.5), (20.5, 10.5)]);
    for x in 0..30 {
        let want = match x {
            5..=19 => 1.0,
            4 | 20 => 0.5,
            _ => 0.0,
        };
        for (y, w) in [(9, 0.0), (10, want), (11, 0.0)] {
            let got = coverage_at(&ctx, x, y);
            assert!((got - w).abs() <= 0.5 / 255.0, "({x}, {y}): {got} vs {w}");
        }
    }
    // Width 2 at y = 10.0: rows 9 and 10 fully (x 5..=19).
    let mut ctx = smooth_ctx();
    ctx.enable(gl::LINE_SMOOTH);
    ctx.line_width(2.0);
    lines(&mut ctx, gl::LINES, &[(4.5, 10.0), (20.5, 10.0)]);
    for y in [9, 10] {
        let got = coverage_at(&ctx, 12, y);
        assert!((got - 1.0).abs() <= 0.5 / 255.0, "{got}");
        let got = coverage_at(&ctx, 4, y);
        assert!((got - 0.5).abs() <= 0.5 / 255.0, "{got}");
    }
    // A diagonal line's total coverage is its area, length * width (sqrt(800) * 1.5);
    // tolerance 1 % for the 8-bit rounding of about 140 edge pixels.
    let mut ctx = smooth_ctx();
    ctx.enable(gl::LINE_SMOOTH);
    ctx.line_width(1.5);
    lines(&mut ctx, gl::LINES, &[(10.2, 10.7), (30.2, 30.7)]);
    let total: f64 = (0..W)
        .flat_map(|y| (0..W).map(move |x| (x, y)))
        .map(|(x, y)| coverage_at(&ctx, x, y))
        .sum();
    let want = 800f64.sqrt() * 1.5;
    assert!((total - want).abs() <= 0.01 * want, "{total} vs {want}");
}

/// The area of the unit pixel square at (x, y) inside the disc of radius r about (cx, cy),
/// by a 400x400 midpoint grid (error below 1e-3 for these sizes).
fn disc_area(cx: f64, cy: f64, r: f64, x: u32, y: u32) -> f64 {
    let n = 400;
    let mut inside = 0;
    for j in 0..n {
        for i in 0..n {
            let px = f64::from(x) + (f64::from(i) + 0.5) / f64::from(n) - cx;
            let py = f64::from(y) + (f64::from(j) + 0.5) / f64::from(n) - cy;
            inside += u32::from(px * px + py * py <= r * r);
        }
    }
    f64::from(inside) / f64::from(n * n)
}

#[test]
fn smooth_points_cover_the_pixel_area_of_their_disc() {
    // A disc of diameter 5 about (20.3, 20.6). Coverage is sampled on an 8x8 grid per
    // pixel: a pixel the circle crosses may be off by the samples of the grid cells the
    // arc cuts, under 1/8; the total within 2 % of pi r^2.
    let (cx, cy, size) = (20.3, 20.6, 5.0);
    let mut ctx = smooth_ctx();
    ctx.enable(gl::POINT_SMOOTH);
    ctx.point_size(size as f32);
    ctx.begin(gl::POINTS);
    vertex(&mut ctx, cx as f32, cy as f32);
    ctx.end();
    draw_ok(&mut ctx);
    let mut total = 0.0;
    for y in 14..28 {
        for x in 14..28 {
            let got = coverage_at(&ctx, x, y);
            let want = disc_area(cx, cy, size / 2.0, x, y);
            assert!((got - want).abs() <= 0.125, "({x}, {y}): {got} vs {want}");
            total += got;
        }
    }
    let want = std::f64::consts::PI * (size / 2.0) * (size / 2.0);
    assert!((total - want).abs() <= 0.02 * want, "{total} vs {want}");
}

#[test]
fn point_sprites_replace_texture_coordinates_per_unit() {
    // GL_COORD_REPLACE on unit 0: gl_TexCoord[0] = (s, t, 0, 1) across the sprite, with t
    // from the top (GL_UPPER_LEFT); unit 1 keeps the vertex's coordinate.
    let mut ctx = ctx();
    let fs = "void main() { gl_FragColor = vec4(gl_TexCoord[0].st, gl_TexCoord[1].s, gl_TexCoord[0].q); }";
    let vs = "void main() { gl_Position = gl_Vertex; gl_TexCoord[0] = vec4(0.25); gl_TexCoord[1] = vec4(0.75); }";
    let p = program(&mut ctx, Some(vs), Some(fs));
    ctx.use_program(p);
    ctx.enable(gl::POINT_SPRITE);
    ctx.tex_env_i(gl::POINT_SPRITE, gl::COORD_REPLACE, 1);
    ctx.point_size(8.0);
    ctx.begin(gl::POINTS);
    vertex(&mut ctx, 20.0, 20.0);
    ctx.end();
    draw_ok(&mut ctx);
    // The 8x8 sprite covers pixels 16..=23; pixel (16 + i, 16 + j) has s = (i + 0.5) / 8,
    // t = 1 - (j + 0.5) / 8. Tolerance: half an 8-bit step plus f32 plane rounding.
    for j in 0..8 {
        for i in 0..8 {
            let v = ctx.read_pixels_rgba8(16 + i, 16 + j, 1, 1);
            let s = (f64::from(i) + 0.5) / 8.0;
            let t = 1.0 - (f64::from(j) + 0.5) / 8.0;
            let want = [s, t, 0.75, 1.0].map(|c| (c * 255.0).round() as i32);
            let got = [v[0], v[1], v[2], v[3]].map(i32::from);
            for k in 0..4 {
                assert!(
                    (got[k] - want[k]).abs() <= 1,
                    "({i}, {j}): {got:?} vs {want:?}"
                );
            }
        }
    }
}

// ---------------------------------------------------------------------------------------
// Against llvmpipe, where GL leaves the pixels to the implementation: the scenes of
// `tools/rastermodes_ref.c`, whose images are in `tests/reference/llvmpipe/rastermodes/`
// (regenerate with `tools/rastermodes_ref.sh`).

/// A reference image: RGBA8, bottom row first.
fn reference(name: &str) -> Vec<u8> {
    let path = format!(
        "{}/../tests/reference/llvmpipe/rastermodes/{name}.pam",
        env!("CARGO_MANIFEST_DIR")
    );
    let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let header = b"ENDHDR\n";
    let at = bytes
        .windows(header.len())
        .position(|w| w == header)
        .unwrap_or_else(|| panic!("{path}: no PAM header"));
    let data = bytes[at + header.len()..].to_vec();
    assert_eq!(data.len(), (W * W * 4) as usize, "{path}");
    data
}

/// The scenes of `tools/rastermodes_ref.c`, drawn the same way.
fn reference_scene(name: &str) -> Context {
    let mut ctx = ctx();
    let segments = |ctx: &mut Context, l: &[[f32; 5]]| {
        for s in l {
            ctx.line_width(s[0]);
            lines(ctx, gl::LINES, &[(s[1], s[2]), (s[3], s[4])]);
        }
    };
    match name {
        "wide_lines" => segments(
            &mut ctx,
            &[
                [3.0, 4.5, 10.5, 44.5, 30.5],
                [2.0, 10.3, 4.2, 25.7, 50.1],
                [5.0, 30.2, 60.1, 60.6, 40.3],
                [1.0, 2.7, 58.2, 22.1, 40.9],
            ],
        ),
        "smooth_lines" => {
            ctx.enable(gl::BLEND);
            ctx.blend_func(gl::SRC_ALPHA, gl::ONE_MINUS_SRC_ALPHA);
            ctx.enable(gl::LINE_SMOOTH);
            segments(
                &mut ctx,
                &[
                    [1.0, 4.5, 10.5, 44.5, 30.5],
                    [1.5, 10.3, 4.2, 25.7, 50.1],
                    [3.0, 30.2, 60.1, 60.6, 40.3],
                    [2.0, 40.5, 4.0, 60.5, 20.0],
                ],
            );
        }
        "smooth_points" => {
            ctx.enable(gl::BLEND);
            ctx.blend_func(gl::SRC_ALPHA, gl::ONE_MINUS_SRC_ALPHA);
            ctx.enable(gl::POINT_SMOOTH);
            for [size, x, y] in [
                [1.5, 8.3, 8.6],
                [3.0, 20.5, 10.5],
                [5.5, 40.2, 12.7],
                [8.0, 12.0, 40.0],
                [12.3, 44.4, 44.1],
            ] {
                ctx.point_size(size);
                ctx.begin(gl::POINTS);
                vertex(&mut ctx, x, y);
                ctx.end();
                draw_ok(&mut ctx);
            }
        }
        "polygon_lines" => {
            ctx.polygon_mode(gl::FRONT_AND_BACK, gl::LINE);
            ctx.begin(gl::QUADS);
            vertex(&mut ctx, 32.3, 4.1);
            ctx.edge_flag(false);
            vertex(&mut ctx, 58.7, 30.2);
            ctx.edge_flag(true);
            vertex(&mut ctx, 33.1, 57.9);
            vertex(&mut ctx, 6.2, 31.4);
            ctx.end();
            ctx.begin(gl::TRIANGLES);
            vertex(&mut ctx, 20.2, 20.7);
            vertex(&mut ctx, 44.9, 24.3);
            vertex(&mut ctx, 30.6, 44.8);
            ctx.end();
            draw_ok(&mut ctx);
        }
        _ => unreachable!("no scene {name}"),
    }
    ctx
}

/// Per-pixel red channel (the scenes are white on black) of ours and llvmpipe's.
fn red_channels(name: &str) -> (Vec<u8>, Vec<u8>) {
    let ours = reference_scene(name).read_pixels_rgba8(0, 0, W, W);
    let theirs = reference(name);
    let red = |v: &[u8]| v.chunks(4).map(|p| p[0]).collect::<Vec<_>>();
    (red(&ours), red(&theirs))
}

/// For aliased scenes: pixels set in one image whose 3x3 neighbourhood in the other is
/// empty (a fragment more than one pixel away from any of the other's), and pixels that
/// differ at all.
fn coverage_distance(a: &[u8], b: &[u8]) -> (usize, usize) {
    let at = |v: &[u8], x: i32, y: i32| {
        (0..W as i32).contains(&x)
            && (0..W as i32).contains(&y)
            && v[(y * W as i32 + x) as usize] != 0
    };
    let mut far = 0;
    let mut differ = 0;
    for y in 0..W as i32 {
        for x in 0..W as i32 {
            let (pa, pb) = (at(a, x, y), at(b, x, y));
            differ += usize::from(pa != pb);
            let near = |v: &[u8]| (-1..=1).any(|dy| (-1..=1).any(|dx| at(v, x + dx, y + dy)));
            if (pa && !near(b)) || (pb && !near(a)) {
                far += 1;
            }
        }
    }
    (far, differ)
}

#[test]
fn aliased_lines_and_outlines_match_llvmpipe_to_a_pixel() {
    // GL fixes the fragment count of each column (row) of a wide line and the diamond rule
    // of its centre line, but llvmpipe draws wide lines as two triangles, so single pixels
    // at the ends and where a column's centre lies near a diamond's boundary may move by one
    // pixel. Measured when the test was written: 1 differing pixel in each scene (of 373 and
    // 149 lit). Tolerance: no fragment of either image more than one pixel from the other's,
    // and at most 4 differing pixels per scene (for another Mesa version's end pixels).
    for name in ["wide_lines", "polygon_lines"] {
        let (ours, theirs) = red_channels(name);
        let (far, differ) = coverage_distance(&ours, &theirs);
        let lit = theirs.iter().filter(|&&v| v != 0).count();
        println!("{name}: {differ} of {lit} lit pixels differ, {far} more than a pixel away");
        assert_eq!(far, 0, "{name}");
        assert!(differ <= 4, "{name}: {differ} differ");
    }
}

#[test]
fn smooth_lines_match_llvmpipe_coverage() {
    // GL defines smooth coverage as the area of the pixel inside the line's rectangle;
    // Tessera computes that area exactly, llvmpipe approximates it (measured when the test
    // was written: total coverage 275.37 against 276.68, largest pixel difference 0.075).
    // Tolerance: the total within 2 % and every pixel within 0.125 (the measured difference
    // and half of it again, for another Mesa version's rounding).
    let (ours, theirs) = red_channels("smooth_lines");
    let sum = |v: &[u8]| v.iter().map(|&c| f64::from(c) / 255.0).sum::<f64>();
    let (so, st) = (sum(&ours), sum(&theirs));
    let max = ours
        .iter()
        .zip(&theirs)
        .map(|(&a, &b)| (f64::from(a) - f64::from(b)).abs() / 255.0)
        .fold(0.0, f64::max);
    println!(
        "smooth_lines: coverage {so:.2} vs llvmpipe {st:.2}, largest pixel difference {max:.3}"
    );
    assert!((so - st).abs() <= 0.02 * st, "{so} vs {st}");
    assert!(max <= 0.125, "{max}");
}

#[test]
fn smooth_points_cover_what_llvmpipe_lights() {
    // llvmpipe (Mesa 22.3.6) draws GL_POINT_SMOOTH points as aliased discs: a pixel is lit
    // fully when its centre is inside, so per-pixel values cannot be compared with a
    // coverage. What must agree: the pixels it lights have coverage here, the pixels fully
    // inside the disc here are lit there, and the totals (both near the discs' area) within
    // 5 % (measured when the test was written: 201.58 against 208.00, 3.1 %).
    let (ours, theirs) = red_channels("smooth_points");
    let sum = |v: &[u8]| v.iter().map(|&c| f64::from(c) / 255.0).sum::<f64>();
    let (so, st) = (sum(&ours), sum(&theirs));
    println!("smooth_points: coverage {so:.2} vs llvmpipe {st:.2}");
    for (i, (&a, &b)) in ours.iter().zip(&theirs).enumerate() {
        let (x, y) = (i as u32 % W, i as u32 / W);
        assert!(
            b == 0 || a > 0,
            "({x}, {y}) lit by llvmpipe, coverage 0 here"
        );
        assert!(
            a < 255 || b == 255,
            "({x}, {y}) covered fully here, dark in llvmpipe"
        );
    }
    assert!((so - st).abs() <= 0.05 * st, "{so} vs {st}");
}

#[test]
fn fixed_function_sprites_texture_with_replaced_coordinates() {
    // Program 0, texture unit 0 with 2x2 texels (red, green / blue, white; NEAREST),
    // GL_MODULATE with white: with GL_COORD_REPLACE the 8x8 sprite about (20, 20) shows the
    // whole texture, s left to right and t from the top (GL_UPPER_LEFT): its top-left
    // quarter is texel (0, 0) red, top-right green, bottom-left blue, bottom-right white.
    // Without it every fragment has the vertex's coordinate (0, 0): red.
    let draw = |replace: bool| -> Context {
        let mut ctx = self::ctx();
        let tex = ctx.gen_textures(1)[0];
        ctx.bind_texture(gl::TEXTURE_2D, tex);
        let texels: [u8; 16] = [
            255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 255,
        ];
        ctx.tex_image_2d(
            gl::TEXTURE_2D,
            0,
            gl::RGBA as i32,
            2,
            2,
            0,
            gl::RGBA,
            gl::UNSIGNED_BYTE,
            tessera_engine::Pixels::U8(&texels),
        );
        ctx.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_MIN_FILTER, gl::NEAREST as i32);
        ctx.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_MAG_FILTER, gl::NEAREST as i32);
        ctx.enable(gl::TEXTURE_2D);
        ctx.enable(gl::POINT_SPRITE);
        ctx.tex_env_i(gl::POINT_SPRITE, gl::COORD_REPLACE, i32::from(replace));
        ctx.point_size(8.0);
        ctx.begin(gl::POINTS);
        ctx.tex_coord_2f(0.0, 0.0);
        vertex(&mut ctx, 20.0, 20.0);
        ctx.end();
        draw_ok(&mut ctx);
        ctx
    };
    let px = |ctx: &Context, x: u32, y: u32| -> [u8; 4] {
        let v = ctx.read_pixels_rgba8(x, y, 1, 1);
        [v[0], v[1], v[2], v[3]]
    };
    let ctx = draw(true);
    let (red, green, blue, white) = (
        [255, 0, 0, 255],
        [0, 255, 0, 255],
        [0, 0, 255, 255],
        [255, 255, 255, 255],
    );
    // Window rows 20..=23 are the top half of the sprite (t < 1/2 from the top).
    assert_eq!(px(&ctx, 17, 22), red);
    assert_eq!(px(&ctx, 22, 22), green);
    assert_eq!(px(&ctx, 17, 17), blue);
    assert_eq!(px(&ctx, 22, 17), white);
    let ctx = draw(false);
    for (x, y) in [(17, 22), (22, 22), (17, 17), (22, 17)] {
        assert_eq!(px(&ctx, x, y), red, "({x}, {y})");
    }
}

#[test]
fn stipples_and_modes_compile_into_display_lists() {
    // A list holds the stipple image as unpacked when it was compiled (GL 2.1 section 5.4),
    // the line stipple and the polygon mode; executing it later, under other pixel-store
    // state, draws as the direct calls would have.
    let mut ctx = ctx();
    let mut mask = Vec::new();
    for y in 0..32 {
        mask.extend([if y % 2 == 0 { 0xaa } else { 0x55 }; 4]);
    }
    let list = ctx.gen_lists(1);
    ctx.new_list(list, gl::COMPILE);
    ctx.polygon_stipple(&mask);
    ctx.line_stipple(1, 0x00ff);
    ctx.polygon_mode(gl::FRONT_AND_BACK, gl::LINE);
    ctx.end_list();
    assert_eq!(ctx.get_error(), None);
    // Nothing changed yet (GL_COMPILE).
    assert_eq!(ctx.get_integerv(gl::LINE_STIPPLE_PATTERN), vec![0xffff]);
    ctx.pixel_store_i(gl::UNPACK_LSB_FIRST, 1);
    ctx.call_list(list);
    assert_eq!(ctx.get_integerv(gl::LINE_STIPPLE_PATTERN), vec![0x00ff]);
    let mut back = vec![0u8; 128];
    ctx.get_polygon_stipple(&mut back);
    assert_eq!(back, mask);
    // The outline of the square, stippled 8 on, 8 off from its first edge.
    ctx.enable(gl::LINE_STIPPLE);
    square(&mut ctx, [true, false, false, false]);
    draw_ok(&mut ctx);
    let want: Vec<_> = (0..32u32)
        .filter(|n| n % 16 < 8)
        .map(|n| (8 + n, 8))
        .collect();
    assert_eq!(covered(&ctx), want);
}
