//! Shader and program objects: the life cycle and queries of OpenGL 2.1 section 2.15 and
//! 6.1.14, with the error each misuse must record.

mod common;

use common::{no_error, program};
use tessera_engine::{gl, Context, GlError};

const VS: &str = "void main() { gl_Position = ftransform(); }";
const FS: &str = "uniform vec4 color; void main() { gl_FragColor = color; }";

fn shader(ctx: &mut Context, ty: u32, src: &str) -> u32 {
    let s = ctx.create_shader(ty);
    ctx.shader_source(s, &[src]);
    ctx.compile_shader(s);
    s
}

#[test]
fn shader_objects_and_their_queries() {
    let mut ctx = Context::new();
    assert_eq!(ctx.create_shader(gl::TEXTURE_2D), 0);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidEnum));
    let s = ctx.create_shader(gl::VERTEX_SHADER);
    assert!(ctx.is_shader(s) && !ctx.is_program(s));
    assert_eq!(
        ctx.get_shader_iv(s, gl::SHADER_TYPE),
        Some(gl::VERTEX_SHADER as i32)
    );
    assert_eq!(ctx.get_shader_iv(s, gl::SHADER_SOURCE_LENGTH), Some(0));
    assert_eq!(ctx.get_shader_iv(s, gl::COMPILE_STATUS), Some(0));
    // Several strings are concatenated; the length counts the terminating NUL.
    ctx.shader_source(s, &["void main() ", "{ gl_Position = ftransform(); }"]);
    assert_eq!(
        ctx.get_shader_source(s),
        "void main() { gl_Position = ftransform(); }"
    );
    assert_eq!(ctx.get_shader_iv(s, gl::SHADER_SOURCE_LENGTH), Some(43 + 1));
    ctx.compile_shader(s);
    assert_eq!(ctx.get_shader_iv(s, gl::COMPILE_STATUS), Some(1));
    no_error(&mut ctx);

    let bad = shader(
        &mut ctx,
        gl::FRAGMENT_SHADER,
        "void main() { gl_FragColor = undeclared; }",
    );
    assert_eq!(ctx.get_shader_iv(bad, gl::COMPILE_STATUS), Some(0));
    let log = ctx.get_shader_info_log(bad);
    assert!(log.contains("undeclared"), "{log}");
    assert_eq!(
        ctx.get_shader_iv(bad, gl::INFO_LOG_LENGTH),
        Some(log.len() as i32 + 1)
    );
    no_error(&mut ctx);

    // Unknown names are GL_INVALID_VALUE, programs given as shaders GL_INVALID_OPERATION.
    assert_eq!(ctx.get_shader_iv(999, gl::SHADER_TYPE), None);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidValue));
    let p = ctx.create_program();
    ctx.compile_shader(p);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidOperation));
    assert_eq!(ctx.get_shader_iv(s, gl::LINK_STATUS), None);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidEnum));
    ctx.delete_shader(0);
    no_error(&mut ctx);
}

#[test]
fn attach_detach_and_deferred_shader_deletion() {
    let mut ctx = Context::new();
    let p = ctx.create_program();
    let v = shader(&mut ctx, gl::VERTEX_SHADER, VS);
    let f = shader(&mut ctx, gl::FRAGMENT_SHADER, FS);
    ctx.attach_shader(p, v);
    ctx.attach_shader(p, f);
    no_error(&mut ctx);
    ctx.attach_shader(p, v);
    assert_eq!(
        ctx.get_error(),
        Some(GlError::InvalidOperation),
        "attached twice"
    );
    ctx.attach_shader(v, p);
    assert_eq!(
        ctx.get_error(),
        Some(GlError::InvalidOperation),
        "arguments swapped"
    );
    ctx.attach_shader(p, 4242);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidValue));
    assert_eq!(ctx.get_program_iv(p, gl::ATTACHED_SHADERS), Some(2));
    assert_eq!(ctx.get_attached_shaders(p), vec![v, f]);

    // Deleting an attached shader only flags it.
    ctx.delete_shader(v);
    assert!(ctx.is_shader(v));
    assert_eq!(ctx.get_shader_iv(v, gl::DELETE_STATUS), Some(1));
    ctx.link_program(p);
    assert_eq!(
        ctx.get_program_iv(p, gl::LINK_STATUS),
        Some(1),
        "a flagged shader still links"
    );
    ctx.detach_shader(p, v);
    assert!(!ctx.is_shader(v), "freed at the last detach");
    ctx.detach_shader(p, v);
    assert_eq!(
        ctx.get_error(),
        Some(GlError::InvalidValue),
        "now an unknown name"
    );
    let loose = ctx.create_shader(gl::VERTEX_SHADER);
    ctx.detach_shader(p, loose);
    assert_eq!(
        ctx.get_error(),
        Some(GlError::InvalidOperation),
        "not attached"
    );
}

