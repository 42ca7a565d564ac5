//! Selection and feedback (GL 2.1 sections 5.2, 5.3) against values computed by hand from
//! the specification: a 100x100 viewport under `glOrtho(0, 100, 0, 100, -1, 1)` maps object
//! x, y to the same window x, y and object z to window z = (1 - z) / 2.
//!
//! Tolerances: window coordinates go through the f32 vertex kernel and the f64 clipper;
//! `EPS` = 1e-4 is a few f32 ulps of values up to 100. Colours are exact inputs or midpoints
//! of them, compared with the same `EPS`. Selection depths are window z scaled by 2^32 - 1;
//! a 1-ulp f32 error in z is up to 2^32 * 6e-8 = 256, so `Z_EPS` = 1024.

use tessera_engine::{gl, Context, GlError, Pixels};

const EPS: f32 = 1e-4;
const Z_EPS: i64 = 1024;

fn ctx() -> Context {
    let mut c = Context::with_framebuffer(100, 100, true);
    c.matrix_mode(gl::PROJECTION);
    c.ortho(0.0, 100.0, 0.0, 100.0, -1.0, 1.0);
    c.matrix_mode(gl::MODELVIEW);
    c
}

fn close(got: &[f32], want: &[f32]) {
    assert_eq!(got.len(), want.len(), "got {got:?}\nwant {want:?}");
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        assert!((g - w).abs() <= EPS, "value {i}: got {g}, want {w}\n{got:?}");
    }
}

fn tok(t: u32) -> f32 {
    t as f32
}

#[test]
fn triangle_in_3d_color_feedback() {
    let mut c = ctx();
    c.feedback_buffer(100, gl::GL_3D_COLOR);
    assert_eq!(c.render_mode(gl::FEEDBACK), 0);
    c.begin(gl::TRIANGLES);
    c.color_4f(1.0, 0.0, 0.0, 1.0);
    c.vertex_3f(10.0, 10.0, 0.0);
    c.color_4f(0.0, 1.0, 0.0, 0.5);
    c.vertex_3f(90.0, 10.0, 0.5);
    c.color_4f(0.0, 0.0, 1.0, 0.25);
    c.vertex_3f(50.0, 80.0, -0.5);
    c.end();
    let n = c.render_mode(gl::RENDER);
    assert_eq!(c.get_error(), None);
    #[rustfmt::skip]
    let want = [
        tok(gl::POLYGON_TOKEN), 3.0,
        10.0, 10.0, 0.5, 1.0, 0.0, 0.0, 1.0,
        90.0, 10.0, 0.25, 0.0, 1.0, 0.0, 0.5,
        50.0, 80.0, 0.75, 0.0, 0.0, 1.0, 0.25,
    ];
    assert_eq!(n, want.len() as i32);
    close(c.feedback_values(), &want);
    // Nothing was rasterized.
    assert!(c.read_pixels_rgba8(0, 0, 100, 100).iter().all(|&b| b == 0));
}

/// The vertices of `got` (POLYGON_TOKEN, n, then `stride` values each) rotated so that the
/// one closest to `first` leads: the specification does not say where a clipped polygon
/// starts, only its vertices in order.
fn rotated(got: &[f32], stride: usize, first: &[f32]) -> Vec<f32> {
    let n = got[1] as usize;
    let verts: Vec<&[f32]> = got[2..].chunks(stride).take(n).collect();
    let d = |v: &[f32]| (v[0] - first[0]).abs() + (v[1] - first[1]).abs();
    let start = (0..n)
        .min_by(|&a, &b| d(verts[a]).total_cmp(&d(verts[b])))
        .unwrap_or(0);
    let mut out = got[..2].to_vec();
    for k in 0..n {
        out.extend_from_slice(verts[(start + k) % n]);
    }
    out
}

