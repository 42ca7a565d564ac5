//! Display lists (GL 2.1 section 5.4) and share groups.
//!
//! What a list draws is checked against the same calls made without a list on a second
//! context: the immediate and array paths are tested elsewhere against hand-computed values,
//! so they are an independent reference for *what* is drawn, and the list machinery is what
//! is under test. Those comparisons are exact (tolerance 0): a list replays the same
//! vertex values through the same rasterizer, so any difference is a bug of the lists.
//! Values that do not go through the pipeline (matrices, counters, errors, names) are
//! derived from the specification by hand and compared exactly too.

mod common;

use tessera_engine::{gl, ClientArray, Context, ContextOptions, GlError, Pixels, Pointer};

const W: u32 = 32;

fn ctx() -> Context {
    let mut c = Context::with_framebuffer(W, W, true);
    c.clear(gl::COLOR_BUFFER_BIT | gl::DEPTH_BUFFER_BIT);
    c
}

fn pixels(c: &Context) -> Vec<u8> {
    c.read_pixels_rgba8(0, 0, W, W)
}

fn px(c: &Context, x: u32, y: u32) -> [u8; 4] {
    let v = c.read_pixels_rgba8(x, y, 1, 1);
    [v[0], v[1], v[2], v[3]]
}

fn modelview(c: &mut Context) -> Vec<f32> {
    c.get_floatv(gl::MODELVIEW_MATRIX)
}

/// A lit, coloured, transformed mesh with state changes around it: matrices, a material,
/// enables, a light, colour per vertex and normals, all in immediate mode.
fn lit_scene(c: &mut Context) {
    c.matrix_mode(gl::PROJECTION);
    c.load_identity();
    c.frustum(-1.0, 1.0, -1.0, 1.0, 1.0, 10.0);
    c.matrix_mode(gl::MODELVIEW);
    c.load_identity();
    c.translate_f(0.0, 0.0, -3.0);
    c.rotate_f(30.0, 0.3, 1.0, 0.2);
    c.enable(gl::LIGHTING);
    c.enable(gl::LIGHT0);
    c.enable(gl::DEPTH_TEST);
    c.light_fv(gl::LIGHT0, gl::POSITION, &[1.0, 1.0, 2.0, 0.0]);
    c.material_fv(gl::FRONT_AND_BACK, gl::SPECULAR, &[0.8, 0.8, 0.8, 1.0]);
    c.material_f(gl::FRONT_AND_BACK, gl::SHININESS, 20.0);
    c.enable(gl::COLOR_MATERIAL);
    c.begin(gl::TRIANGLES);
    for i in 0..12 {
        let a = i as f32 * std::f32::consts::TAU / 12.0;
        let b = (i + 1) as f32 * std::f32::consts::TAU / 12.0;
        c.color_3f(0.2 + 0.06 * i as f32, 0.5, 1.0 - 0.07 * i as f32);
        c.normal_3f(0.0, 0.0, 1.0);
        c.vertex_3f(0.0, 0.0, 0.3);
        c.normal_3f(a.cos(), a.sin(), 0.3);
        c.vertex_3f(a.cos(), a.sin(), 0.0);
        c.color_3f(1.0, 0.3, 0.1);
        c.normal_3f(b.cos(), b.sin(), 0.3);
        c.vertex_3f(b.cos(), b.sin(), 0.0);
    }
    c.end();
    c.disable(gl::COLOR_MATERIAL);
    c.begin(gl::QUAD_STRIP);
    for (x, y) in [(-1.0, -1.0), (-1.0, -0.8), (1.0, -1.0), (1.0, -0.8)] {
        c.vertex_2f(x, y);
    }
    c.end();
}

fn reference(draw: impl Fn(&mut Context)) -> Vec<u8> {
    let mut r = ctx();
    draw(&mut r);
    assert_eq!(r.get_error(), None);
    pixels(&r)
}

#[test]
fn compile_records_without_drawing_and_call_list_draws_what_the_calls_draw() {
    let expected = reference(lit_scene);
    let mut c = ctx();
    let empty = pixels(&c);
    c.new_list(1, gl::COMPILE);
    lit_scene(&mut c);
    c.end_list();
    assert_eq!(c.get_error(), None);
    assert_eq!(pixels(&c), empty, "GL_COMPILE executes nothing");
    assert_eq!(modelview(&mut c), identity(), "nor changes state");
    assert!(!c.is_enabled(gl::LIGHTING));
    c.call_list(1);
    assert_eq!(c.get_error(), None);
    assert_eq!(pixels(&c), expected);
    assert_ne!(expected, empty);
    // State set by the list stays set, as the calls leave it.
    let mut r = ctx();
    lit_scene(&mut r);
    assert_eq!(modelview(&mut c), modelview(&mut r));
    assert!(c.is_enabled(gl::LIGHTING) && !c.is_enabled(gl::COLOR_MATERIAL));
    assert_eq!(
        c.get_material_fv(gl::FRONT, gl::DIFFUSE),
        r.get_material_fv(gl::FRONT, gl::DIFFUSE),
        "colour material tracked the last colour"
    );
    assert_eq!(
        c.get_floatv(gl::CURRENT_COLOR),
        r.get_floatv(gl::CURRENT_COLOR)
    );
    assert_eq!(
        c.get_floatv(gl::CURRENT_NORMAL),
        r.get_floatv(gl::CURRENT_NORMAL)
    );
}

#[test]
fn compile_and_execute_draws_while_compiling_and_again_when_called() {
    let expected = reference(lit_scene);
    let mut c = ctx();
    c.new_list(7, gl::COMPILE_AND_EXECUTE);
    lit_scene(&mut c);
    c.end_list();
    assert_eq!(c.get_error(), None);
    assert_eq!(pixels(&c), expected);
    c.clear(gl::COLOR_BUFFER_BIT | gl::DEPTH_BUFFER_BIT);
    c.load_identity();
    c.disable(gl::LIGHTING);
    c.call_list(7);
    assert_eq!(pixels(&c), expected);
    // Nested calls under COMPILE_AND_EXECUTE are compiled once, as the one glCallList.
    c.new_list(8, gl::COMPILE_AND_EXECUTE);
    c.scale_f(2.0, 1.0, 1.0);
    c.end_list();
    c.load_identity();
    c.new_list(9, gl::COMPILE_AND_EXECUTE);
    c.call_list(8);
    c.call_list(8);
    c.end_list();
    assert_eq!(modelview(&mut c)[0], 4.0, "executed while compiled: 2 * 2");
    c.load_identity();
    c.call_list(9);
    assert_eq!(
        modelview(&mut c)[0],
        4.0,
        "list 9 holds two calls of list 8"
    );
}