#[test]
fn deferred_program_deletion_while_in_use() {
    let mut ctx = Context::new();
    let p = program(&mut ctx, Some(VS), Some(FS));
    let shaders = ctx.get_attached_shaders(p);
    for &s in &shaders {
        ctx.delete_shader(s);
    }
    ctx.use_program(p);
    ctx.delete_program(p);
    assert!(ctx.is_program(p), "in use: only flagged");
    assert_eq!(ctx.get_program_iv(p, gl::DELETE_STATUS), Some(1));
    assert_eq!(ctx.get_integerv(gl::CURRENT_PROGRAM), vec![p as i32]);
    ctx.prepare_draw().expect("a flagged program still renders");
    ctx.use_program(0);
    assert!(!ctx.is_program(p), "freed when no longer current");
    for s in shaders {
        assert!(!ctx.is_shader(s), "its flagged shaders go with it");
    }
    no_error(&mut ctx);
    // An unused program goes at once.
    let q = program(&mut ctx, Some(VS), Some(FS));
    ctx.delete_program(q);
    assert!(!ctx.is_program(q));
    ctx.delete_program(q);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidValue));
}

#[test]
fn link_failures_and_relinking() {
    let mut ctx = Context::new();
    let p = ctx.create_program();
    let bad = shader(
        &mut ctx,
        gl::FRAGMENT_SHADER,
        "void main() { gl_FragColor = nope; }",
    );
    ctx.attach_shader(p, bad);
    ctx.link_program(p);
    assert_eq!(ctx.get_program_iv(p, gl::LINK_STATUS), Some(0));
    assert!(ctx.get_program_info_log(p).contains("uncompiled"));
    ctx.use_program(p);
    assert_eq!(
        ctx.get_error(),
        Some(GlError::InvalidOperation),
        "cannot use an unlinked program"
    );
    assert_eq!(ctx.get_uniform_location(p, "x"), -1);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidOperation));

    // A linked program in use: uniforms set, then relinked.
    let q = program(&mut ctx, Some(VS), Some(FS));
    ctx.use_program(q);
    let loc = ctx.get_uniform_location(q, "color");
    ctx.uniform_4f(loc, 0.25, 0.5, 0.75, 1.0);
    assert_eq!(ctx.get_uniform_fv(q, loc), vec![0.25, 0.5, 0.75, 1.0]);
    ctx.link_program(q);
    assert_eq!(
        ctx.get_integerv(gl::CURRENT_PROGRAM),
        vec![q as i32],
        "stays current"
    );
    let loc = ctx.get_uniform_location(q, "color");
    assert_eq!(
        ctx.get_uniform_fv(q, loc),
        vec![0.0; 4],
        "relinking resets uniforms"
    );
    ctx.uniform_4f(loc, 1.0, 0.0, 0.0, 1.0);
    no_error(&mut ctx);

    // A failed relink of the current program keeps its executable for rendering.
    let broken = shader(
        &mut ctx,
        gl::FRAGMENT_SHADER,
        "void main() { gl_FragColor = nope; }",
    );
    ctx.attach_shader(q, broken);
    ctx.link_program(q);
    assert_eq!(ctx.get_program_iv(q, gl::LINK_STATUS), Some(0));
    ctx.prepare_draw().expect("the old executable renders");
    let exe = ctx.current_executable().expect("executable");
    let e = exe
        .program
        .uniforms
        .iter()
        .find(|e| e.name == "color")
        .expect("color");
    assert_eq!(
        &exe.uniform_block()[e.offset as usize..e.offset as usize + 4],
        &[1.0, 0.0, 0.0, 1.0]
    );
    ctx.uniform_4f(loc, 0.0, 1.0, 0.0, 1.0);
    assert_eq!(
        ctx.get_error(),
        Some(GlError::InvalidOperation),
        "but uniforms need a linked program"
    );
}