#[test]
fn clipped_polygon_reports_its_clipped_vertices() {
    let mut c = ctx();
    c.feedback_buffer(100, gl::GL_3D_COLOR);
    c.render_mode(gl::FEEDBACK);
    c.begin(gl::TRIANGLES);
    c.color_3f(1.0, 0.0, 0.0);
    c.vertex_2f(50.0, 10.0);
    c.color_3f(0.0, 1.0, 0.0);
    c.vertex_2f(150.0, 10.0);
    c.color_3f(0.0, 0.0, 1.0);
    c.vertex_2f(50.0, 90.0);
    c.end();
    let n = c.render_mode(gl::RENDER);
    // x = 100 cuts edge 0-1 at its midpoint (100, 10) and edge 1-2 at its midpoint (100, 50);
    // colours interpolate by the same parameter.
    #[rustfmt::skip]
    let want = [
        tok(gl::POLYGON_TOKEN), 4.0,
        50.0, 10.0, 0.5, 1.0, 0.0, 0.0, 1.0,
        100.0, 10.0, 0.5, 0.5, 0.5, 0.0, 1.0,
        100.0, 50.0, 0.5, 0.0, 0.5, 0.5, 1.0,
        50.0, 90.0, 0.5, 0.0, 0.0, 1.0, 1.0,
    ];
    assert_eq!(n, want.len() as i32);
    close(&rotated(c.feedback_values(), 7, &[50.0, 10.0]), &want);
}

#[test]
fn points_lines_pass_through_and_vertex_types() {
    let mut c = ctx();
    c.feedback_buffer(100, gl::GL_2D);
    c.render_mode(gl::FEEDBACK);
    c.begin(gl::POINTS);
    c.vertex_2f(1.0, 2.0);
    c.vertex_2f(-5.0, 2.0); // outside the view volume: points are dropped, not clipped
    c.end();
    c.pass_through(7.5);
    c.begin(gl::LINE_STRIP);
    c.vertex_2f(10.0, 10.0);
    c.vertex_2f(20.0, 10.0);
    c.vertex_2f(20.0, 30.0);
    c.end();
    c.begin(gl::LINES);
    c.vertex_2f(0.0, 50.0);
    c.vertex_2f(200.0, 50.0); // clipped at x = 100
    c.vertex_2f(5.0, 5.0);
    c.vertex_2f(6.0, 6.0);
    c.end();
    let n = c.render_mode(gl::RENDER);
    #[rustfmt::skip]
    let want = [
        tok(gl::POINT_TOKEN), 1.0, 2.0,
        tok(gl::PASS_THROUGH_TOKEN), 7.5,
        tok(gl::LINE_RESET_TOKEN), 10.0, 10.0, 20.0, 10.0,
        tok(gl::LINE_TOKEN), 20.0, 10.0, 20.0, 30.0,
        tok(gl::LINE_RESET_TOKEN), 0.0, 50.0, 100.0, 50.0,
        tok(gl::LINE_RESET_TOKEN), 5.0, 5.0, 6.0, 6.0,
    ];
    assert_eq!(n, want.len() as i32);
    close(c.feedback_values(), &want);

    // GL_3D_COLOR_TEXTURE and GL_4D_COLOR_TEXTURE: texture coordinates after the texture
    // matrix (a translation by 0.5 in s), on a unit with a complete texture (the engine's
    // fixed-function stage writes the coordinates only of units that sample).
    for (ty, four) in [(gl::GL_3D_COLOR_TEXTURE, false), (gl::GL_4D_COLOR_TEXTURE, true)] {
        let mut c = ctx();
        let tex = c.gen_textures(1)[0];
        c.bind_texture(gl::TEXTURE_2D, tex);
        c.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_MIN_FILTER, gl::NEAREST as i32);
        c.tex_image_2d(
            gl::TEXTURE_2D,
            0,
            gl::RGBA as i32,
            1,
            1,
            0,
            gl::RGBA,
            gl::UNSIGNED_BYTE,
            Pixels::U8(&[255; 4]),
        );
        c.enable(gl::TEXTURE_2D);
        c.matrix_mode(gl::TEXTURE);
        c.translate_f(0.5, 0.0, 0.0);
        c.feedback_buffer(100, ty);
        c.render_mode(gl::FEEDBACK);
        c.begin(gl::POINTS);
        c.color_4f(0.25, 0.5, 0.75, 1.0);
        c.tex_coord_2f(0.25, 0.5);
        c.vertex_3f(30.0, 40.0, 0.0);
        c.end();
        c.render_mode(gl::RENDER);
        let mut want = vec![tok(gl::POINT_TOKEN), 30.0, 40.0, 0.5];
        if four {
            want.push(1.0); // clip w
        }
        want.extend_from_slice(&[0.25, 0.5, 0.75, 1.0, 0.75, 0.5, 0.0, 1.0]);
        close(c.feedback_values(), &want);
    }
}