fn identity() -> Vec<f32> {
    let mut m = vec![0.0; 16];
    for i in 0..4 {
        m[i * 5] = 1.0;
    }
    m
}

/// Lists `base + k` for k in 1..=3 that make the modelview translation encode the order
/// in which they ran: each is `glScalef(10, 1, 1); glTranslatef(k, 0, 0)`, so after lists
/// k1, k2, k3 the x translation is 10 k1 + 100 k2 + 1000 k3.
fn digit_lists(c: &mut Context, base: u32) {
    for k in 1..=3 {
        c.new_list(base + k, gl::COMPILE);
        c.scale_f(10.0, 1.0, 1.0);
        c.translate_f(k as f32, 0.0, 0.0);
        c.end_list();
    }
}

fn run_call_lists(c: &mut Context, n: i32, ty: u32, bytes: &[u8]) -> f32 {
    c.load_identity();
    c.call_lists(n, ty, bytes);
    modelview(c)[12]
}

#[test]
fn call_lists_reads_every_type_and_adds_the_list_base() {
    let mut c = ctx();
    digit_lists(&mut c, 100);
    c.list_base(100);
    assert_eq!(c.get_integerv(gl::LIST_BASE), vec![100]);
    // Lists 101, 102, 103 in this order: 10 + 200 + 3000.
    let order = 3210.0;
    let ne = |v: &[i32], size: usize| -> Vec<u8> {
        v.iter()
            .flat_map(|&x| x.to_ne_bytes()[..size].to_vec())
            .collect()
    };
    let cases: Vec<(u32, Vec<u8>)> = vec![
        (gl::UNSIGNED_BYTE, vec![1, 2, 3]),
        (
            gl::SHORT,
            [1i16, 2, 3].iter().flat_map(|v| v.to_ne_bytes()).collect(),
        ),
        (
            gl::UNSIGNED_SHORT,
            [1u16, 2, 3].iter().flat_map(|v| v.to_ne_bytes()).collect(),
        ),
        (gl::INT, ne(&[1, 2, 3], 4)),
        (gl::UNSIGNED_INT, ne(&[1, 2, 3], 4)),
        (
            gl::FLOAT,
            [1.0f32, 2.0, 3.0]
                .iter()
                .flat_map(|v| v.to_ne_bytes())
                .collect(),
        ),
        // The _BYTES types are big-endian by definition (section 5.4).
        (gl::TWO_BYTES, vec![0, 1, 0, 2, 0, 3]),
        (gl::THREE_BYTES, vec![0, 0, 1, 0, 0, 2, 0, 0, 3]),
        (gl::FOUR_BYTES, vec![0, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0, 3]),
    ];
    for (ty, bytes) in &cases {
        assert_eq!(run_call_lists(&mut c, 3, *ty, bytes), order, "type {ty:#x}");
        assert_eq!(c.get_error(), None);
    }
    // Signed offsets below the base: 104 - 3 = 101, ...
    c.list_base(104);
    assert_eq!(
        run_call_lists(
            &mut c,
            3,
            gl::BYTE,
            &[(-3i8) as u8, (-2i8) as u8, (-1i8) as u8]
        ),
        order
    );
    assert_eq!(
        run_call_lists(
            &mut c,
            3,
            gl::SHORT,
            &[-3i16, -2, -1]
                .iter()
                .flat_map(|v| v.to_ne_bytes())
                .collect::<Vec<_>>()
        ),
        order
    );
    // Order and repetition are kept; undefined lists (base + 0, base + 50) are skipped.
    c.list_base(100);
    assert_eq!(
        run_call_lists(&mut c, 5, gl::UNSIGNED_BYTE, &[3, 0, 1, 50, 3]),
        3.0 * 10.0 + 100.0 + 3.0 * 1000.0
    );
    // Only n values are read.
    assert_eq!(run_call_lists(&mut c, 1, gl::UNSIGNED_BYTE, &[2, 3]), 20.0);
    // Errors: negative count, unknown type, a slice shorter than n values.
    run_call_lists(&mut c, -1, gl::UNSIGNED_BYTE, &[1]);
    assert_eq!(c.get_error(), Some(GlError::InvalidValue));
    run_call_lists(&mut c, 1, gl::DOUBLE, &[0; 8]);
    assert_eq!(c.get_error(), Some(GlError::InvalidEnum));
    assert_eq!(
        run_call_lists(&mut c, 2, gl::UNSIGNED_SHORT, &[1, 0, 2]),
        0.0
    );
    assert_eq!(c.get_error(), Some(GlError::InvalidValue));
    // glListBase is compiled: it changes the base when the list executes.
    c.new_list(1, gl::COMPILE);
    c.list_base(7);
    c.end_list();
    assert_eq!(c.get_integerv(gl::LIST_BASE), vec![100]);
    c.call_list(1);
    assert_eq!(c.get_integerv(gl::LIST_BASE), vec![7]);
    // A compiled glCallLists uses the base at execution.
    c.new_list(2, gl::COMPILE);
    c.call_lists(2, gl::UNSIGNED_BYTE, &[1, 2]);
    c.end_list();
    c.list_base(100);
    c.load_identity();
    c.call_list(2);
    assert_eq!(modelview(&mut c)[12], 210.0);
    assert_eq!(c.get_error(), None);
}

