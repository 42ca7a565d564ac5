//! Evaluators (GL 2.1 section 5.1): evaluated points read back through feedback (under
//! `glOrtho(0, 100, 0, 100, -1, 1)` on a 100x100 viewport window x, y are object x, y and
//! window z is (1 - z) / 2) and compared with the Bernstein form computed here,
//! `sum_i C(n, i) t^i (1 - t)^(n - i) P_i` (the engine uses de Casteljau's construction).
//!
//! Tolerance: `EPS` = 1e-3 on window coordinates up to 100: the evaluated f64 point is
//! rounded to f32 for `glVertex`, then transformed by the f32 vertex kernel (a few ulps of
//! 100, about 1e-5); colours and normals compare with the same bound.

use tessera_engine::{gl, Context, GlError};

const EPS: f32 = 1e-3;

fn ctx() -> Context {
    let mut c = Context::with_framebuffer(100, 100, true);
    c.matrix_mode(gl::PROJECTION);
    c.ortho(0.0, 100.0, 0.0, 100.0, -1.0, 1.0);
    c.matrix_mode(gl::MODELVIEW);
    c
}

fn f64s(v: &[f32]) -> Vec<f64> {
    v.iter().map(|&x| f64::from(x)).collect()
}

fn binomial(n: usize, k: usize) -> f64 {
    (0..k).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64)
}