#[test]
fn lighting_colours_and_culling() {
    let mut c = ctx();
    // Light 0 along +z on the default material with normal +z: 0.2*0.2 + 0.8 = 0.84 (the
    // same value the crate's documentation example renders).
    c.enable(gl::LIGHTING);
    c.enable(gl::LIGHT0);
    c.enable(gl::CULL_FACE);
    c.feedback_buffer(200, gl::GL_3D_COLOR);
    c.render_mode(gl::FEEDBACK);
    c.normal_3f(0.0, 0.0, 1.0);
    c.begin(gl::TRIANGLES);
    // Counter-clockwise: front, kept.
    c.vertex_2f(10.0, 10.0);
    c.vertex_2f(20.0, 10.0);
    c.vertex_2f(10.0, 20.0);
    // Clockwise: back, culled.
    c.vertex_2f(10.0, 10.0);
    c.vertex_2f(10.0, 20.0);
    c.vertex_2f(20.0, 10.0);
    c.end();
    c.render_mode(gl::RENDER);
    let l = 0.84;
    #[rustfmt::skip]
    let want = [
        tok(gl::POLYGON_TOKEN), 3.0,
        10.0, 10.0, 0.5, l, l, l, 1.0,
        20.0, 10.0, 0.5, l, l, l, 1.0,
        10.0, 20.0, 0.5, l, l, l, 1.0,
    ];
    close(c.feedback_values(), &want);
}

#[test]
fn overflow_returns_minus_one_and_keeps_the_prefix() {
    let mut c = ctx();
    c.feedback_buffer(4, gl::GL_2D);
    c.render_mode(gl::FEEDBACK);
    c.begin(gl::POINTS);
    c.vertex_2f(1.0, 2.0);
    c.vertex_2f(3.0, 4.0);
    c.end();
    assert_eq!(c.render_mode(gl::RENDER), -1);
    close(c.feedback_values(), &[tok(gl::POINT_TOKEN), 1.0, 2.0, tok(gl::POINT_TOKEN)]);
}

#[test]
fn raster_position_tokens() {
    let mut c = ctx();
    c.feedback_buffer(100, gl::GL_3D);
    c.render_mode(gl::FEEDBACK);
    c.raster_pos_2f(12.0, 34.0);
    c.bitmap(0, 0, 0.0, 0.0, 5.0, 0.0, &[]);
    c.draw_pixels(1, 1, gl::RGBA, gl::UNSIGNED_BYTE, &[0, 0, 0, 0]);
    c.copy_pixels(0, 0, 1, 1, gl::COLOR);
    c.render_mode(gl::RENDER);
    assert_eq!(c.get_error(), None);
    // The bitmap moves the raster position by its xmove even in feedback mode.
    #[rustfmt::skip]
    let want = [
        tok(gl::BITMAP_TOKEN), 12.0, 34.0, 0.5,
        tok(gl::DRAW_PIXEL_TOKEN), 17.0, 34.0, 0.5,
        tok(gl::COPY_PIXEL_TOKEN), 17.0, 34.0, 0.5,
    ];
    close(c.feedback_values(), &want);
}

fn z(x: f64) -> i64 {
    (x * 4294967295.0).round() as i64
}

fn hits_close(got: &[u32], want: &[i64]) {
    assert_eq!(got.len(), want.len(), "got {got:?}\nwant {want:?}");
    for (i, (&g, &w)) in got.iter().zip(want).enumerate() {
        assert!((i64::from(g) - w).abs() <= Z_EPS, "value {i}: got {g}, want {w}\n{got:?}");
    }
}