#[test]
fn nested_lists_run_in_order_and_nesting_stops_at_64() {
    let mut c = ctx();
    assert_eq!(c.get_integerv(gl::MAX_LIST_NESTING), vec![64]);
    digit_lists(&mut c, 0);
    c.new_list(10, gl::COMPILE);
    c.call_list(3);
    c.call_list(1);
    c.end_list();
    c.new_list(11, gl::COMPILE);
    c.call_list(2);
    c.call_list(10);
    c.end_list();
    c.call_list(11);
    // 2, 3, 1: 20 + 300 + 1000.
    assert_eq!(modelview(&mut c)[12], 1320.0);
    // A list that calls itself: each level translates by 1, and the call at depth 64 (the
    // 65th) is ignored, so 64 levels ran. No error is raised.
    c.new_list(20, gl::COMPILE);
    c.translate_f(1.0, 0.0, 0.0);
    c.call_list(20);
    c.end_list();
    c.load_identity();
    c.call_list(20);
    assert_eq!(modelview(&mut c)[12], 64.0);
    assert_eq!(c.get_error(), None);
    // A chain 65 deep from the top: lists 30..=94, each calling the next after translating.
    for n in 30..=94 {
        c.new_list(n, gl::COMPILE);
        c.translate_f(1.0, 0.0, 0.0);
        c.call_list(n + 1);
        c.end_list();
    }
    c.load_identity();
    c.call_list(30);
    assert_eq!(modelview(&mut c)[12], 64.0);
    // An undefined list does nothing, without error.
    c.load_identity();
    c.call_list(12345);
    assert_eq!(modelview(&mut c), identity());
    assert_eq!(c.get_error(), None);
}

type Call = Box<dyn Fn(&mut Context)>;

#[test]
fn errors_of_compiled_commands_are_raised_when_the_list_executes() {
    let mut c = ctx();
    c.new_list(1, gl::COMPILE);
    c.matrix_mode(0x1234);
    assert_eq!(c.get_error(), None);
    c.end_list();
    c.call_list(1);
    assert_eq!(c.get_error(), Some(GlError::InvalidEnum));
    c.call_list(1);
    assert_eq!(c.get_error(), Some(GlError::InvalidEnum), "every execution");
    // The same with the other kinds: a bad value, a stack underflow, a draw error, an
    // unmatched glEnd, a state call inside glBegin/glEnd.
    let cases: Vec<(Call, GlError)> = vec![
        (Box::new(|c| c.line_width(-1.0)), GlError::InvalidValue),
        (Box::new(|c| c.pop_matrix()), GlError::StackUnderflow),
        (
            Box::new(|c| c.draw_arrays(gl::TRIANGLES, 0, -1)),
            GlError::InvalidValue,
        ),
        (
            Box::new(|c| c.draw_arrays(0x99, 0, 3)),
            GlError::InvalidEnum,
        ),
        (Box::new(|c| c.end()), GlError::InvalidOperation),
        (Box::new(|c| c.begin(0x99)), GlError::InvalidEnum),
        (
            Box::new(|c| c.multi_tex_coord_4f(gl::TEXTURE0 + 99, 0.0, 0.0, 0.0, 1.0)),
            GlError::InvalidEnum,
        ),
        (
            Box::new(|c| c.vertex_attrib_4f(99, 0.0, 0.0, 0.0, 1.0)),
            GlError::InvalidValue,
        ),
        (
            Box::new(|c| {
                c.begin(gl::POINTS);
                c.enable(gl::BLEND);
                c.vertex_2f(0.0, 0.0);
                c.end();
            }),
            GlError::InvalidOperation,
        ),
        (
            Box::new(|c| {
                c.begin(gl::POINTS);
                c.begin(gl::POINTS);
                c.end();
            }),
            GlError::InvalidOperation,
        ),
    ];
    for (i, (call, e)) in cases.iter().enumerate() {
        // The reference: the error the call raises without a list.
        let mut r = ctx();
        call(&mut r);
        assert_eq!(r.get_error(), Some(*e), "case {i} without a list");
        c.new_list(2, gl::COMPILE);
        call(&mut c);
        assert_eq!(c.get_error(), None, "case {i} at compile time");
        c.end_list();
        assert_eq!(c.get_error(), None, "case {i} at glEndList");
        c.call_list(2);
        assert_eq!(c.get_error(), Some(*e), "case {i} at execution");
        assert!(!c.in_begin_end(), "case {i}");
        assert!(!c.is_enabled(gl::BLEND), "case {i}");
    }
}

#[test]
fn new_list_and_end_list_errors() {
    let mut c = ctx();
    c.new_list(0, gl::COMPILE);
    assert_eq!(c.get_error(), Some(GlError::InvalidValue));
    c.new_list(1, gl::COMPILE + 5);
    assert_eq!(c.get_error(), Some(GlError::InvalidEnum));
    c.end_list();
    assert_eq!(
        c.get_error(),
        Some(GlError::InvalidOperation),
        "no glNewList"
    );
    c.begin(gl::POINTS);
    c.new_list(1, gl::COMPILE);
    assert_eq!(
        c.get_error(),
        Some(GlError::InvalidOperation),
        "inside glBegin"
    );
    c.end();
    assert_eq!(c.get_integerv(gl::LIST_INDEX), vec![0]);
    assert_eq!(c.get_integerv(gl::LIST_MODE), vec![0]);
    c.new_list(5, gl::COMPILE_AND_EXECUTE);
    assert_eq!(c.get_integerv(gl::LIST_INDEX), vec![5]);
    assert_eq!(
        c.get_integerv(gl::LIST_MODE),
        vec![gl::COMPILE_AND_EXECUTE as i32]
    );
    c.new_list(6, gl::COMPILE);
    assert_eq!(
        c.get_error(),
        Some(GlError::InvalidOperation),
        "nested glNewList"
    );
    assert_eq!(c.get_integerv(gl::LIST_INDEX), vec![5]);
    // glEndList between an executed glBegin and glEnd is an error and ends nothing.
    c.begin(gl::POINTS);
    c.end_list();
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation));
    c.end();
    assert_eq!(c.get_integerv(gl::LIST_INDEX), vec![5]);
    c.end_list();
    assert_eq!(c.get_error(), None);
    assert!(c.is_list(5));
    assert!(!c.is_list(6));
}

