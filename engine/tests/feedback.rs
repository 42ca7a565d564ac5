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
        assert!(
            (g - w).abs() <= EPS,
            "value {i}: got {g}, want {w}\n{got:?}"
        );
    }
}

fn tok(t: u32) -> f32 {
    t as f32
}

#[test]
fn triangle_in_3d_color_feedback() {
    let mut c = ctx();
    c.feedback_buffer(100, gl::THREE_D_COLOR);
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
    c.feedback_buffer(100, gl::THREE_D_COLOR);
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
    c.feedback_buffer(100, gl::TWO_D);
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

    // THREE_D_COLOR_TEXTURE and FOUR_D_COLOR_TEXTURE: texture coordinates after the texture
    // matrix (a translation by 0.5 in s), on a unit with a complete texture (the engine's
    // fixed-function stage writes the coordinates only of units that sample).
    for (ty, four) in [
        (gl::THREE_D_COLOR_TEXTURE, false),
        (gl::FOUR_D_COLOR_TEXTURE, true),
    ] {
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
    c.feedback_buffer(200, gl::THREE_D_COLOR);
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
    c.feedback_buffer(4, gl::TWO_D);
    c.render_mode(gl::FEEDBACK);
    c.begin(gl::POINTS);
    c.vertex_2f(1.0, 2.0);
    c.vertex_2f(3.0, 4.0);
    c.end();
    assert_eq!(c.render_mode(gl::RENDER), -1);
    close(
        c.feedback_values(),
        &[tok(gl::POINT_TOKEN), 1.0, 2.0, tok(gl::POINT_TOKEN)],
    );
}

#[test]
fn raster_position_tokens() {
    let mut c = ctx();
    c.feedback_buffer(100, gl::THREE_D);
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
        assert!(
            (i64::from(g) - w).abs() <= Z_EPS,
            "value {i}: got {g}, want {w}\n{got:?}"
        );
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
    assert_eq!(
        c.get_error(),
        Some(GlError::InvalidOperation),
        "no feedback buffer"
    );
    c.render_mode(gl::SELECT);
    assert_eq!(
        c.get_error(),
        Some(GlError::InvalidOperation),
        "no select buffer"
    );
    c.render_mode(0x1234);
    assert_eq!(c.get_error(), Some(GlError::InvalidEnum));
    c.feedback_buffer(-1, gl::TWO_D);
    assert_eq!(c.get_error(), Some(GlError::InvalidValue));
    c.feedback_buffer(4, gl::RGBA);
    assert_eq!(c.get_error(), Some(GlError::InvalidEnum));
    c.select_buffer(-1);
    assert_eq!(c.get_error(), Some(GlError::InvalidValue));
    c.begin(gl::POINTS);
    c.render_mode(gl::RENDER);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation));
    c.end();
    c.feedback_buffer(8, gl::THREE_D);
    assert_eq!(c.get_integerv(gl::FEEDBACK_BUFFER_SIZE), vec![8]);
    assert_eq!(
        c.get_integerv(gl::FEEDBACK_BUFFER_TYPE),
        vec![gl::THREE_D as i32]
    );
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
    c.feedback_buffer(10, gl::TWO_D);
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

/// The primitives of a feedback buffer: token and vertices of `size` values.
fn primitives(v: &[f32], size: usize) -> Vec<(u32, Vec<Vec<f32>>)> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < v.len() {
        let token = v[i] as u32;
        i += 1;
        let n = match token {
            gl::POLYGON_TOKEN => {
                i += 1;
                v[i - 1] as usize
            }
            gl::LINE_TOKEN | gl::LINE_RESET_TOKEN => 2,
            gl::PASS_THROUGH_TOKEN => {
                out.push((token, vec![vec![v[i]]]));
                i += 1;
                continue;
            }
            _ => 1,
        };
        let verts = (0..n)
            .map(|k| v[i + k * size..i + (k + 1) * size].to_vec())
            .collect();
        i += n * size;
        out.push((token, verts));
    }
    out
}

