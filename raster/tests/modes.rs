//! Polygon modes, polygon offset on float depth, and edge flags through clipping, at the
//! rasterizer's API, against values computed by hand from GL 2.1 sections 2.14.8, 3.4 and
//! 3.5 (the engine's `tests/rasterization_modes.rs` covers the GL calls end to end).

mod common;
use common::*;
use tessera_raster::pipeline_state::*;
use tessera_raster::{DrawError, FragInput, Renderer};

/// Covered pixels (red channel above zero is not used: the F32 buffer is cleared to -1).
fn drawn(fb: &tessera_raster::Framebuffer, w: i32, h: i32) -> Vec<(i32, i32)> {
    let mut v = Vec::new();
    for y in 0..h {
        for x in 0..w {
            if fb.pixel(0, x, y).expect("in bounds")[0] != -1.0 {
                v.push((x, y));
            }
        }
    }
    v
}

/// The square with corners at pixel centres (4.5, 4.5) and (20.5, 20.5), counter-clockwise,
/// as one `Quads` primitive with one attribute per vertex.
fn square(attrs: [f32; 4]) -> Scene {
    let mut s = Scene::new(PrimitiveMode::Quads, 1, 32, 32, fs_inputs);
    let corners = [(4.5, 4.5), (20.5, 4.5), (20.5, 20.5), (4.5, 20.5)];
    for ((x, y), a) in corners.into_iter().zip(attrs) {
        s.vertex_window(32, 32, x, y, 0.0, 1.0, &[a]);
    }
    s
}

#[test]
fn line_mode_draws_flagged_edges_with_the_polygons_inputs() {
    let r = Renderer::new(2).unwrap();
    // Bottom edge (+x) row 4, x 4..=19; right edge (+y) column 20, y 4..=19; top edge (-x)
    // row 20, x 5..=20; left edge (-y) column 4, y 5..=20 (diamond exit: the start pixel of
    // each edge, not the end one). Edge flags: vertex 2 begins the top edge, off.
    let mut s = square([0.25; 4]);
    s.state.polygon_mode = [PolygonMode::Line; 2];
    s.edge_flags = Some(vec![true, true, false, true]);
    let mut fb = f32_fb(32, 32);
    fb.clear_color(0, [-1.0; 4], [true; 4], None);
    s.draw_on(&r, &mut fb).unwrap();
    let mut want: Vec<(i32, i32)> = (4..20).map(|x| (x, 4)).collect();
    want.extend((4..20).map(|y| (20, y)));
    want.extend((5..21).map(|y| (4, y)));
    want.sort_by_key(|&(x, y)| (y, x));
    assert_eq!(drawn(&fb, 32, 32), want);
    // The interpolated input reaches the lines: 0.25 everywhere.
    assert_eq!(fb.pixel(0, 10, 4).unwrap()[0], 0.25);
    // Wrong flag count is refused before anything is drawn.
    s.edge_flags = Some(vec![true; 3]);
    assert!(matches!(
        s.draw_on(&r, &mut fb),
        Err(DrawError::BadState(_))
    ));
}

#[test]
fn back_faces_in_line_mode_take_the_back_inputs_and_flat_colour() {
    let r = Renderer::new(1).unwrap();
    // Clockwise, so back-facing with the default CCW front face; input slot 4 is the front
    // colour, slot 5 the back one. Front faces filled, back faces as lines.
    let mut s = Scene::new(PrimitiveMode::Triangles, 2, 32, 32, fs_inputs);
    s.inputs = vec![FragInput {
        front: 4,
        back: Some(5),
        color: true,
        clamp: true,
        sprite_coord: None,
    }];
    for (x, y, back) in [(4.5, 4.5, 0.1), (4.5, 20.5, 0.2), (20.5, 4.5, 0.9)] {
        s.vertex_window(32, 32, x, y, 0.0, 1.0, &[0.5, back]);
    }
    s.state.two_side = true;
    s.state.shade_model = ShadeModel::Flat;
    s.state.polygon_mode = [PolygonMode::Fill, PolygonMode::Line];
    let mut fb = f32_fb(32, 32);
    fb.clear_color(0, [-1.0; 4], [true; 4], None);
    s.draw_on(&r, &mut fb).unwrap();
    let got = drawn(&fb, 32, 32);
    // The left edge (4.5, 4.5) -> (4.5, 20.5) is column 4, y 4..=19; no interior pixel.
    assert!((4..20).all(|y| got.contains(&(4, y))), "{got:?}");
    assert!(!got.contains(&(8, 8)));
    // Flat: every fragment has the provoking (last) vertex's back colour.
    for &(x, y) in &got {
        assert_eq!(fb.pixel(0, x, y).unwrap()[0], 0.9, "({x}, {y})");
    }
}