#[test]
fn gen_is_and_delete_lists() {
    let mut c = ctx();
    assert_eq!(c.gen_lists(0), 0);
    let first = c.gen_lists(3);
    assert_eq!(first, 1, "a new context has no lists");
    assert!(
        (1..=3).all(|n| c.is_list(n)),
        "glGenLists creates empty lists"
    );
    assert!(!c.is_list(4) && !c.is_list(0));
    c.call_list(2); // empty: nothing, no error
    assert_eq!(c.get_error(), None);
    c.new_list(10, gl::COMPILE);
    c.end_list();
    assert_eq!(c.gen_lists(2), 11, "after the largest name");
    c.gen_lists(-1);
    assert_eq!(c.get_error(), Some(GlError::InvalidValue));
    c.delete_lists(2, 10);
    assert!(c.is_list(1) && !c.is_list(2) && !c.is_list(10) && !c.is_list(11));
    assert!(c.is_list(12));
    c.delete_lists(1, -1);
    assert_eq!(c.get_error(), Some(GlError::InvalidValue));
    c.delete_lists(u32::MAX - 1, i32::MAX);
    assert_eq!(c.get_error(), None, "names past the end are skipped");
    c.delete_lists(0, i32::MAX);
    assert!(!c.is_list(1) && !c.is_list(12));
    assert_eq!(c.gen_lists(1), 1, "freed names are reused");
}

#[test]
fn commands_gl_executes_immediately_are_not_compiled() {
    let mut c = ctx();
    c.new_list(1, gl::COMPILE);
    // Each takes effect now.
    let tex = c.gen_textures(1);
    assert_eq!(tex.len(), 1);
    assert!(
        !c.is_texture(tex[0]),
        "a name from glGenTextures is no object yet"
    );
    c.pixel_store_i(gl::UNPACK_ALIGNMENT, 1);
    c.enable_client_state(gl::VERTEX_ARRAY);
    c.vertex_pointer(2, gl::FLOAT, 0, Pointer::floats(&[0.0; 6]));
    let buf = c.gen_buffers(1);
    c.bind_buffer(gl::ARRAY_BUFFER, buf[0]);
    c.buffer_data(gl::ARRAY_BUFFER, 16, Some(&[0; 16]), gl::STATIC_DRAW);
    let prog = c.create_program();
    let lists = c.gen_lists(2);
    c.delete_lists(lists, 1);
    assert!(c.is_program(prog));
    assert_eq!(c.get_integerv(gl::UNPACK_ALIGNMENT), vec![1]);
    assert!(c.is_enabled(gl::VERTEX_ARRAY));
    assert_eq!(
        c.get_integerv(gl::ARRAY_BUFFER_BINDING),
        vec![buf[0] as i32]
    );
    assert_eq!(
        c.get_buffer_parameter_iv(gl::ARRAY_BUFFER, gl::BUFFER_SIZE),
        Some(16)
    );
    assert!(!c.is_list(lists) && c.is_list(lists + 1));
    c.finish();
    c.flush();
    assert_eq!(c.get_error(), None);
    c.end_list();
    // Undo them, then run the list: it holds none of them.
    c.pixel_store_i(gl::UNPACK_ALIGNMENT, 4);
    c.disable_client_state(gl::VERTEX_ARRAY);
    c.bind_buffer(gl::ARRAY_BUFFER, 0);
    c.call_list(1);
    assert_eq!(c.get_integerv(gl::UNPACK_ALIGNMENT), vec![4]);
    assert!(!c.is_enabled(gl::VERTEX_ARRAY));
    assert_eq!(c.get_integerv(gl::ARRAY_BUFFER_BINDING), vec![0]);
    assert_eq!(c.get_error(), None);
}

#[test]
fn deleting_a_list_while_compiling_another() {
    let mut c = ctx();
    digit_lists(&mut c, 0);
    c.new_list(10, gl::COMPILE);
    c.call_list(1);
    c.delete_lists(1, 1); // now, not when list 10 runs
    assert!(!c.is_list(1));
    c.call_list(2);
    c.end_list();
    c.call_list(10);
    // List 1 no longer exists when list 10 runs: only list 2 (20).
    assert_eq!(modelview(&mut c)[12], 20.0);
    // A list that deletes itself while it runs finishes (the deletion is not compiled,
    // so this is a list replaced while another context... here: redefined by glNewList).
    c.new_list(2, gl::COMPILE);
    c.translate_f(5.0, 0.0, 0.0);
    c.end_list();
    c.load_identity();
    c.call_list(10);
    assert_eq!(modelview(&mut c)[12], 5.0, "list 10 calls list 2 by name");
    assert_eq!(c.get_error(), None);
}

/// A triangle fan covering the left half and a triangle on the right, in vertex arrays
/// with colours.
fn array_setup(c: &mut Context) -> (Vec<f32>, Vec<f32>) {
    let pos = vec![
        -1.0, -1.0, 0.0, -1.0, 0.0, 1.0, -1.0, 1.0, // fan
        0.2, -0.5, 0.9, -0.5, 0.5, 0.8, // triangle
    ];
    let col = vec![
        1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 0.0, //
        0.5, 0.5, 0.5, 0.2, 0.9, 0.4, 0.7, 0.1, 0.8,
    ];
    c.enable_client_state(gl::VERTEX_ARRAY);
    c.enable_client_state(gl::COLOR_ARRAY);
    c.vertex_pointer(2, gl::FLOAT, 0, Pointer::floats(&pos));
    c.color_pointer(3, gl::FLOAT, 0, Pointer::floats(&col));
    (pos, col)
}

fn array_draws(c: &mut Context) {
    c.draw_arrays(gl::TRIANGLE_FAN, 0, 4);
    c.draw_elements(
        gl::TRIANGLES,
        3,
        gl::UNSIGNED_SHORT,
        &Pointer::Client(ClientArray::from_slice(&[4u16, 5, 6])),
    );
}