/// The Bézier curve of `points` (each `dim` values) at `t`, by the Bernstein formula.
fn bernstein(points: &[f64], dim: usize, t: f64) -> Vec<f64> {
    let n = points.len() / dim - 1;
    let mut out = vec![0.0; dim];
    for i in 0..=n {
        let b = binomial(n, i) * t.powi(i as i32) * (1.0 - t).powi((n - i) as i32);
        for c in 0..dim {
            out[c] += b * points[i * dim + c];
        }
    }
    out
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

/// Feeds back what `draw` does with vertex type `ty`.
fn fed(c: &mut Context, ty: u32, draw: impl FnOnce(&mut Context)) -> Vec<f32> {
    c.feedback_buffer(4096, ty);
    c.render_mode(gl::FEEDBACK);
    draw(c);
    let n = c.render_mode(gl::RENDER);
    assert!(n >= 0, "feedback overflowed");
    assert_eq!(c.get_error(), None);
    c.feedback_values().to_vec()
}

#[test]
fn cubic_curve_points_follow_bernstein() {
    let mut c = ctx();
    #[rustfmt::skip]
    let pts = [
        10.0, 10.0, 0.0,
        30.0, 90.0, 0.5,
        70.0, 5.0, -0.5,
        90.0, 60.0, 0.25,
    ];
    // Stride 4: one padding value between points, which must be skipped.
    let mut strided = Vec::new();
    for p in pts.chunks(3) {
        strided.extend_from_slice(p);
        strided.push(999.0);
    }
    let colors = [1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0];
    c.map_1f(gl::MAP1_VERTEX_3, 2.0, 4.0, 4, 4, &strided);
    c.map_1d(gl::MAP1_COLOR_4, 2.0, 4.0, 4, 2, &colors);
    c.enable(gl::MAP1_VERTEX_3);
    c.enable(gl::MAP1_COLOR_4);
    c.map_grid_1f(8, 2.0, 4.0);
    let got = fed(&mut c, gl::THREE_D_COLOR, |c| {
        c.eval_mesh_1(gl::POINT, 0, 8)
    });
    let mut want = Vec::new();
    for i in 0..=8 {
        let t = i as f64 / 8.0;
        let p = bernstein(&f64s(&pts), 3, t);
        let col = bernstein(&colors, 4, t);
        want.push(gl::POINT_TOKEN as f32);
        want.extend_from_slice(&[p[0] as f32, p[1] as f32, ((1.0 - p[2]) / 2.0) as f32]);
        want.extend(col.iter().map(|&x| x as f32));
    }
    close(&got, &want);
    // The evaluated colours did not become the current colour.
    assert_eq!(c.get_floatv(gl::CURRENT_COLOR), vec![1.0, 1.0, 1.0, 1.0]);

    // glEvalCoord1 inside glBegin/glEnd, and glEvalPoint1, give the same points.
    let got = fed(&mut c, gl::TWO_D, |c| {
        c.begin(gl::POINTS);
        c.eval_coord_1f(3.0);
        c.eval_point_1(2);
        c.end();
    });
    let p = bernstein(&f64s(&pts), 3, 0.5);
    let q = bernstein(&f64s(&pts), 3, 0.25); // grid point 2 of 8 over [2, 4]: u = 2.5
    let (pt, qt) = (gl::POINT_TOKEN as f32, gl::POINT_TOKEN as f32);
    close(
        &got,
        &[pt, p[0] as f32, p[1] as f32, qt, q[0] as f32, q[1] as f32],
    );
    // A line mesh is one strip: a reset token, then line tokens.
    let got = fed(&mut c, gl::TWO_D, |c| c.eval_mesh_1(gl::LINE, 0, 3));
    assert_eq!(got.len(), 3 * 5);
    assert_eq!(got[0], gl::LINE_RESET_TOKEN as f32);
    assert_eq!(got[5], gl::LINE_TOKEN as f32);
}

#[test]
fn rational_curve_divides_by_w() {
    let mut c = ctx();
    // A quadratic with weights 1, 2, 1 (homogeneous control points w * (x, y)).
    let pts = [
        10.0, 10.0, 0.0, 1.0, 100.0, 100.0, 0.0, 2.0, 90.0, 10.0, 0.0, 1.0,
    ];
    c.map_1f(gl::MAP1_VERTEX_4, 0.0, 1.0, 4, 3, &pts);
    c.enable(gl::MAP1_VERTEX_4);
    c.enable(gl::MAP1_VERTEX_3); // VERTEX_4 wins when both are enabled
    let got = fed(&mut c, gl::TWO_D, |c| {
        c.begin(gl::POINTS);
        c.eval_coord_1f(0.25);
        c.end();
    });
    let h = bernstein(&f64s(&pts), 4, 0.25);
    close(
        &got,
        &[
            gl::POINT_TOKEN as f32,
            (h[0] / h[3]) as f32,
            (h[1] / h[3]) as f32,
        ],
    );
}

/// The Bézier patch of `points` (u-major, `nu` x `nv`, `dim` values each) at (s, t).
fn patch(points: &[f64], nu: usize, nv: usize, dim: usize, s: f64, t: f64) -> Vec<f64> {
    let mut out = vec![0.0; dim];
    for i in 0..nu {
        let bi = binomial(nu - 1, i) * s.powi(i as i32) * (1.0 - s).powi((nu - 1 - i) as i32);
        for j in 0..nv {
            let bj = binomial(nv - 1, j) * t.powi(j as i32) * (1.0 - t).powi((nv - 1 - j) as i32);
            for c in 0..dim {
                out[c] += bi * bj * points[(i * nv + j) * dim + c];
            }
        }
    }
    out
}

#[test]
fn patch_points_follow_bernstein() {
    let mut c = ctx();
    // 3 (u) x 2 (v) control points; vstride 3, ustride 6.
    #[rustfmt::skip]
    let pts = [
        10.0, 10.0, 0.0,   10.0, 90.0, 0.5,
        50.0, 30.0, -0.5,  40.0, 70.0, 0.0,
        90.0, 10.0, 0.25,  90.0, 90.0, -0.25,
    ];
    c.map_2f(gl::MAP2_VERTEX_3, 0.0, 1.0, 6, 3, -1.0, 1.0, 3, 2, &pts);
    c.enable(gl::MAP2_VERTEX_3);
    c.map_grid_2d(4, 0.0, 1.0, 2, -1.0, 1.0);
    let got = fed(&mut c, gl::THREE_D, |c| {
        c.eval_mesh_2(gl::POINT, 0, 4, 0, 2)
    });
    let mut want = Vec::new();
    for j in 0..=2 {
        for i in 0..=4 {
            let p = patch(&f64s(&pts), 3, 2, 3, i as f64 / 4.0, j as f64 / 2.0);
            want.push(gl::POINT_TOKEN as f32);
            want.extend_from_slice(&[p[0] as f32, p[1] as f32, ((1.0 - p[2]) / 2.0) as f32]);
        }
    }
    close(&got, &want);
    // GL_FILL: one quad strip per grid row, each quad two triangles: 4 x 2 x 2 polygons.
    let got = fed(&mut c, gl::TWO_D, |c| c.eval_mesh_2(gl::FILL, 0, 4, 0, 2));
    assert_eq!(got.len(), 16 * (2 + 3 * 2));
    // GL_LINE: 3 strips of 4 segments in u, 5 strips of 2 in v.
    let got = fed(&mut c, gl::TWO_D, |c| c.eval_mesh_2(gl::LINE, 0, 4, 0, 2));
    assert_eq!(got.len(), (3 * 4 + 5 * 2) * 5);
}

#[test]
fn auto_normal_lights_a_patch_facing_the_viewer() {
    let mut c = ctx();
    // The plane z = 0 spanned by +x (u) and +y (v): dP/du x dP/dv is +z, so light 0 from +z
    // on the default material gives 0.2 * 0.2 + 0.8 = 0.84.
    let pts = [
        10.0, 10.0, 0.0, 10.0, 60.0, 0.0, 60.0, 10.0, 0.0, 60.0, 60.0, 0.0,
    ];
    c.map_2f(gl::MAP2_VERTEX_3, 0.0, 1.0, 6, 2, 0.0, 1.0, 3, 2, &pts);
    c.enable(gl::MAP2_VERTEX_3);
    c.enable(gl::AUTO_NORMAL);
    c.enable(gl::LIGHTING);
    c.enable(gl::LIGHT0);
    c.normal_3f(0.0, 0.0, -1.0); // the current normal would light nothing
    let got = fed(&mut c, gl::THREE_D_COLOR, |c| {
        c.begin(gl::POINTS);
        c.eval_coord_2f(0.5, 0.5);
        c.end();
    });
    close(
        &got,
        &[
            gl::POINT_TOKEN as f32,
            35.0,
            35.0,
            0.5,
            0.84,
            0.84,
            0.84,
            1.0,
        ],
    );
    assert_eq!(c.get_floatv(gl::CURRENT_NORMAL), vec![0.0, 0.0, -1.0]);
}

#[test]
fn get_map_and_state() {
    let mut c = ctx();
    let mut v = [0.0f64; 16];
    // Initial maps: order 1 over [0, 1] of the initial value.
    c.get_map_dv(gl::MAP1_COLOR_4, gl::COEFF, &mut v);
    assert_eq!(&v[..4], &[1.0, 1.0, 1.0, 1.0]);
    c.get_map_dv(gl::MAP2_NORMAL, gl::COEFF, &mut v);
    assert_eq!(&v[..3], &[0.0, 0.0, 1.0]);
    let pts = [1.5, 2.5, 3.5, 4.5];
    c.map_2d(
        gl::MAP2_TEXTURE_COORD_1,
        0.0,
        2.0,
        1,
        2,
        -1.0,
        3.0,
        2,
        2,
        &pts,
    );
    c.get_map_dv(gl::MAP2_TEXTURE_COORD_1, gl::COEFF, &mut v);
    assert_eq!(
        &v[..4],
        &[1.5, 3.5, 2.5, 4.5],
        "point (i, j) at i * ustride + j * vstride"
    );
    let mut o = [0i32; 4];
    c.get_map_iv(gl::MAP2_TEXTURE_COORD_1, gl::ORDER, &mut o);
    assert_eq!(&o[..2], &[2, 2]);
    let mut d = [0f32; 4];
    c.get_map_fv(gl::MAP2_TEXTURE_COORD_1, gl::DOMAIN, &mut d);
    assert_eq!(d, [0.0, 2.0, -1.0, 3.0]);
    assert_eq!(c.get_error(), None);
    assert_eq!(c.get_integerv(gl::MAX_EVAL_ORDER), vec![30]);
    c.map_grid_2f(3, 0.0, 1.0, 5, 2.0, 4.0);
    assert_eq!(c.get_integerv(gl::MAP2_GRID_SEGMENTS), vec![3, 5]);
    assert_eq!(c.get_floatv(gl::MAP2_GRID_DOMAIN), vec![0.0, 1.0, 2.0, 4.0]);
    assert!(!c.is_enabled(gl::MAP1_INDEX));
    c.enable(gl::MAP1_INDEX);
    assert!(c.is_enabled(gl::MAP1_INDEX));
    assert_eq!(c.get_booleanv(gl::AUTO_NORMAL), vec![false]);
}

/// A GL call to check.
type Call<'a> = dyn Fn(&mut Context) + 'a;

#[test]
fn errors() {
    let mut c = ctx();
    let p = [0.0f32; 200];
    let cases: [(&Call<'_>, GlError); 9] = [
        (
            &|c| c.map_1f(0x1234, 0.0, 1.0, 3, 2, &p),
            GlError::InvalidEnum,
        ),
        (
            &|c| c.map_1f(gl::MAP1_VERTEX_3, 1.0, 1.0, 3, 2, &p),
            GlError::InvalidValue,
        ),
        (
            &|c| c.map_1f(gl::MAP1_VERTEX_3, 0.0, 1.0, 2, 2, &p),
            GlError::InvalidValue,
        ),
        (
            &|c| c.map_1f(gl::MAP1_VERTEX_3, 0.0, 1.0, 3, 0, &p),
            GlError::InvalidValue,
        ),
        (
            &|c| c.map_1f(gl::MAP1_VERTEX_3, 0.0, 1.0, 3, 31, &p),
            GlError::InvalidValue,
        ),
        (
            &|c| c.map_1f(gl::MAP1_VERTEX_4, 0.0, 1.0, 4, 30, &p[..100]),
            GlError::InvalidValue,
        ),
        (&|c| c.map_grid_1f(0, 0.0, 1.0), GlError::InvalidValue),
        (&|c| c.eval_mesh_1(gl::FILL, 0, 1), GlError::InvalidEnum),
        (
            &|c| c.eval_mesh_2(gl::POLYGON, 0, 1, 0, 1),
            GlError::InvalidEnum,
        ),
    ];
    for (i, (call, e)) in cases.iter().enumerate() {
        call(&mut c);
        assert_eq!(c.get_error(), Some(*e), "case {i}");
    }
    c.map_1f(gl::MAP1_VERTEX_3, 0.0, 1.0, 3, 30, &p[..90]);
    assert_eq!(c.get_error(), None, "order 30 is allowed");
    let mut v = [0.0f32; 2];
    c.get_map_fv(gl::MAP1_VERTEX_3, gl::COEFF, &mut v);
    assert_eq!(c.get_error(), Some(GlError::InvalidValue), "out too short");
    c.get_map_fv(gl::MAP1_VERTEX_3, gl::TEXTURE_2D, &mut v);
    assert_eq!(c.get_error(), Some(GlError::InvalidEnum));
    c.active_texture(gl::TEXTURE1);
    c.map_1f(gl::MAP1_VERTEX_3, 0.0, 1.0, 3, 2, &p);
    assert_eq!(
        c.get_error(),
        Some(GlError::InvalidOperation),
        "texture unit 1 active"
    );
    c.active_texture(gl::TEXTURE0);
    c.begin(gl::POINTS);
    c.eval_mesh_1(gl::POINT, 0, 1);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation));
    c.end();
}