#[test]
fn active_uniforms_and_attributes() {
    let mut ctx = Context::new();
    let vs = "attribute vec3 height; attribute vec2 uv; uniform mat4 m; \
              void main() { gl_Position = m * gl_Vertex + vec4(height, uv.x); }";
    let fs =
        "uniform float t[3]; uniform vec4 c; void main() { gl_FragColor = c * (t[0] + t[2]); }";
    let p = program(&mut ctx, Some(vs), Some(fs));
    let n = ctx.get_program_iv(p, gl::ACTIVE_UNIFORMS).expect("count");
    let mut names = Vec::new();
    for i in 0..n as u32 {
        let u = ctx.get_active_uniform(p, i).expect("uniform");
        if u.name == "t[0]" {
            assert_eq!((u.size, u.ty), (3, gl::FLOAT));
        }
        if u.name == "m" {
            assert_eq!((u.size, u.ty), (1, 0x8B5C), "GL_FLOAT_MAT4");
        }
        names.push(u.name);
    }
    for want in ["m", "t[0]", "c"] {
        assert!(names.iter().any(|n| n == want), "{want} in {names:?}");
    }
    let longest = names.iter().map(|s| s.len()).max().unwrap_or(0) as i32;
    assert_eq!(
        ctx.get_program_iv(p, gl::ACTIVE_UNIFORM_MAX_LENGTH),
        Some(longest + 1)
    );
    assert_eq!(ctx.get_active_uniform(p, n as u32), None);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidValue));

    let na = ctx.get_program_iv(p, gl::ACTIVE_ATTRIBUTES).expect("count");
    let attribs: Vec<String> = (0..na as u32)
        .map(|i| ctx.get_active_attrib(p, i).expect("attrib").name)
        .collect();
    for want in ["height", "uv", "gl_Vertex"] {
        assert!(attribs.iter().any(|a| a == want), "{want} in {attribs:?}");
    }
    assert_eq!(ctx.get_attrib_location(p, "gl_Vertex"), -1);
    assert_eq!(ctx.get_attrib_location(p, "nothing"), -1);
    let h = ctx.get_attrib_location(p, "height");
    let u = ctx.get_attrib_location(p, "uv");
    assert!(h >= 0 && u >= 0 && h != u);
    no_error(&mut ctx);
}

#[test]
fn bind_attrib_location_applies_at_the_next_link() {
    let mut ctx = Context::new();
    let vs = "attribute vec4 a; attribute vec4 b; void main() { gl_Position = a + b; }";
    let p = program(
        &mut ctx,
        Some(vs),
        Some("void main() { gl_FragColor = vec4(1.0); }"),
    );
    ctx.bind_attrib_location(p, 7, "b");
    ctx.bind_attrib_location(p, 3, "a");
    assert_ne!(ctx.get_attrib_location(p, "b"), 7, "not before relinking");
    ctx.link_program(p);
    assert_eq!(ctx.get_attrib_location(p, "b"), 7);
    assert_eq!(ctx.get_attrib_location(p, "a"), 3);
    ctx.bind_attrib_location(p, 16, "a");
    assert_eq!(ctx.get_error(), Some(GlError::InvalidValue));
    ctx.bind_attrib_location(p, 1, "gl_Vertex");
    assert_eq!(ctx.get_error(), Some(GlError::InvalidOperation));
}

#[test]
fn samplers_of_different_types_on_one_unit_fail_validation_and_draws() {
    let mut ctx = Context::new();
    let fs = "uniform sampler2D a; uniform samplerCube b; \
              void main() { gl_FragColor = texture2D(a, vec2(0.5)) + textureCube(b, vec3(1.0)); }";
    let p = program(&mut ctx, Some(VS), Some(fs));
    ctx.validate_program(p);
    assert_eq!(
        ctx.get_program_iv(p, gl::VALIDATE_STATUS),
        Some(0),
        "both on unit 0"
    );
    ctx.use_program(p);
    assert_eq!(ctx.prepare_draw(), Err(GlError::InvalidOperation));
    assert_eq!(ctx.get_error(), Some(GlError::InvalidOperation));
    let b = ctx.get_uniform_location(p, "b");
    ctx.uniform_1i(b, 3);
    ctx.validate_program(p);
    assert_eq!(ctx.get_program_iv(p, gl::VALIDATE_STATUS), Some(1));
    assert_eq!(ctx.prepare_draw(), Ok(()));
}

#[test]
fn object_calls_inside_begin_end_are_invalid_operations() {
    let mut ctx = Context::new();
    ctx.begin(gl::TRIANGLES);
    assert_eq!(ctx.create_program(), 0);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidOperation));
    ctx.use_program(0);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidOperation));
    ctx.end();
    no_error(&mut ctx);
}