#[test]
fn array_draws_are_compiled_with_the_arrays_of_compile_time() {
    let expected = reference(|c| {
        array_setup(c);
        array_draws(c);
    });
    let mut c = ctx();
    array_setup(&mut c);
    c.new_list(1, gl::COMPILE);
    array_draws(&mut c);
    c.draw_range_elements(
        gl::TRIANGLES,
        4,
        6,
        3,
        gl::UNSIGNED_BYTE,
        &Pointer::Client(ClientArray::from_slice(&[4u8, 5, 6])),
    );
    c.end_list();
    // Other arrays, or none, when the list runs: the compiled vertices are drawn.
    c.vertex_pointer(2, gl::FLOAT, 0, Pointer::floats(&[9.0; 14]));
    c.disable_client_state(gl::COLOR_ARRAY);
    c.call_list(1);
    assert_eq!(c.get_error(), None);
    assert_eq!(pixels(&c), expected);
    c.clear(gl::COLOR_BUFFER_BIT);
    c.disable_client_state(gl::VERTEX_ARRAY);
    c.call_list(1);
    assert_eq!(pixels(&c), expected);
    // glArrayElement inside glBegin/glEnd, compiled the same way.
    let mut c = ctx();
    array_setup(&mut c);
    c.new_list(2, gl::COMPILE);
    c.begin(gl::TRIANGLE_FAN);
    for i in 0..4 {
        c.array_element(i);
    }
    c.end();
    c.end_list();
    c.disable_client_state(gl::VERTEX_ARRAY);
    c.call_list(2);
    let fan = reference(|c| {
        array_setup(c);
        c.draw_arrays(gl::TRIANGLE_FAN, 0, 4);
    });
    assert_eq!(pixels(&c), fan);
    // Arrays too short for the draw: the error is raised when the list runs.
    let mut c = ctx();
    array_setup(&mut c);
    c.new_list(3, gl::COMPILE);
    c.draw_arrays(gl::TRIANGLES, 5, 3);
    c.end_list();
    assert_eq!(c.get_error(), None);
    c.call_list(3);
    assert_eq!(c.get_error(), Some(GlError::InvalidOperation));
}

#[test]
fn attributes_a_list_does_not_give_are_the_current_values_when_it_runs() {
    let mut c = ctx();
    c.new_list(1, gl::COMPILE);
    c.begin(gl::TRIANGLES);
    c.vertex_2f(-1.0, -1.0);
    c.vertex_2f(1.0, -1.0);
    c.color_3f(0.0, 0.0, 1.0); // given from the third vertex on
    c.vertex_2f(-1.0, 1.0);
    c.end();
    c.end_list();
    for (color, first_two) in [
        ([1.0, 0.0, 0.0], [255u8, 0, 0]),
        ([0.0, 1.0, 0.0], [0, 255, 0]),
    ] {
        c.clear(gl::COLOR_BUFFER_BIT);
        c.color_3f(color[0], color[1], color[2]);
        c.call_list(1);
        let expected = reference(|r| {
            r.color_3f(color[0], color[1], color[2]);
            r.begin(gl::TRIANGLES);
            r.vertex_2f(-1.0, -1.0);
            r.vertex_2f(1.0, -1.0);
            r.color_3f(0.0, 0.0, 1.0);
            r.vertex_2f(-1.0, 1.0);
            r.end();
        });
        assert_eq!(pixels(&c), expected);
        // Smooth shading from the current colour at (-1, -1) to blue at (-1, 1): the
        // bottom-left pixel is nearly the current colour.
        let p = px(&c, 0, 0);
        assert!(
            (0..3).all(|i| (p[i] as i32 - first_two[i] as i32).abs() <= 8),
            "{p:?}"
        );
        // The colour given last is current afterwards.
        assert_eq!(c.get_floatv(gl::CURRENT_COLOR), vec![0.0, 0.0, 1.0, 1.0]);
    }
}

#[test]
fn a_primitive_may_begin_in_one_list_and_end_in_another() {
    let tri = |c: &mut Context| {
        c.color_3f(1.0, 1.0, 0.0);
        c.vertex_2f(-1.0, -1.0);
        c.vertex_2f(1.0, -1.0);
    };
    let expected = reference(|r| {
        r.begin(gl::TRIANGLES);
        tri(r);
        r.vertex_2f(0.0, 1.0);
        r.end();
    });
    let mut c = ctx();
    c.new_list(1, gl::COMPILE);
    c.begin(gl::TRIANGLES);
    tri(&mut c);
    c.end_list();
    assert_eq!(c.get_error(), None);
    c.new_list(2, gl::COMPILE);
    c.vertex_2f(0.0, 1.0);
    c.end();
    c.end_list();
    c.call_list(1);
    assert!(c.in_begin_end());
    c.call_list(2);
    assert!(!c.in_begin_end());
    assert_eq!(c.get_error(), None);
    assert_eq!(pixels(&c), expected);
}

#[test]
fn texture_uploads_are_compiled_with_the_unpack_state_of_compile_time() {
    // A 2x2 RGB texture with rows padded to 4 bytes by the default alignment.
    let texels: [u8; 16] = [
        255, 0, 0, 0, 255, 0, 0, 0, //
        0, 0, 255, 255, 255, 255, 0, 0,
    ];
    let draw = |c: &mut Context| {
        c.enable(gl::TEXTURE_2D);
        c.begin(gl::QUADS);
        for (s, t) in [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)] {
            c.tex_coord_2f(s, t);
            c.vertex_2f(s * 2.0 - 1.0, t * 2.0 - 1.0);
        }
        c.end();
    };
    let setup = |c: &mut Context| {
        let t = c.gen_textures(1)[0];
        c.bind_texture(gl::TEXTURE_2D, t);
        c.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_MIN_FILTER, gl::NEAREST as i32);
        c.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_MAG_FILTER, gl::NEAREST as i32);
    };
    let expected = reference(|r| {
        setup(r);
        r.tex_image_2d(
            gl::TEXTURE_2D,
            0,
            gl::RGB as i32,
            2,
            2,
            0,
            gl::RGB,
            gl::UNSIGNED_BYTE,
            Pixels::U8(&texels),
        );
        draw(r);
    });
    let mut c = ctx();
    setup(&mut c);
    c.new_list(1, gl::COMPILE);
    c.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        gl::RGB as i32,
        2,
        2,
        0,
        gl::RGB,
        gl::UNSIGNED_BYTE,
        Pixels::U8(&texels),
    );
    c.end_list();
    c.pixel_store_i(gl::UNPACK_ALIGNMENT, 1); // would unpack the rows differently
    c.call_list(1);
    draw(&mut c);
    assert_eq!(c.get_error(), None);
    assert_eq!(pixels(&c), expected);
    assert_eq!(c.get_integerv(gl::UNPACK_ALIGNMENT), vec![1], "restored");
    assert_eq!(px(&c, 0, 0), [255, 0, 0, 255], "texel (0, 0)");
    assert_eq!(px(&c, W - 1, W - 1), [255, 255, 255, 255], "texel (1, 1)");
}