#[test]
fn display_lists_evaluate_at_execution() {
    let mut c = ctx();
    c.enable(gl::MAP1_VERTEX_3);
    c.map_grid_1f(1, 0.0, 1.0);
    let l = c.gen_lists(1);
    c.new_list(l, gl::COMPILE);
    c.eval_mesh_1(gl::POINT, 1, 1);
    c.end_list();
    c.map_1f(
        gl::MAP1_VERTEX_3,
        0.0,
        1.0,
        3,
        2,
        &[0.0, 0.0, 0.0, 42.0, 24.0, 0.0],
    );
    let got = fed(&mut c, gl::TWO_D, |c| c.call_list(l));
    close(&got, &[gl::POINT_TOKEN as f32, 42.0, 24.0]);
}

#[test]
fn eval_bit_saves_enables_and_grids_not_maps() {
    let mut c = ctx();
    c.enable(gl::MAP2_VERTEX_4);
    c.map_grid_1f(5, 1.0, 2.0);
    c.push_attrib(gl::EVAL_BIT);
    c.disable(gl::MAP2_VERTEX_4);
    c.enable(gl::AUTO_NORMAL);
    c.map_grid_1f(7, 0.0, 3.0);
    c.map_1f(gl::MAP1_INDEX, 0.0, 1.0, 1, 2, &[4.0, 5.0]);
    c.pop_attrib();
    assert!(c.is_enabled(gl::MAP2_VERTEX_4));
    assert!(!c.is_enabled(gl::AUTO_NORMAL));
    assert_eq!(c.get_integerv(gl::MAP1_GRID_SEGMENTS), vec![5]);
    assert_eq!(c.get_floatv(gl::MAP1_GRID_DOMAIN), vec![1.0, 2.0]);
    let mut v = [0.0f32; 2];
    c.get_map_fv(gl::MAP1_INDEX, gl::COEFF, &mut v);
    assert_eq!(v, [4.0, 5.0]);
    // GL_ENABLE_BIT saves the map enables too.
    c.push_attrib(gl::ENABLE_BIT);
    c.enable(gl::MAP1_COLOR_4);
    c.pop_attrib();
    assert!(!c.is_enabled(gl::MAP1_COLOR_4));
    assert_eq!(c.get_error(), None);
}