/// Twice the summed signed area of the polygons, and their distinct vertices.
fn coverage(p: &[(u32, Vec<Vec<f32>>)]) -> (f32, Vec<Vec<f32>>) {
    let mut area = 0.0;
    let mut verts: Vec<Vec<f32>> = Vec::new();
    for (_, vs) in p {
        for k in 1..vs.len() - 1 {
            let (a, b, c) = (&vs[0], &vs[k], &vs[k + 1]);
            area += (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
        }
        for v in vs {
            if !verts
                .iter()
                .any(|w| w.iter().zip(v).all(|(x, y)| (x - y).abs() <= EPS))
            {
                verts.push(v.clone());
            }
        }
    }
    verts.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    (area, verts)
}

/// Mesa's values for the scenes below (`engine/tests/feedback_mesa/mesa.c`, whose header
/// gives the one command that regenerates them).
const MESA: &str = include_str!("feedback_mesa/mesa.txt");

fn mesa(name: &str) -> Vec<f64> {
    let line = MESA
        .lines()
        .find(|l| l.split(' ').next() == Some(name))
        .unwrap_or_else(|| panic!("no scene {name} in mesa.txt"));
    line.split(' ')
        .skip(2)
        .map(|x| x.parse().unwrap_or(f64::NAN))
        .collect()
}

/// Runs scene `name` of mesa.c in feedback mode of type `ty` (vertex size `size`).
fn scene(ty: u32, draw: impl FnOnce(&mut Context)) -> Vec<f32> {
    let mut c = ctx();
    c.feedback_buffer(4096, ty);
    c.render_mode(gl::FEEDBACK);
    draw(&mut c);
    assert!(c.render_mode(gl::RENDER) >= 0);
    assert_eq!(c.get_error(), None);
    c.feedback_values().to_vec()
}

/// Compares with Mesa primitive by primitive; `GL_LINE_TOKEN` and `GL_LINE_RESET_TOKEN`
/// count as one: Mesa 22 reports `GL_LINE_TOKEN` for every segment of lines, strips and
/// loops (only polygon outlines start with a reset), while section 5.3 reports
/// `GL_LINE_RESET_TOKEN` where the stipple counter restarts — each strip, loop and
/// polygon outline, and each segment of `GL_LINES` — which is what the engine does.
fn same_as_mesa(name: &str, ours: &[f32], size: usize) {
    let theirs: Vec<f32> = mesa(name).iter().map(|&x| x as f32).collect();
    let (a, b) = (primitives(ours, size), primitives(&theirs, size));
    assert_eq!(a.len(), b.len(), "{name}: ours {ours:?}\nMesa {theirs:?}");
    let line = |t: u32| {
        if t == gl::LINE_RESET_TOKEN {
            gl::LINE_TOKEN
        } else {
            t
        }
    };
    for ((ta, va), (tb, vb)) in a.iter().zip(&b) {
        assert_eq!(
            line(*ta),
            line(*tb),
            "{name}: ours {ours:?}\nMesa {theirs:?}"
        );
        let fa: Vec<f32> = va.concat();
        close(&fa, &vb.concat());
    }
}

#[test]
fn mesa_reference() {
    let ours = scene(gl::THREE_D_COLOR, |c| {
        c.begin(gl::TRIANGLES);
        c.color_4f(1.0, 0.0, 0.0, 1.0);
        c.vertex_3f(10.0, 10.0, 0.0);
        c.color_4f(0.0, 1.0, 0.0, 0.5);
        c.vertex_3f(90.0, 10.0, 0.5);
        c.color_4f(0.0, 0.0, 1.0, 0.25);
        c.vertex_3f(50.0, 80.0, -0.5);
        c.end();
    });
    same_as_mesa("triangle", &ours, 7);

    // Mesa splits the clipped polygon into a fan of triangles, the engine reports it whole
    // (section 5.3: "the polygon's vertices after clipping"): the same region, the same
    // vertices and colours.
    let ours = scene(gl::THREE_D_COLOR, |c| {
        c.begin(gl::TRIANGLES);
        c.color_3f(1.0, 0.0, 0.0);
        c.vertex_2f(50.0, 10.0);
        c.color_3f(0.0, 1.0, 0.0);
        c.vertex_2f(150.0, 10.0);
        c.color_3f(0.0, 0.0, 1.0);
        c.vertex_2f(50.0, 90.0);
        c.end();
    });
    let theirs: Vec<f32> = mesa("clipped").iter().map(|&x| x as f32).collect();
    let (area, verts) = coverage(&primitives(&ours, 7));
    let (m_area, m_verts) = coverage(&primitives(&theirs, 7));
    assert!((area - m_area).abs() <= 1e-2, "{area} vs Mesa {m_area}");
    close(&verts.concat(), &m_verts.concat());

    let ours = scene(gl::TWO_D, |c| {
        c.begin(gl::POINTS);
        c.vertex_2f(1.0, 2.0);
        c.vertex_2f(-5.0, 2.0);
        c.end();
        c.pass_through(7.5);
        c.begin(gl::LINE_STRIP);
        for (x, y) in [(10.0, 10.0), (20.0, 10.0), (20.0, 30.0)] {
            c.vertex_2f(x, y);
        }
        c.end();
        c.begin(gl::LINES);
        for (x, y) in [(0.0, 50.0), (200.0, 50.0), (5.0, 5.0), (6.0, 6.0)] {
            c.vertex_2f(x, y);
        }
        c.end();
        c.begin(gl::LINE_LOOP);
        for (x, y) in [(10.0, 10.0), (20.0, 10.0), (20.0, 30.0)] {
            c.vertex_2f(x, y);
        }
        c.end();
    });
    same_as_mesa("points_lines", &ours, 2);

    let ours = scene(gl::THREE_D_COLOR, |c| {
        c.enable(gl::LIGHTING);
        c.enable(gl::LIGHT0);
        c.enable(gl::CULL_FACE);
        c.normal_3f(0.0, 0.0, 1.0);
        c.begin(gl::TRIANGLES);
        for (x, y) in [(10.0, 10.0), (20.0, 10.0), (10.0, 20.0)] {
            c.vertex_2f(x, y);
        }
        for (x, y) in [(10.0, 10.0), (10.0, 20.0), (20.0, 10.0)] {
            c.vertex_2f(x, y);
        }
        c.end();
    });
    same_as_mesa("lit_culled", &ours, 7);

    // Quads and polygons: both split into triangles, along different diagonals (the engine
    // fans from the first vertex, as the rasterizer draws them): the same region and
    // vertices.
    let ours = scene(gl::TWO_D, |c| {
        c.begin(gl::QUADS);
        for (x, y) in [(10.0, 10.0), (30.0, 10.0), (30.0, 30.0), (10.0, 30.0)] {
            c.vertex_2f(x, y);
        }
        c.end();
        c.begin(gl::POLYGON);
        for (x, y) in [
            (40.0, 40.0),
            (60.0, 40.0),
            (70.0, 50.0),
            (60.0, 60.0),
            (40.0, 60.0),
        ] {
            c.vertex_2f(x, y);
        }
        c.end();
    });
    let theirs: Vec<f32> = mesa("quad_polygon").iter().map(|&x| x as f32).collect();
    let (p, q) = (primitives(&ours, 2), primitives(&theirs, 2));
    assert_eq!(p.len(), q.len());
    let (area, verts) = coverage(&p);
    let (m_area, m_verts) = coverage(&q);
    assert!((area - m_area).abs() <= 1e-2, "{area} vs Mesa {m_area}");
    close(&verts.concat(), &m_verts.concat());

    // glPolygonMode: a quad's four boundary edges (not the diagonal the split adds) and a
    // triangle's three vertices; compared as sets, since Mesa splits the quad along the
    // other diagonal and so meets the edges in another order.
    let ours = scene(gl::TWO_D, |c| {
        c.polygon_mode(gl::FRONT_AND_BACK, gl::LINE);
        c.begin(gl::QUADS);
        for (x, y) in [(10.0, 10.0), (30.0, 10.0), (30.0, 30.0), (10.0, 30.0)] {
            c.vertex_2f(x, y);
        }
        c.end();
        c.polygon_mode(gl::FRONT_AND_BACK, gl::POINT);
        c.begin(gl::TRIANGLES);
        for (x, y) in [(50.0, 50.0), (60.0, 50.0), (50.0, 60.0)] {
            c.vertex_2f(x, y);
        }
        c.end();
    });
    let theirs: Vec<f32> = mesa("polygon_modes").iter().map(|&x| x as f32).collect();
    let sorted = |v: &[f32]| {
        let line = |t: u32| {
            if t == gl::LINE_RESET_TOKEN {
                gl::LINE_TOKEN
            } else {
                t
            }
        };
        let mut p: Vec<(u32, Vec<f32>)> = primitives(v, 2)
            .into_iter()
            .map(|(t, vs)| (line(t), vs.concat()))
            .collect();
        p.sort_by(|a, b| {
            a.0.cmp(&b.0)
                .then(a.1.partial_cmp(&b.1).unwrap_or(std::cmp::Ordering::Equal))
        });
        p
    };
    let (a, b) = (sorted(&ours), sorted(&theirs));
    assert_eq!(a.len(), b.len(), "ours {ours:?}\nMesa {theirs:?}");
    for ((ta, va), (tb, vb)) in a.iter().zip(&b) {
        assert_eq!(ta, tb);
        close(va, vb);
    }
    assert_eq!(
        ours[0],
        gl::LINE_RESET_TOKEN as f32,
        "an outline restarts the stipple"
    );

    let ours = scene(gl::FOUR_D_COLOR_TEXTURE, |c| {
        let tex = c.gen_textures(1)[0];
        c.bind_texture(gl::TEXTURE_2D, tex);
        c.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_MIN_FILTER, gl::NEAREST as i32);
        let white = Pixels::U8(&[255; 4]);
        c.tex_image_2d(
            gl::TEXTURE_2D,
            0,
            gl::RGBA as i32,
            1,
            1,
            0,
            gl::RGBA,
            gl::UNSIGNED_BYTE,
            white,
        );
        c.enable(gl::TEXTURE_2D);
        c.matrix_mode(gl::TEXTURE);
        c.translate_f(0.5, 0.0, 0.0);
        c.matrix_mode(gl::MODELVIEW);
        c.begin(gl::POINTS);
        c.color_4f(0.25, 0.5, 0.75, 1.0);
        c.tex_coord_2f(0.25, 0.5);
        c.vertex_3f(30.0, 40.0, 0.0);
        c.end();
    });
    same_as_mesa("texture_4d", &ours, 12);

    let ours = scene(gl::THREE_D, |c| {
        c.raster_pos_2f(12.0, 34.0);
        c.bitmap(0, 0, 0.0, 0.0, 5.0, 0.0, &[]);
        c.draw_pixels(1, 1, gl::RGBA, gl::UNSIGNED_BYTE, &[0, 0, 0, 0]);
        c.copy_pixels(0, 0, 1, 1, gl::COLOR);
    });
    same_as_mesa("raster_pos", &ours, 3);

    let ours = scene(gl::THREE_D_COLOR, |c| {
        let pts = [
            10.0, 10.0, 0.0, 30.0, 90.0, 0.5, 70.0, 5.0, -0.5, 90.0, 60.0, 0.25,
        ];
        let colors = [1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0];
        c.map_1f(gl::MAP1_VERTEX_3, 2.0, 4.0, 3, 4, &pts);
        c.map_1f(gl::MAP1_COLOR_4, 2.0, 4.0, 4, 2, &colors);
        c.enable(gl::MAP1_VERTEX_3);
        c.enable(gl::MAP1_COLOR_4);
        c.map_grid_1f(8, 2.0, 4.0);
        c.eval_mesh_1(gl::POINT, 0, 8);
    });
    same_as_mesa("eval_curve", &ours, 7);

    let mut c = ctx();
    c.select_buffer(256);
    c.render_mode(gl::SELECT);
    c.init_names();
    c.push_name(1);
    c.begin(gl::TRIANGLES);
    c.vertex_3f(10.0, 10.0, 0.0);
    c.vertex_3f(20.0, 10.0, 0.0);
    c.vertex_3f(10.0, 20.0, 0.0);
    c.end();
    c.load_name(2);
    c.begin(gl::TRIANGLES);
    c.vertex_2f(200.0, 10.0);
    c.vertex_2f(220.0, 10.0);
    c.vertex_2f(200.0, 20.0);
    c.end();
    c.push_name(3);
    c.begin(gl::TRIANGLES);
    c.vertex_3f(10.0, 10.0, 0.0);
    c.vertex_3f(20.0, 10.0, -0.5);
    c.vertex_3f(10.0, 20.0, -2.0);
    c.end();
    c.pop_name();
    c.begin(gl::LINES);
    c.vertex_3f(10.0, 10.0, 0.5);
    c.vertex_3f(20.0, 10.0, -0.5);
    c.end();
    let hits = c.render_mode(gl::RENDER);
    let theirs = mesa("selection");
    assert_eq!(f64::from(hits), 3.0);
    // Mesa scales z = 1.0 in f32, where 2^32 - 1 rounds to 2^32, and its conversion to an
    // unsigned int gives 0; section 5.2 maps 1.0 to 2^32 - 1, which the engine writes.
    let want: Vec<i64> = theirs
        .iter()
        .enumerate()
        .map(|(i, &x)| {
            if i == 6 && x == 0.0 {
                4294967295
            } else {
                x as i64
            }
        })
        .collect();
    hits_close(c.selection_values(), &want);
}