#[test]
fn shaders_and_uniforms_in_lists() {
    let vs = "void main() { gl_Position = gl_Vertex; }";
    let fs = "uniform vec4 tint; void main() { gl_FragColor = tint; }";
    let mut c = ctx();
    let p = common::program(&mut c, Some(vs), Some(fs));
    let loc = c.get_uniform_location(p, "tint");
    c.new_list(1, gl::COMPILE);
    c.use_program(p);
    c.uniform_4fv(loc, 1, &[0.0, 1.0, 0.0, 1.0]);
    c.begin(gl::TRIANGLES);
    for (x, y) in [(-1.0, -1.0), (3.0, -1.0), (-1.0, 3.0)] {
        c.vertex_2f(x, y);
    }
    c.end();
    c.use_program(0);
    c.end_list();
    assert_eq!(c.get_integerv(gl::CURRENT_PROGRAM), vec![0]);
    c.call_list(1);
    assert_eq!(c.get_error(), None);
    assert_eq!(px(&c, 5, 5), [0, 255, 0, 255]);
    assert_eq!(c.get_integerv(gl::CURRENT_PROGRAM), vec![0]);
}

#[test]
fn a_share_group_shares_lists_across_threads_and_others_do_not_see_them() {
    let mut a = ctx();
    let mut opts = ContextOptions::new(W, W);
    opts.share = Some(a.share_group());
    let mut b = Context::with_options(opts).expect("context");
    let mut outsider = ctx();
    assert!(a.share_group().same_group(&b.share_group()));
    assert!(!a.share_group().same_group(&outsider.share_group()));
    let expected = reference(lit_scene);
    a.new_list(1, gl::COMPILE);
    lit_scene(&mut a);
    a.end_list();
    assert!(b.is_list(1));
    assert!(!outsider.is_list(1));
    outsider.call_list(1);
    assert_eq!(pixels(&outsider), reference(|_| {}));
    // Both draw the list at once, on two threads; b also defines list 2 for a.
    let (pa, pb) = std::thread::scope(|s| {
        let ta = s.spawn(|| {
            for _ in 0..5 {
                a.call_list(1);
            }
            pixels(&a)
        });
        let tb = s.spawn(|| {
            for _ in 0..5 {
                b.clear(gl::COLOR_BUFFER_BIT | gl::DEPTH_BUFFER_BIT);
                b.call_list(1);
            }
            b.new_list(2, gl::COMPILE);
            b.translate_f(3.0, 0.0, 0.0);
            b.end_list();
            pixels(&b)
        });
        (ta.join().expect("thread a"), tb.join().expect("thread b"))
    });
    assert_eq!(pa, expected);
    assert_eq!(pb, expected);
    a.load_identity();
    a.call_list(2);
    assert_eq!(modelview(&mut a)[12], 3.0);
    // Deleting in one context deletes for the group.
    b.delete_lists(1, 2);
    assert!(!a.is_list(1) && !a.is_list(2));
    assert_eq!(a.get_error(), None);
    assert_eq!(b.get_error(), None);
    // The list being compiled and the list base are per context.
    a.new_list(5, gl::COMPILE);
    assert_eq!(b.get_integerv(gl::LIST_INDEX), vec![0]);
    b.list_base(9);
    assert_eq!(a.get_integerv(gl::LIST_BASE), vec![0]);
    a.end_list();
}

/// The speed of a 20k-triangle static mesh drawn from a display list, a buffer object and
/// immediate mode (`cargo test --release -p tessera-engine --test lists -- --ignored
/// --nocapture`). Prints the ratios; asserts only that the list draws the same pixels.
#[test]
#[ignore]
fn timing_list_vs_vbo_vs_immediate() {
    const N: usize = 20_000;
    let size = 256;
    let mut c = Context::with_framebuffer(size, size, true);
    // A 100 x 100 grid of quads (2 triangles each) over the viewport.
    let mut pos = Vec::with_capacity(N * 9);
    let mut nrm = Vec::with_capacity(N * 9);
    let g = 100;
    for j in 0..g {
        for i in 0..g {
            let x0 = -1.0 + 2.0 * i as f32 / g as f32;
            let y0 = -1.0 + 2.0 * j as f32 / g as f32;
            let d = 2.0 / g as f32;
            for (x, y) in [
                (x0, y0),
                (x0 + d, y0),
                (x0 + d, y0 + d),
                (x0, y0),
                (x0 + d, y0 + d),
                (x0, y0 + d),
            ] {
                pos.extend_from_slice(&[x, y, 0.0]);
                nrm.extend_from_slice(&[x * 0.3, y * 0.3, 1.0]);
            }
        }
    }
    c.enable(gl::LIGHTING);
    c.enable(gl::LIGHT0);
    let immediate = |c: &mut Context| {
        c.begin(gl::TRIANGLES);
        for (p, n) in pos.chunks_exact(3).zip(nrm.chunks_exact(3)) {
            c.normal_3f(n[0], n[1], n[2]);
            c.vertex_3f(p[0], p[1], p[2]);
        }
        c.end();
    };
    c.new_list(1, gl::COMPILE);
    immediate(&mut c);
    c.end_list();
    let bufs = c.gen_buffers(2);
    let bytes = |v: &[f32]| v.iter().flat_map(|x| x.to_ne_bytes()).collect::<Vec<u8>>();
    c.bind_buffer(gl::ARRAY_BUFFER, bufs[0]);
    c.buffer_data(
        gl::ARRAY_BUFFER,
        (pos.len() * 4) as isize,
        Some(&bytes(&pos)),
        gl::STATIC_DRAW,
    );
    c.bind_buffer(gl::ARRAY_BUFFER, bufs[1]);
    c.buffer_data(
        gl::ARRAY_BUFFER,
        (nrm.len() * 4) as isize,
        Some(&bytes(&nrm)),
        gl::STATIC_DRAW,
    );
    let vbo_on = |c: &mut Context, on: bool| {
        if on {
            c.bind_buffer(gl::ARRAY_BUFFER, bufs[0]);
            c.vertex_pointer(3, gl::FLOAT, 0, Pointer::Offset(0));
            c.bind_buffer(gl::ARRAY_BUFFER, bufs[1]);
            c.normal_pointer(gl::FLOAT, 0, Pointer::Offset(0));
            c.bind_buffer(gl::ARRAY_BUFFER, 0);
            c.enable_client_state(gl::VERTEX_ARRAY);
            c.enable_client_state(gl::NORMAL_ARRAY);
        } else {
            c.disable_client_state(gl::VERTEX_ARRAY);
            c.disable_client_state(gl::NORMAL_ARRAY);
        }
    };
    let time = |c: &mut Context, f: &dyn Fn(&mut Context)| {
        for _ in 0..3 {
            f(c); // warm-up: kernels compiled and tiered up
        }
        let reps = 30;
        let t = std::time::Instant::now();
        for _ in 0..reps {
            f(c);
        }
        c.finish();
        t.elapsed().as_secs_f64() / reps as f64
    };
    let list = time(&mut c, &|c| c.call_list(1));
    let list_px = pixels_of(&c, size);
    vbo_on(&mut c, true);
    let vbo = time(&mut c, &|c| c.draw_arrays(gl::TRIANGLES, 0, (N * 3) as i32));
    let vbo_px = pixels_of(&c, size);
    vbo_on(&mut c, false);
    let imm = time(&mut c, &immediate);
    assert_eq!(c.get_error(), None);
    assert_eq!(list_px, vbo_px);
    println!(
        "20k triangles per frame: list {:.2} ms, VBO {:.2} ms, immediate {:.2} ms; \
         list/VBO {:.2}, immediate/list {:.2}",
        list * 1e3,
        vbo * 1e3,
        imm * 1e3,
        list / vbo,
        imm / list
    );
}