#[test]
fn a_user_clip_plane_adds_a_boundary_edge_and_keeps_cut_flags() {
    let r = Renderer::new(1).unwrap();
    // Keep x_ndc <= 0 (window x <= 16): the square is cut at x = 16, the cut-off parts of
    // the bottom and top edges keep their flags (bottom on, top off) and the new edge along
    // the plane, from (16, 4.5) up to (16, 20.5), is a boundary edge. At x = 16 exactly the
    // perturbed line (x = 16 - e) lies in column 15.
    let mut s = square([0.5; 4]);
    s.state.polygon_mode = [PolygonMode::Line; 2];
    s.state.clip_planes = vec![[-1.0, 0.0, 0.0, 0.0]];
    s.edge_flags = Some(vec![true, true, false, true]);
    let mut fb = f32_fb(32, 32);
    fb.clear_color(0, [-1.0; 4], [true; 4], None);
    s.draw_on(&r, &mut fb).unwrap();
    let got = drawn(&fb, 32, 32);
    // Bottom edge from x 4.5 to 16: x 4..=15 in row 4.
    assert!((4..16).all(|x| got.contains(&(x, 4))), "{got:?}");
    // The clip edge: column 15, rows 4..=19 or 5..=20 (it runs up from row 4's diamond).
    assert!((5..20).all(|y| got.contains(&(15, y))), "{got:?}");
    // The top edge (flag off) is not drawn, nor anything right of the plane.
    assert!(!got.contains(&(10, 20)), "{got:?}");
    assert!(got.iter().all(|&(x, _)| x <= 16), "{got:?}");
}

#[test]
fn point_mode_and_offset_on_float_depth() {
    let r = Renderer::new(1).unwrap();
    // Flat square at window depth 0.75 (NDC 0.5): DZ = 0, so the offset is r * units with
    // r = 2^(e - 23), e = -1 the exponent of 0.75 (GL 4.x's rule for float depth).
    let mut s = Scene::new(PrimitiveMode::Quads, 1, 32, 32, fs_inputs);
    for (x, y) in [(4.5, 4.5), (20.5, 4.5), (20.5, 20.5), (4.5, 20.5)] {
        s.vertex_window(32, 32, x, y, 0.5, 1.0, &[1.0]);
    }
    s.state.depth = Some(DepthState {
        func: CompareFunc::Always,
        write: true,
    });
    s.state.polygon_mode = [PolygonMode::Point; 2];
    s.state.polygon_offset = PolygonOffset {
        factor: 3.0,
        units: 5.0,
        point: true,
        line: false,
        fill: false,
    };
    let mut fb = f32_fb(32, 32);
    fb.clear_color(0, [-1.0; 4], [true; 4], None);
    fb.clear_depth(1.0, None);
    s.draw_on(&r, &mut fb).unwrap();
    assert_eq!(drawn(&fb, 32, 32), vec![(4, 4), (20, 4), (4, 20), (20, 20)]);
    let depth = fb.read_depth(Rect::new(4, 4, 1, 1)).expect("in bounds")[0];
    let want = 0.75 + 5.0 * 2f64.powi(-24);
    // The offset is added in f64 and stored as f32: exact here (0.75 + 5 * 2^-24 is an f32).
    assert_eq!(f64::from(depth), want);
    // With a slope: depth 0.25 .. 0.75 over x = 4.5 .. 20.5 (dz/dx = 1/32); filled and
    // offset by factor 2: 2/32 + 5 * 2^(-1 - 23) (largest depth 0.75).
    let mut s = Scene::new(PrimitiveMode::Quads, 1, 32, 32, fs_inputs);
    for (x, y) in [(4.5, 4.5), (20.5, 4.5), (20.5, 20.5), (4.5, 20.5)] {
        let z_ndc = if x < 10.0 { -0.5 } else { 0.5 };
        s.vertex_window(32, 32, x, y, z_ndc, 1.0, &[1.0]);
    }
    s.state.depth = Some(DepthState {
        func: CompareFunc::Always,
        write: true,
    });
    s.state.polygon_offset = PolygonOffset {
        factor: 2.0,
        units: 5.0,
        point: false,
        line: false,
        fill: true,
    };
    s.draw_on(&r, &mut fb).unwrap();
    let got = fb.read_depth(Rect::new(12, 10, 1, 1)).expect("in bounds")[0];
    let want = 0.25 + (12.5 - 4.5) / 32.0 + 2.0 / 32.0 + 5.0 * 2f64.powi(-24);
    // f32 plane evaluation: a few ulps of 0.5.
    assert!((f64::from(got) - want).abs() < 1e-6, "{got} vs {want}");
}