#[test]
fn selection_hit_records() {
    let mut c = ctx();
    c.select_buffer(64);
    assert_eq!(c.render_mode(gl::SELECT), 0);
    c.init_names();
    c.push_name(1);
    c.begin(gl::TRIANGLES);
    c.vertex_3f(10.0, 10.0, 0.0);
    c.vertex_3f(20.0, 10.0, 0.0);
    c.vertex_3f(10.0, 20.0, 0.0);
    c.end();
    c.load_name(2);
    // Entirely outside: no hit for name 2.
    c.begin(gl::TRIANGLES);
    c.vertex_2f(200.0, 10.0);
    c.vertex_2f(220.0, 10.0);
    c.vertex_2f(200.0, 20.0);
    c.end();
    c.push_name(3);
    // Depths 0.5 (z 0) to 0.75 (z -0.5); the part beyond the far plane (z -2, window z
    // 1.5) is clipped away, so the maximum is the far plane, 1.0.
    c.begin(gl::TRIANGLES);
    c.vertex_3f(10.0, 10.0, 0.0);
    c.vertex_3f(20.0, 10.0, -0.5);
    c.vertex_3f(10.0, 20.0, -2.0);
    c.end();
    assert_eq!(c.get_integerv(gl::NAME_STACK_DEPTH), vec![2]);
    let hits = c.render_mode(gl::RENDER);
    assert_eq!(hits, 2);
    assert_eq!(c.get_error(), None);
    hits_close(
        c.selection_values(),
        &[1, z(0.5), z(0.5), 1, 2, z(0.5), z(1.0), 2, 3],
    );
}

#[test]
fn selection_overflow_and_name_stack_errors() {
    let mut c = ctx();
    c.select_buffer(3);
    c.render_mode(gl::SELECT);
    c.push_name(9);
    c.begin(gl::POINTS);
    c.vertex_2f(5.0, 5.0);
    c.end();
    assert_eq!(c.render_mode(gl::RENDER), -1);
    assert_eq!(c.selection_values().len(), 3);

    // Outside GL_SELECT the name stack calls are ignored.
    c.pop_name();
    assert_eq!(c.get_error(), None);
    c.render_mode(gl::SELECT);
    c.pop_name();
    assert_eq!(c.get_error(), Some(GlError::StackUnderflow));
    c.load_name(1);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation));
    for i in 0..64 {
        c.push_name(i);
    }
    assert_eq!(c.get_error(), None);
    c.push_name(64);
    assert_eq!(c.get_error(), Some(GlError::StackOverflow));
    assert_eq!(c.get_integerv(gl::MAX_NAME_STACK_DEPTH), vec![64]);
    assert_eq!(c.get_integerv(gl::RENDER_MODE), vec![gl::SELECT as i32]);
    // The buffer cannot change in its own mode.
    c.select_buffer(10);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation));
    c.render_mode(gl::RENDER);
}

#[test]
fn render_mode_errors() {
    let mut c = ctx();
    assert_eq!(c.render_mode(gl::FEEDBACK), 0);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation), "no feedback buffer");
    c.render_mode(gl::SELECT);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation), "no select buffer");
    c.render_mode(0x1234);
    assert_eq!(c.get_error(), Some(GlError::InvalidEnum));
    c.feedback_buffer(-1, gl::GL_2D);
    assert_eq!(c.get_error(), Some(GlError::InvalidValue));
    c.feedback_buffer(4, gl::RGBA);
    assert_eq!(c.get_error(), Some(GlError::InvalidEnum));
    c.select_buffer(-1);
    assert_eq!(c.get_error(), Some(GlError::InvalidValue));
    c.begin(gl::POINTS);
    c.render_mode(gl::RENDER);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation));
    c.end();
    c.feedback_buffer(8, gl::GL_3D);
    assert_eq!(c.get_integerv(gl::FEEDBACK_BUFFER_SIZE), vec![8]);
    assert_eq!(c.get_integerv(gl::FEEDBACK_BUFFER_TYPE), vec![gl::GL_3D as i32]);
    assert_eq!(c.get_integerv(gl::RENDER_MODE), vec![gl::RENDER as i32]);
}

#[test]
fn display_lists_replay_names_and_pass_through() {
    let mut c = ctx();
    let l = c.gen_lists(1);
    c.new_list(l, gl::COMPILE);
    c.pass_through(3.0);
    c.push_name(5);
    c.end_list();
    c.feedback_buffer(10, gl::GL_2D);
    c.render_mode(gl::FEEDBACK);
    c.call_list(l);
    assert_eq!(c.render_mode(gl::RENDER), 2);
    close(c.feedback_values(), &[tok(gl::PASS_THROUGH_TOKEN), 3.0]);
    c.select_buffer(10);
    c.render_mode(gl::SELECT);
    c.call_list(l);
    assert_eq!(c.get_integerv(gl::NAME_STACK_DEPTH), vec![1]);
    c.render_mode(gl::RENDER);
}