fn pixels_of(c: &Context, size: u32) -> Vec<u8> {
    c.read_pixels_rgba8(0, 0, size, size)
}

/// A context of `group`'s share group.
fn shared_with(group: &Context) -> Context {
    let mut opts = ContextOptions::new(W, W);
    opts.share = Some(group.share_group());
    Context::with_options(opts).expect("context")
}

/// Draws a full-viewport quad textured with the 2D texture bound, nearest filtering.
fn textured_quad(c: &mut Context) {
    c.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_MIN_FILTER, gl::NEAREST as i32);
    c.enable(gl::TEXTURE_2D);
    c.begin(gl::QUADS);
    for (s, t) in [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)] {
        c.tex_coord_2f(s, t);
        c.vertex_2f(s * 2.0 - 1.0, t * 2.0 - 1.0);
    }
    c.end();
}

fn upload_1x1(c: &mut Context, rgba: [u8; 4]) {
    c.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        gl::RGBA as i32,
        1,
        1,
        0,
        gl::RGBA,
        gl::UNSIGNED_BYTE,
        Pixels::U8(&rgba),
    );
}

#[test]
fn a_share_group_shares_texture_and_buffer_objects_across_threads() {
    let mut a = ctx();
    let mut b = shared_with(&a);
    let mut outsider = ctx();
    // A texture and a vertex buffer made in a, used by b on another thread.
    let tex = a.gen_textures(1)[0];
    a.bind_texture(gl::TEXTURE_2D, tex);
    upload_1x1(&mut a, [0, 255, 0, 255]);
    let buf = a.gen_buffers(1)[0];
    let tri: Vec<u8> = [-1.0f32, -1.0, 1.0, -1.0, -1.0, 1.0]
        .iter()
        .flat_map(|v| v.to_ne_bytes())
        .collect();
    a.bind_buffer(gl::ARRAY_BUFFER, buf);
    a.buffer_data(gl::ARRAY_BUFFER, 24, Some(&tri), gl::STATIC_DRAW);
    assert!(b.is_texture(tex) && b.is_buffer(buf));
    assert!(!outsider.is_texture(tex) && !outsider.is_buffer(buf));
    // Names come from one namespace: b's next names are new in a too.
    let (tex2, buf2) = (b.gen_textures(1)[0], b.gen_buffers(1)[0]);
    assert_ne!(tex2, tex);
    assert_ne!(buf2, buf);
    // Bindings are per context: b has nothing bound yet.
    assert_eq!(b.get_integerv(gl::TEXTURE_BINDING_2D), vec![0]);
    assert_eq!(b.get_integerv(gl::ARRAY_BUFFER_BINDING), vec![0]);
    let pb = std::thread::spawn(move || {
        b.bind_texture(gl::TEXTURE_2D, tex);
        textured_quad(&mut b);
        let quad = px(&b, 3, 3);
        b.disable(gl::TEXTURE_2D);
        b.clear(gl::COLOR_BUFFER_BIT);
        b.bind_buffer(gl::ARRAY_BUFFER, buf);
        b.vertex_pointer(2, gl::FLOAT, 0, Pointer::Offset(0));
        b.enable_client_state(gl::VERTEX_ARRAY);
        // Magenta: the texels below are GL_MODULATEd by it from here on.
        b.color_3f(1.0, 0.0, 1.0);
        b.draw_arrays(gl::TRIANGLES, 0, 3);
        assert_eq!(b.get_error(), None);
        (quad, px(&b, 2, 2), px(&b, W - 2, W - 2), b)
    });
    // Meanwhile a draws with the same texture.
    textured_quad(&mut a);
    assert_eq!(px(&a, 3, 3), [0, 255, 0, 255]);
    let (quad, inside, outside, mut b) = pb.join().expect("thread b");
    assert_eq!(quad, [0, 255, 0, 255], "b sampled a's texture");
    assert_eq!(inside, [255, 0, 255, 255], "b drew a's buffer");
    assert_eq!(
        outside,
        [0, 0, 0, 0],
        "outside the triangle: the clear colour"
    );
    // An edit in a is seen by b when b binds the object again.
    upload_1x1(&mut a, [0, 0, 255, 255]);
    b.clear(gl::COLOR_BUFFER_BIT);
    b.bind_texture(gl::TEXTURE_2D, tex);
    textured_quad(&mut b);
    assert_eq!(px(&b, 3, 3), [0, 0, 255, 255]);
    // Deleting frees the names for the group; an object b still has bound lives on there.
    a.delete_textures(&[tex]);
    a.delete_buffers(&[buf]);
    assert!(!b.is_texture(tex) && !b.is_buffer(buf));
    assert_eq!(
        a.get_integerv(gl::TEXTURE_BINDING_2D),
        vec![0],
        "a's binding reverts"
    );
    assert_eq!(
        b.get_integerv(gl::TEXTURE_BINDING_2D),
        vec![tex as i32],
        "b's stays"
    );
    b.clear(gl::COLOR_BUFFER_BIT);
    textured_quad(&mut b);
    assert_eq!(
        px(&b, 3, 3),
        [0, 0, 255, 255],
        "the deleted texture still draws in b"
    );
    b.disable(gl::TEXTURE_2D);
    b.draw_arrays(gl::TRIANGLES, 0, 3);
    assert_eq!(
        b.get_error(),
        None,
        "the deleted buffer still sources b's array"
    );
    // Edits of the object b still holds stay in b.
    upload_1x1(&mut b, [255, 255, 0, 255]);
    b.color_3f(1.0, 1.0, 1.0); // GL_MODULATE by white: the texel itself
    b.clear(gl::COLOR_BUFFER_BIT);
    b.enable(gl::TEXTURE_2D);
    textured_quad(&mut b);
    assert_eq!(px(&b, 3, 3), [255, 255, 0, 255]);
    assert!(!a.is_texture(tex));
    // Binding the freed name makes a new, empty object, in the group.
    b.bind_texture(gl::TEXTURE_2D, tex);
    assert!(a.is_texture(tex));
    assert_eq!(
        b.get_tex_level_parameter_iv(gl::TEXTURE_2D, 0, gl::TEXTURE_WIDTH),
        Some(0)
    );
    assert_eq!(a.get_error(), None);
    assert_eq!(b.get_error(), None);
    assert_eq!(outsider.get_error(), None);
}