#[test]
fn degenerate_arguments_never_panic() {
    let mut c = ctx();
    let nan = f32::NAN;
    c.map_1f(
        gl::MAP1_VERTEX_4,
        nan,
        1.0,
        4,
        2,
        &[nan, 1.0, f32::INFINITY, 0.0, 1.0, 2.0, 3.0, 0.0],
    );
    c.map_2f(
        gl::MAP2_VERTEX_3,
        0.0,
        f32::INFINITY,
        3,
        1,
        0.0,
        1.0,
        3,
        1,
        &[1.0, 2.0, 3.0],
    );
    c.enable(gl::MAP1_VERTEX_4);
    c.enable(gl::MAP2_VERTEX_3);
    c.enable(gl::AUTO_NORMAL);
    c.map_grid_1f(i32::MAX, nan, f32::INFINITY);
    c.map_grid_2f(1, 0.0, 0.0, 1, 0.0, 0.0);
    c.feedback_buffer(64, gl::FOUR_D_COLOR_TEXTURE);
    c.render_mode(gl::FEEDBACK);
    c.eval_mesh_1(gl::LINE, i32::MIN, i32::MIN + 3);
    c.eval_mesh_1(gl::POINT, i32::MAX - 2, i32::MAX);
    c.eval_mesh_2(gl::FILL, 0, 2, 0, 2);
    c.eval_mesh_2(gl::LINE, 5, 1, 7, 2); // empty ranges
    c.begin(gl::TRIANGLES);
    c.eval_coord_2f(nan, f32::INFINITY);
    c.eval_coord_1f(f32::NEG_INFINITY);
    c.eval_point_2(i32::MIN, i32::MAX);
    c.end();
    c.render_mode(gl::RENDER);
    let _ = c.get_error();
    let mut out = [0.0f64; 1];
    c.get_map_dv(gl::MAP2_VERTEX_3, gl::COEFF, &mut out);
    assert_eq!(c.get_error(), Some(GlError::InvalidValue));
}