#[test]
fn a_texture_bound_to_two_units_of_one_context_stays_one_object() {
    let mut c = ctx();
    let t = c.gen_textures(1)[0];
    c.active_texture(gl::TEXTURE1);
    c.bind_texture(gl::TEXTURE_2D, t);
    c.active_texture(gl::TEXTURE0);
    c.bind_texture(gl::TEXTURE_2D, t);
    upload_1x1(&mut c, [10, 20, 30, 255]);
    c.active_texture(gl::TEXTURE1);
    // The image given through unit 0 is the image of unit 1's binding.
    assert_eq!(
        c.get_tex_level_parameter_iv(gl::TEXTURE_2D, 0, gl::TEXTURE_WIDTH),
        Some(1)
    );
    assert_eq!(c.get_error(), None);
}

#[test]
fn edits_of_a_shared_object_through_two_contexts_add_up() {
    let mut a = ctx();
    let mut b = shared_with(&a);
    let t = a.gen_textures(1)[0];
    a.bind_texture(gl::TEXTURE_2D, t);
    b.bind_texture(gl::TEXTURE_2D, t);
    b.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_MIN_FILTER, gl::NEAREST as i32);
    upload_1x1(&mut a, [1, 2, 3, 4]);
    let mut c = shared_with(&a);
    c.bind_texture(gl::TEXTURE_2D, t);
    assert_eq!(
        c.get_tex_parameter_iv(gl::TEXTURE_2D, gl::TEXTURE_MIN_FILTER),
        vec![gl::NEAREST as i32],
        "b's parameter"
    );
    assert_eq!(
        c.get_tex_level_parameter_iv(gl::TEXTURE_2D, 0, gl::TEXTURE_WIDTH),
        Some(1),
        "a's image"
    );
    // The same for a buffer: b's sub-data edits the store a gave.
    let buf = a.gen_buffers(1)[0];
    a.bind_buffer(gl::ARRAY_BUFFER, buf);
    b.bind_buffer(gl::ARRAY_BUFFER, buf);
    a.buffer_data(gl::ARRAY_BUFFER, 8, None, gl::DYNAMIC_DRAW);
    b.buffer_sub_data(gl::ARRAY_BUFFER, 4, &[9, 8, 7, 6]);
    assert_eq!(b.get_error(), None);
    c.bind_buffer(gl::ARRAY_BUFFER, buf);
    let mut out = [0u8; 8];
    c.get_buffer_sub_data(gl::ARRAY_BUFFER, 0, &mut out);
    assert_eq!(out, [0, 0, 0, 0, 9, 8, 7, 6]);
    assert_eq!(
        c.get_buffer_parameter_iv(gl::ARRAY_BUFFER, gl::BUFFER_USAGE),
        Some(gl::DYNAMIC_DRAW as i32)
    );
    for x in [&mut a, &mut b, &mut c] {
        assert_eq!(x.get_error(), None);
    }
}

/// Pixel calls compile (§5.4): the raster position, a rectangle of pixels with the unpack
/// state of the compilation, a rectangle, zoom and an accumulation-free pixel transfer. The
/// list draws what the same calls draw made directly, and changing the unpack state after
/// compiling does not change what the list draws.
#[test]
fn pixel_calls_compile_with_the_unpack_state_of_their_compilation() {
    let image: Vec<u8> = (0..2 * 2 * 4).map(|i| (i * 16) as u8).collect();
    let draw = |c: &mut Context| {
        c.raster_pos_2f(-1.0, -1.0);
        c.pixel_zoom(2.0, 2.0);
        c.draw_pixels(2, 2, gl::RGBA, gl::UNSIGNED_BYTE, &image);
        c.color_3f(0.0, 1.0, 0.0);
        c.rect_f(0.0, 0.0, 0.5, 0.5);
        c.pixel_zoom(1.0, 1.0);
    };
    let mut direct = ctx();
    draw(&mut direct);
    assert_eq!(direct.get_error(), None);
    assert_ne!(pixels(&direct), pixels(&ctx()), "the calls draw");
    let mut listed = ctx();
    let l = listed.gen_lists(1);
    listed.new_list(l, gl::COMPILE);
    draw(&mut listed);
    listed.end_list();
    assert_eq!(pixels(&listed), pixels(&ctx()), "GL_COMPILE draws nothing");
    listed.pixel_store_i(gl::UNPACK_ALIGNMENT, 8);
    listed.pixel_store_i(gl::UNPACK_SKIP_PIXELS, 1);
    listed.call_list(l);
    assert_eq!(listed.get_error(), None);
    assert_eq!(pixels(&listed), pixels(&direct));
}
