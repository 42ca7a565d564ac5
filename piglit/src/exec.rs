//! Executing a parsed `.shader_test` on an engine [`Context`], as shader_runner executes it
//! on a GL context (`init_test` then `piglit_display`).
//!
//! Order and failure semantics follow shader_runner:
//! - every shader section is compiled when it ends (a `#version` line from `[require]` is a
//!   separate first source string unless the text has its own); the first compile error
//!   fails the test;
//! - all shaders are linked into one program, with `piglit_vertex` bound to attribute 0 and
//!   `piglit_texcoord` to 1; a link error is not yet a failure (`link error` may expect it);
//! - `[vertex data]` becomes one buffer object whose columns are the program's attributes;
//! - commands run in order; a failed probe marks the test failed and the script goes on,
//!   while errors shader_runner reports with `piglit_report_result` (an unknown uniform,
//!   drawing outside the vertex data, a `uniform uint` on GL 2.1) end the test at once;
//! - at the end, a program that failed to link fails the test unless `link error` said so.
//!
//! GL errors the engine records are not failures (shader_runner does not check them either);
//! they are listed in the log, which helps when a draw does nothing.

use std::collections::HashMap;
use std::fmt::Write as _;
use std::time::Instant;

use tessera_engine::gl::{self, GLenum, GLint, GLuint};
use tessera_engine::{Context, ContextOptions, DepthFormat, Pixels, Pointer, Threads};

use super::probe::{self, Frame, DEFAULT_TOLERANCE};
use super::results::{FailedFrame, Outcome, Phases, Status};
use super::schedule::Cancel;
use super::shader_test::{
    BaseType, Command, DrawRect, LightValues, Located, Probe, ProbeRegion, RectSpace, Shader,
    ShaderTest, Stage, TexParam, TextureSpec, UniformSet, UniformTarget, UniformValue, VertexData,
};
use super::textures;
use super::{Capabilities, Env};

/// At most this many failed-probe frames are kept per test (each is width * height * 4
/// bytes).
const MAX_FRAMES: usize = 8;

/// shader_runner's attribute locations for `draw rect` (`PIGLIT_ATTRIB_POS`, `_TEX`).
const ATTRIB_POS: GLuint = 0;
const ATTRIB_TEX: GLuint = 1;

/// shader_runner's pass-through vertex shader, for `[vertex shader passthrough]`.
pub const PASSTHROUGH_VERTEX_SHADER: &str =
    "#if __VERSION__ >= 130\nin vec4 piglit_vertex;\n#else\n\
attribute vec4 piglit_vertex;\n#endif\nvoid main() { gl_Position = piglit_vertex; }\n";

/// The `glBindAttribLocation` calls shader_runner makes before linking.
pub const ATTRIB_BINDINGS: [(&str, GLuint); 2] = [
    ("piglit_vertex", ATTRIB_POS),
    ("piglit_texcoord", ATTRIB_TEX),
];

/// The source strings shader_runner passes to `glShaderSource` for `shader`: a `#version`
/// line from `[require]` as a separate first string unless the text has its own, and the
/// passthrough vertex shader for `[vertex shader passthrough]`. `Err` when `[require]` names
/// no GLSL version.
pub fn shader_strings(test: &ShaderTest, shader: &Shader) -> Result<Vec<String>, String> {
    let Some(v) = test.require.glsl_version() else {
        return Err("GLSL version requirement missing".into());
    };
    let source = shader
        .source
        .as_deref()
        .unwrap_or(PASSTHROUGH_VERTEX_SHADER);
    Ok(if source.contains("#version ") {
        vec![source.to_string()]
    } else {
        vec![
            format!("#version {}{}\n", v.num, if v.es { " es" } else { "" }),
            source.to_string(),
        ]
    })
}

/// Ends the test at once with this status and message (`piglit_report_result`).
struct Stop(Status, String);

type Step = Result<(), Stop>;

fn fail(msg: impl Into<String>) -> Stop {
    Stop(Status::Fail, msg.into())
}

struct Exec<'a> {
    test: &'a ShaderTest,
    caps: &'a Capabilities,
    ctx: Context,
    width: u32,
    height: u32,
    tolerance: [f32; 4],
    clear_bits: u32,
    program: GLuint,
    link_ok: bool,
    prog_in_use: bool,
    link_log: String,
    link_error_expected: bool,
    /// Programs drawn with so far (their first draw compiles them).
    drawn_programs: Vec<GLuint>,
    phases: Phases,
    vbo_rows: Option<usize>,
    textures: HashMap<u32, GLuint>,
    /// The framebuffer as last read; cleared by anything that draws.
    frame: Option<Frame>,
    status: Status,
    reason: String,
    log: String,
    frames: Vec<FailedFrame>,
}

/// Runs the test. Never panics on any input (a panic inside the engine is caught by the
/// scheduler and reported as a crash).
pub fn run(test: &ShaderTest, env: &Env, cancel: &Cancel) -> Outcome {
    if let Some(o) = crate::stage_skip(test, &env.caps) {
        return o;
    }
    let [width, height] = test.require.window;
    // Draws run on the calling worker's pool (no pool per test) and compile with the run's
    // one JIT, so a program another test already compiled comes from its cache.
    let opts = ContextOptions {
        depth: test.require.depth_buffer.then_some(DepthFormat::D24),
        stencil: test.require.depth_buffer,
        threads: Threads::Caller,
        jit: env.jit.clone(),
        precision: env.precision,
        knobs: env.knobs,
        // The run's workers are the parallelism, and many tests link programs they never
        // draw with: compiling at link would only add threads and work.
        compile_ahead: false,
        ..ContextOptions::new(width, height)
    };
    let ctx = match Context::with_options(opts) {
        Ok(c) => c,
        Err(e) => return Outcome::new(Status::Fail, format!("cannot create the context: {e}")),
    };
    let mut e = Exec {
        test,
        caps: &env.caps,
        ctx,
        width,
        height,
        tolerance: DEFAULT_TOLERANCE,
        clear_bits: 0,
        program: 0,
        link_ok: false,
        prog_in_use: false,
        link_log: String::new(),
        link_error_expected: false,
        drawn_programs: Vec::new(),
        phases: Phases::default(),
        vbo_rows: None,
        textures: HashMap::new(),
        frame: None,
        status: Status::Pass,
        reason: String::new(),
        log: String::new(),
        frames: Vec::new(),
    };
    for n in &test.notes {
        let _ = writeln!(e.log, "note: line {}: {}", n.line, n.item);
    }
    let stopped = e.execute(cancel).err();
    let mut out = Outcome::new(e.status, e.reason);
    if let Some(Stop(status, msg)) = stopped {
        // piglit_report_result replaces whatever the script had found so far.
        out.status = status;
        out.reason = msg.lines().next().unwrap_or("").to_string();
        if msg.lines().count() > 1 {
            let _ = writeln!(e.log, "{msg}");
        }
    }
    out.log = e.log;
    out.phases = e.phases;
    out.frames = e.frames;
    out
}

impl Exec<'_> {
    fn execute(&mut self, cancel: &Cancel) -> Step {
        self.ctx
            .viewport(0, 0, self.width as GLint, self.height as GLint);
        let t0 = Instant::now();
        let compiled = self.compile_and_link();
        self.phases.compile_link = t0.elapsed();
        compiled?;
        if let (true, Some(vd)) = (self.link_ok, &self.test.vertex_data) {
            self.program_must_be_in_use().map_err(fail)?;
            self.setup_vertex_data(vd)?;
        }
        for cmd in &self.test.commands {
            if cancel.is_set() {
                return Err(Stop(Status::Timeout, "timeout".into()));
            }
            let result = self.command(cmd);
            self.note_gl_errors(cmd.line);
            if let Err(Stop(status, msg)) = result {
                return Err(Stop(status, format!("line {}: {msg}", cmd.line)));
            }
        }
        if !self.link_ok && !self.link_error_expected {
            if let Err(m) = self.program_must_be_in_use() {
                self.failed(Status::Fail, 0, m);
            }
        }
        Ok(())
    }

    /// Records a non-fatal failure (shader_runner's `result = PIGLIT_FAIL` for a line).
    fn failed(&mut self, status: Status, line: usize, msg: String) {
        let at = if line > 0 {
            format!("line {line}: ")
        } else {
            String::new()
        };
        let _ = writeln!(self.log, "{at}{msg}");
        if self.reason.is_empty() || status > self.status {
            self.reason = format!("{at}{}", msg.replace("\n  ", "; ").replace('\n', "; "));
        }
        self.status = self.status.max(status);
    }

    fn note_gl_errors(&mut self, line: usize) {
        if let Some(e) = self.ctx.get_error() {
            let _ = writeln!(self.log, "note: line {line}: GL error {}", e.name());
        }
    }

    fn program_must_be_in_use(&self) -> Result<(), String> {
        if !self.link_ok {
            Err(format!("Failed to link:\n{}", self.link_log.trim_end()))
        } else if !self.prog_in_use {
            Err("Failed to use program".into())
        } else {
            Ok(())
        }
    }

    /// shader_runner's `compile_and_bind_program` for each ARB program section: generate,
    /// bind, load (a load error fails the test with its position and message, as
    /// `piglit_compile_program` does), enable the target.
    fn load_arb_programs(&mut self) -> Step {
        for p in &self.test.programs {
            let name = self.ctx.gen_programs_arb(1).first().copied().unwrap_or(0);
            self.ctx.bind_program_arb(p.target, name);
            self.ctx.program_string_arb(
                p.target,
                gl::PROGRAM_FORMAT_ASCII_ARB,
                p.source.as_bytes(),
            );
            let pos = self
                .ctx
                .get_integerv(gl::PROGRAM_ERROR_POSITION_ARB)
                .first()
                .copied()
                .unwrap_or(-1);
            if self.ctx.get_error().is_some() || pos != -1 {
                let (_, section) = p.requirement();
                return Err(fail(format!(
                    "Failed to compile the [{section}] at line {}: error at position {pos}: {}",
                    p.line,
                    self.ctx.program_error_string_arb()
                )));
            }
            self.ctx.enable(p.target);
            self.link_ok = true;
            self.prog_in_use = true;
        }
        Ok(())
    }

    fn compile_and_link(&mut self) -> Step {
        self.load_arb_programs()?;
        let shaders = &self.test.shaders;
        if shaders.is_empty() {
            return Ok(());
        }
        let mut objects = Vec::new();
        for s in shaders {
            let strings = shader_strings(self.test, s).map_err(fail)?;
            let (ty, short) = match s.stage {
                Stage::Vertex => (gl::VERTEX_SHADER, "VS"),
                Stage::Fragment => (gl::FRAGMENT_SHADER, "FS"),
            };
            let shader = self.ctx.create_shader(ty);
            let strs: Vec<&str> = strings.iter().map(String::as_str).collect();
            self.ctx.shader_source(shader, &strs);
            self.ctx.compile_shader(shader);
            if self.ctx.get_shader_iv(shader, gl::COMPILE_STATUS) != Some(1) {
                let info = self.ctx.get_shader_info_log(shader);
                return Err(fail(format!(
                    "Failed to compile {short} (section at line {}): {}",
                    s.line,
                    info.trim_end()
                )));
            }
            objects.push(shader);
        }
        let prog = self.ctx.create_program();
        for &s in &objects {
            self.ctx.attach_shader(prog, s);
        }
        for (name, location) in ATTRIB_BINDINGS {
            self.ctx.bind_attrib_location(prog, location, name);
        }
        self.ctx.link_program(prog);
        self.program = prog;
        if self.ctx.get_program_iv(prog, gl::LINK_STATUS) == Some(1) {
            self.link_ok = true;
            self.ctx.use_program(prog);
            self.prog_in_use = self.ctx.get_error().is_none();
        } else {
            self.link_log = self.ctx.get_program_info_log(prog);
        }
        if !self.prog_in_use {
            self.link_log.push_str(&self.ctx.get_program_info_log(prog));
        }
        for s in objects {
            self.ctx.delete_shader(s);
        }
        Ok(())
    }

    /// `setup_vbo_from_text`: one buffer object, the columns as attribute arrays.
    fn setup_vertex_data(&mut self, vd: &Located<VertexData>) -> Step {
        let data = &vd.item;
        let buf = self.ctx.gen_buffers(1).first().copied().unwrap_or(0);
        self.ctx.bind_buffer(gl::ARRAY_BUFFER, buf);
        self.ctx.buffer_data(
            gl::ARRAY_BUFFER,
            data.bytes.len() as isize,
            Some(&data.bytes),
            gl::STATIC_DRAW,
        );
        let mut offset = 0usize;
        for col in &data.columns {
            let location = if col.name.starts_with(|c: char| c.is_ascii_digit()) {
                col.name.parse::<GLint>().unwrap_or(-1)
            } else {
                self.ctx.get_attrib_location(self.program, &col.name)
            };
            if location < 0 {
                return Err(fail(format!(
                    "line {}: Unexpected vbo column name.  Got: {}",
                    vd.line, col.name
                )));
            }
            if col.base != BaseType::Float {
                // Integer and double attributes need glVertexAttribIPointer (GL 3.0) or
                // glVertexAttribLPointer (GL 4.1); piglit fails such tests on older GL.
                return Err(fail(format!(
                    "line {}: Test uses glVertexAttribIPointer(), which is unsupported.",
                    vd.line
                )));
            }
            let index =
                location as GLuint + col.matrix_column + col.array_index * col.matrix_columns;
            self.ctx.vertex_attrib_pointer(
                index,
                col.components as GLint,
                col.data_type.to_gl(),
                false,
                data.stride as i32,
                Pointer::Offset(offset),
            );
            self.ctx.enable_vertex_attrib_array(index);
            offset += col.components as usize * col.data_type.size();
        }
        self.vbo_rows = Some(data.rows);
        Ok(())
    }

    fn command(&mut self, cmd: &Located<Command>) -> Step {
        let line = cmd.line;
        match &cmd.item {
            Command::ClearColor(c) => {
                self.ctx.clear_color(c[0], c[1], c[2], c[3]);
                self.clear_bits |= gl::COLOR_BUFFER_BIT;
            }
            Command::Parameter {
                target,
                env,
                index,
                value,
            } => {
                if *env {
                    self.ctx
                        .program_env_parameter_4f_arb(*target, *index, *value);
                } else {
                    self.ctx
                        .program_local_parameter_4f_arb(*target, *index, *value);
                }
            }
            Command::ClearDepth(d) => {
                self.ctx.clear_depth(f64::from(*d));
                self.clear_bits |= gl::DEPTH_BUFFER_BIT;
            }
            Command::Clear => {
                self.ctx.clear(self.clear_bits);
                self.frame = None;
            }
            Command::TestAbort => std::process::abort(),
            Command::DrawRect(r) => {
                if let Err(m) = self.program_must_be_in_use() {
                    self.failed(Status::Fail, line, m);
                }
                self.draw_rect(r)?;
            }
            Command::DrawArrays { mode, first, count } => {
                if let Err(m) = self.program_must_be_in_use() {
                    self.failed(Status::Fail, line, m);
                }
                if *first < 0 {
                    return Err(fail("draw arrays 'first' must be >= 0"));
                }
                if *count <= 0 {
                    return Err(fail("draw arrays 'count' must be > 0"));
                }
                if let Some(rows) = self.vbo_rows {
                    if *first as usize >= rows {
                        return Err(fail(format!("draw arrays 'first' must be < {rows}")));
                    }
                    if *count as usize > rows - *first as usize {
                        return Err(fail(format!("draw arrays cannot draw beyond {rows}")));
                    }
                }
                self.draw_arrays(*mode, *first, *count)?;
            }
            Command::Ortho(None) => {
                self.projection(|ctx, w, h| ctx.ortho(0.0, w, 0.0, h, -1.0, 1.0));
            }
            Command::Ortho(Some(o)) => {
                let [l, r, b, t] = o.map(f64::from);
                self.projection(|ctx, _, _| ctx.ortho(l, r, b, t, -1.0, 1.0));
            }
            Command::Frustum(f) => {
                let [l, r, b, t, n, fa] = f.map(f64::from);
                self.projection(|ctx, _, _| ctx.frustum(l, r, b, t, n, fa));
            }
            Command::Uniform(u) => {
                if let Err(m) = self.program_must_be_in_use() {
                    self.failed(Status::Fail, line, m);
                }
                self.uniform(u)?;
            }
            Command::Probe(p) => self.probe(line, p),
            Command::ProbeDepth { x, y, expected } => self.probe_depth(line, *x, *y, *expected),
            Command::Tolerance(t) => self.tolerance = *t,
            Command::Texture { unit, spec } => self.texture(*unit, spec),
            Command::TexParameter { target, param } => match *param {
                TexParam::Int(pname, v) => self.ctx.tex_parameter_i(*target, pname, v),
                TexParam::Float(pname, v) => self.ctx.tex_parameter_f(*target, pname, v),
                TexParam::Color(c) => {
                    self.ctx
                        .tex_parameter_fv(*target, gl::TEXTURE_BORDER_COLOR, &c)
                }
            },
            Command::Enable(cap) => self.ctx.enable(*cap),
            Command::Disable(cap) => self.ctx.disable(*cap),
            Command::ClipPlane { plane, equation } => {
                let max = self.caps.limit("GL_MAX_CLIP_PLANES").unwrap_or(0);
                if *plane < 0 || i64::from(*plane) >= max {
                    return Err(fail(format!("clip plane id {plane} out of range")));
                }
                self.ctx
                    .clip_plane(gl::CLIP_PLANE0 + *plane as GLenum, equation);
            }
            Command::ShadeModel(m) => self.ctx.shade_model(*m),
            Command::PolygonMode { face, mode } => self.ctx.polygon_mode(*face, *mode),
            Command::LineWidth(w) => self.ctx.line_width(*w),
            Command::PointSize(size) => self.ctx.point_size(*size),
            Command::Light {
                light,
                pname,
                values,
            } => {
                let l = gl::LIGHT0.wrapping_add(*light as GLenum);
                match values {
                    LightValues::Float(v) if v.len() == 1 => self.ctx.light_f(l, *pname, v[0]),
                    LightValues::Float(v) => {
                        // glLightfv reads as many values as the parameter has; piglit passes
                        // a 16-float array, so missing ones are whatever it held: here 0.
                        let mut a = [0.0f32; 16];
                        a[..v.len()].copy_from_slice(v);
                        self.ctx.light_fv(l, *pname, &a);
                    }
                    LightValues::Int(v) if v.len() == 1 => self.ctx.light_i(l, *pname, v[0]),
                    LightValues::Int(v) => {
                        let mut a = [0i32; 16];
                        a[..v.len()].copy_from_slice(v);
                        self.ctx.light_iv(l, *pname, &a);
                    }
                }
            }
            Command::Color(c) => self.ctx.color_4f(c[0], c[1], c[2], c[3]),
            Command::TexCoord { unit, coords } => {
                let [s, t, r, q] = *coords;
                self.ctx
                    .multi_tex_coord_4f(gl::TEXTURE0 + *unit, s, t, r, q);
            }
            Command::Hint { target, mode } => self.ctx.hint(*target, *mode),
            Command::DepthFunc(f) => self.ctx.depth_func(*f),
            Command::LinkSuccess => {
                if let Err(m) = self.program_must_be_in_use() {
                    self.failed(Status::Fail, line, m);
                }
            }
            Command::LinkError => {
                self.link_error_expected = true;
                if self.link_ok {
                    return Err(fail("shader link error expected, but it was successful!"));
                }
                let _ = writeln!(
                    self.log,
                    "Failed to link (as expected):\n{}",
                    self.link_log.trim_end()
                );
            }
        }
        Ok(())
    }

    /// `piglit_gen_ortho_projection` / `piglit_frustum_projection`: the projection from
    /// `set`, an identity modelview.
    fn projection(&mut self, set: impl FnOnce(&mut Context, f64, f64)) {
        let (w, h) = (f64::from(self.width), f64::from(self.height));
        self.ctx.matrix_mode(gl::PROJECTION);
        self.ctx.load_identity();
        set(&mut self.ctx, w, h);
        self.ctx.matrix_mode(gl::MODELVIEW);
        self.ctx.load_identity();
    }

    /// `piglit_draw_rect_from_arrays`: a 4-vertex triangle strip, through the program's
    /// `piglit_vertex` / `piglit_texcoord` attributes if it has them, else through the
    /// fixed-function vertex and texture-coordinate arrays.
    fn draw_rect(&mut self, r: &DrawRect) -> Step {
        let [mut x, mut y, mut w, mut h] = r.rect;
        if r.space == RectSpace::Window {
            // `-1.0 + 2.0 * (c[0] / piglit_width)`, in float as the C code computes it.
            let (pw, ph) = (self.width as f32, self.height as f32);
            x = -1.0 + 2.0 * (x / pw);
            y = -1.0 + 2.0 * (y / ph);
            w = 2.0 * (w / pw);
            h = 2.0 * (h / ph);
        }
        let verts: [f32; 16] = [
            x,
            y,
            0.0,
            1.0,
            x + w,
            y,
            0.0,
            1.0,
            x,
            y + h,
            0.0,
            1.0,
            x + w,
            y + h,
            0.0,
            1.0,
        ];
        let tex = r
            .tex
            .map(|[tx, ty, tw, th]| [tx, ty, tx + tw, ty, tx, ty + th, tx + tw, ty + th]);
        let current = self
            .ctx
            .get_integerv(gl::CURRENT_PROGRAM)
            .first()
            .copied()
            .unwrap_or(0) as GLuint;
        let fixed = current == 0 || self.ctx.get_attrib_location(current, "piglit_vertex") == -1;
        let old_buf = self
            .ctx
            .get_integerv(gl::ARRAY_BUFFER_BINDING)
            .first()
            .copied()
            .unwrap_or(0) as GLuint;
        let drawn = if fixed {
            // Client arrays need no buffer bound (piglit would read them as offsets into a
            // bound [vertex data] buffer, which no test relies on).
            self.ctx.bind_buffer(gl::ARRAY_BUFFER, 0);
            self.ctx
                .vertex_pointer(4, gl::FLOAT, 0, Pointer::floats(&verts));
            self.ctx.enable_client_state(gl::VERTEX_ARRAY);
            if let Some(t) = &tex {
                self.ctx
                    .tex_coord_pointer(2, gl::FLOAT, 0, Pointer::floats(t));
                self.ctx.enable_client_state(gl::TEXTURE_COORD_ARRAY);
            }
            let drawn = self.draw_arrays(gl::TRIANGLE_STRIP, 0, 4);
            self.ctx.disable_client_state(gl::VERTEX_ARRAY);
            if tex.is_some() {
                self.ctx.disable_client_state(gl::TEXTURE_COORD_ARRAY);
            }
            drawn
        } else {
            let buf = self.ctx.gen_buffers(1).first().copied().unwrap_or(0);
            self.ctx.bind_buffer(gl::ARRAY_BUFFER, buf);
            let mut bytes: Vec<u8> = verts.iter().flat_map(|f| f.to_ne_bytes()).collect();
            if let Some(t) = &tex {
                bytes.extend(t.iter().flat_map(|f| f.to_ne_bytes()));
            }
            bytes.resize(16 * 4 + 8 * 4, 0);
            self.ctx.buffer_data(
                gl::ARRAY_BUFFER,
                bytes.len() as isize,
                Some(&bytes),
                gl::STATIC_DRAW,
            );
            self.ctx
                .vertex_attrib_pointer(ATTRIB_POS, 4, gl::FLOAT, false, 0, Pointer::Offset(0));
            self.ctx.enable_vertex_attrib_array(ATTRIB_POS);
            if tex.is_some() {
                self.ctx.vertex_attrib_pointer(
                    ATTRIB_TEX,
                    2,
                    gl::FLOAT,
                    false,
                    0,
                    Pointer::Offset(16 * 4),
                );
                self.ctx.enable_vertex_attrib_array(ATTRIB_TEX);
            }
            let drawn = self.draw_arrays(gl::TRIANGLE_STRIP, 0, 4);
            self.ctx.disable_vertex_attrib_array(ATTRIB_POS);
            if tex.is_some() {
                self.ctx.disable_vertex_attrib_array(ATTRIB_TEX);
            }
            self.ctx.delete_buffers(&[buf]);
            drawn
        };
        self.ctx.bind_buffer(gl::ARRAY_BUFFER, old_buf);
        drawn
    }

    /// `glDrawArrays`. A draw the engine stops (a shader exceeding the loop budget) fails the
    /// test; GL errors are only noted, as in GL.
    fn draw_arrays(&mut self, mode: GLenum, first: GLint, count: GLint) -> Step {
        self.frame = None;
        let program = self
            .ctx
            .get_integerv(gl::CURRENT_PROGRAM)
            .first()
            .copied()
            .unwrap_or(0) as GLuint;
        let t0 = Instant::now();
        let r = self.ctx.draw_arrays_checked(mode, first, count);
        if self.drawn_programs.contains(&program) {
            self.phases.draws += t0.elapsed();
        } else {
            self.phases.first_draws += t0.elapsed();
            self.drawn_programs.push(program);
        }
        r.map_err(fail)
    }

    fn uniform(&mut self, u: &UniformSet) -> Step {
        let loc = match &u.target {
            UniformTarget::Location(l) => *l,
            UniformTarget::Name(name) => {
                let current = self
                    .ctx
                    .get_integerv(gl::CURRENT_PROGRAM)
                    .first()
                    .copied()
                    .unwrap_or(0) as GLuint;
                let l = self.ctx.get_uniform_location(current, name);
                if l < 0 {
                    return Err(fail(format!("cannot get location of uniform \"{name}\"")));
                }
                l
            }
        };
        let ctx = &mut self.ctx;
        match &u.value {
            UniformValue::NeedsExtension(what) => {
                return Err(Stop(
                    Status::Skip,
                    format!("`uniform {}' needs {what}", u.type_name),
                ))
            }
            UniformValue::Float(v) => match v.len() {
                1 => ctx.uniform_1fv(loc, 1, v),
                2 => ctx.uniform_2fv(loc, 1, v),
                3 => ctx.uniform_3fv(loc, 1, v),
                _ => ctx.uniform_4fv(loc, 1, v),
            },
            UniformValue::Int(v) => match v.len() {
                1 => ctx.uniform_1iv(loc, 1, v),
                2 => ctx.uniform_2iv(loc, 1, v),
                3 => ctx.uniform_3iv(loc, 1, v),
                _ => ctx.uniform_4iv(loc, 1, v),
            },
            UniformValue::Matrix { cols, rows, values } => match (cols, rows) {
                (2, 2) => ctx.uniform_matrix_2fv(loc, 1, false, values),
                (2, 3) => ctx.uniform_matrix_2x3fv(loc, 1, false, values),
                (2, _) => ctx.uniform_matrix_2x4fv(loc, 1, false, values),
                (3, 2) => ctx.uniform_matrix_3x2fv(loc, 1, false, values),
                (3, 3) => ctx.uniform_matrix_3fv(loc, 1, false, values),
                (3, _) => ctx.uniform_matrix_3x4fv(loc, 1, false, values),
                (_, 2) => ctx.uniform_matrix_4x2fv(loc, 1, false, values),
                (_, 3) => ctx.uniform_matrix_4x3fv(loc, 1, false, values),
                _ => ctx.uniform_matrix_4fv(loc, 1, false, values),
            },
        }
        Ok(())
    }

    /// The framebuffer pixels of window rectangle `r`: from the frame read last if it holds
    /// them (nothing drew since), else read now.
    fn read_frame(&mut self, r: [i32; 4]) -> &Frame {
        let (w, h) = (self.width, self.height);
        let r = probe::clip(r, w, h);
        let frame = match self.frame.take() {
            Some(f) if f.covers(r) => f,
            _ => Frame {
                x0: r[0],
                y0: r[1],
                width: r[2],
                height: r[3],
                rgba: self.ctx.read_pixels_rgba8(r[0], r[1], r[2], r[3]),
                fb_size: (w, h),
            },
        };
        self.frame.insert(frame)
    }

    fn probe(&mut self, line: usize, p: &Probe) {
        let t0 = Instant::now();
        self.probe_inner(line, p);
        self.phases.probes += t0.elapsed();
    }

    fn probe_inner(&mut self, line: usize, p: &Probe) {
        let (w, h) = (self.width, self.height);
        let tol = self.tolerance;
        let expected = &p.expected[..p.components];
        let rect = match p.region {
            ProbeRegion::Pixel { x, y } => [x, y, 1, 1],
            ProbeRegion::RelativePixel { x, y } => {
                [probe::relative(x, w), probe::relative(y, h), 1, 1]
            }
            ProbeRegion::Rect { rect } => rect,
            ProbeRegion::RelativeRect { rect } => probe::relative_rect(rect, w, h),
            ProbeRegion::All => [0, 0, w as i32, h as i32],
        };
        let frame = self.read_frame(rect);
        let result: Result<(), probe::Mismatch> = match p.region {
            ProbeRegion::Pixel { .. } | ProbeRegion::RelativePixel { .. } => {
                probe::pixel(frame, rect[0], rect[1], expected, &tol)
            }
            _ => probe::rect(frame, rect, expected, &tol),
        };
        if let Err(m) = result {
            if self.frames.len() < MAX_FRAMES && !m.bad.is_empty() {
                let rgba = self.read_frame([0, 0, w as i32, h as i32]).rgba.clone();
                self.frames.push(FailedFrame {
                    line,
                    width: w,
                    height: h,
                    rgba,
                    bad: m.bad,
                });
            }
            let status = if p.warn { Status::Warn } else { Status::Fail };
            self.failed(status, line, m.message);
        }
    }

    /// `piglit_probe_pixel_depth`: passes when `|observed - expected| < 0.01`.
    fn probe_depth(&mut self, line: usize, x: i32, y: i32, expected: f32) {
        if !self.test.require.depth_buffer {
            self.failed(
                Status::Fail,
                line,
                "probe depth without a depth buffer (`depthbuffer' in [require])".into(),
            );
            return;
        }
        if x < 0 || y < 0 || x as u32 >= self.width || y as u32 >= self.height {
            self.failed(
                Status::Fail,
                line,
                format!("Probe depth at ({x},{y}) is outside the framebuffer"),
            );
            return;
        }
        let observed = self.ctx.read_depth(x as u32, y as u32);
        // NaN fails the probe too.
        if (observed - expected).abs().partial_cmp(&0.01) != Some(std::cmp::Ordering::Less) {
            self.failed(
                Status::Fail,
                line,
                format!(
                    "Probe depth at ({x},{y})\n  Expected: {expected:.6}\n  Observed: {observed:.6}"
                ),
            );
        }
    }

    /// shader_runner's `texture` commands: `glActiveTexture(GL_TEXTURE0 + unit)`, a new
    /// texture from piglit's generator, replacing the unit's previous one.
    fn texture(&mut self, unit: u32, spec: &TextureSpec) {
        let ctx = &mut self.ctx;
        ctx.active_texture(gl::TEXTURE0 + unit);
        let tex = ctx.gen_textures(1).first().copied().unwrap_or(0);
        let nearest = |ctx: &mut Context, target: GLenum, min: GLenum| {
            ctx.tex_parameter_i(target, gl::TEXTURE_MIN_FILTER, min as GLint);
            ctx.tex_parameter_i(target, gl::TEXTURE_MAG_FILTER, gl::NEAREST as GLint);
        };
        let wrap = |ctx: &mut Context, target: GLenum, mode: GLenum| {
            ctx.tex_parameter_i(target, gl::TEXTURE_WRAP_S, mode as GLint);
            ctx.tex_parameter_i(target, gl::TEXTURE_WRAP_T, mode as GLint);
        };
        let mut enable_2d = false;
        match *spec {
            TextureSpec::Rgbw {
                width,
                height,
                internal_format,
            } => {
                ctx.bind_texture(gl::TEXTURE_2D, tex);
                wrap(ctx, gl::TEXTURE_2D, gl::CLAMP_TO_EDGE);
                nearest(ctx, gl::TEXTURE_2D, gl::NEAREST);
                let data = textures::rgbw(width as usize, height as usize);
                ctx.tex_image_2d(
                    gl::TEXTURE_2D,
                    0,
                    internal_format as GLint,
                    width,
                    height,
                    0,
                    gl::RGBA,
                    gl::FLOAT,
                    Pixels::F32(&data),
                );
                enable_2d = true;
            }
            TextureSpec::Rgbw1D => {
                ctx.bind_texture(gl::TEXTURE_1D, tex);
                wrap(ctx, gl::TEXTURE_1D, gl::CLAMP_TO_EDGE);
                nearest(ctx, gl::TEXTURE_1D, gl::NEAREST);
                let data = textures::rgbw_1d();
                ctx.tex_image_1d(
                    gl::TEXTURE_1D,
                    0,
                    gl::RGBA as GLint,
                    4,
                    0,
                    gl::RGBA,
                    gl::FLOAT,
                    Pixels::F32(&data),
                );
            }
            TextureSpec::Rgbw3D => {
                ctx.bind_texture(gl::TEXTURE_3D, tex);
                wrap(ctx, gl::TEXTURE_3D, gl::CLAMP_TO_EDGE);
                ctx.tex_parameter_i(
                    gl::TEXTURE_3D,
                    gl::TEXTURE_WRAP_R,
                    gl::CLAMP_TO_EDGE as GLint,
                );
                nearest(ctx, gl::TEXTURE_3D, gl::NEAREST);
                let data = textures::rgbw_3d();
                ctx.tex_image_3d(
                    gl::TEXTURE_3D,
                    0,
                    gl::RGBA as GLint,
                    2,
                    2,
                    2,
                    0,
                    gl::RGBA,
                    gl::FLOAT,
                    Pixels::F32(&data),
                );
            }
            TextureSpec::Miptree => {
                ctx.bind_texture(gl::TEXTURE_2D, tex);
                wrap(ctx, gl::TEXTURE_2D, gl::CLAMP_TO_EDGE);
                nearest(ctx, gl::TEXTURE_2D, gl::NEAREST_MIPMAP_NEAREST);
                for level in 0..4 {
                    let size = 8 >> level;
                    let data = textures::miptree_level(level);
                    ctx.tex_image_2d(
                        gl::TEXTURE_2D,
                        level as GLint,
                        gl::RGBA as GLint,
                        size,
                        size,
                        0,
                        gl::RGBA,
                        gl::FLOAT,
                        Pixels::F32(&data),
                    );
                }
                enable_2d = true;
            }
            TextureSpec::Checkerboard {
                level,
                width,
                height,
                black,
                white,
            } => {
                ctx.bind_texture(gl::TEXTURE_2D, tex);
                nearest(ctx, gl::TEXTURE_2D, gl::NEAREST);
                wrap(ctx, gl::TEXTURE_2D, gl::CLAMP_TO_BORDER);
                ctx.tex_parameter_fv(
                    gl::TEXTURE_2D,
                    gl::TEXTURE_BORDER_COLOR,
                    &[1.0, 0.0, 0.0, 1.0],
                );
                let data = textures::checkerboard(width as usize, height as usize, black, white);
                ctx.tex_image_2d(
                    gl::TEXTURE_2D,
                    level,
                    gl::RGBA as GLint,
                    width,
                    height,
                    0,
                    gl::RGBA,
                    gl::FLOAT,
                    Pixels::F32(&data),
                );
                enable_2d = true;
            }
            TextureSpec::Shadow {
                target,
                width,
                height,
            } => {
                ctx.bind_texture(target, tex);
                wrap(ctx, target, gl::CLAMP_TO_EDGE);
                nearest(ctx, target, gl::NEAREST);
                let data = textures::depth_gradient(width as usize, height as usize);
                if target == gl::TEXTURE_1D {
                    ctx.tex_image_1d(
                        target,
                        0,
                        gl::DEPTH_COMPONENT as GLint,
                        width,
                        0,
                        gl::DEPTH_COMPONENT,
                        gl::FLOAT,
                        Pixels::F32(&data),
                    );
                } else {
                    ctx.tex_image_2d(
                        target,
                        0,
                        gl::DEPTH_COMPONENT as GLint,
                        width,
                        height,
                        0,
                        gl::DEPTH_COMPONENT,
                        gl::FLOAT,
                        Pixels::F32(&data),
                    );
                }
                ctx.tex_parameter_i(
                    target,
                    gl::TEXTURE_COMPARE_MODE,
                    gl::COMPARE_R_TO_TEXTURE as GLint,
                );
                ctx.tex_parameter_i(target, gl::TEXTURE_COMPARE_FUNC, gl::GREATER as GLint);
                enable_2d = target == gl::TEXTURE_2D;
            }
        }
        if enable_2d {
            // shader_runner enables GL_TEXTURE_2D for fixed-function fragment processing.
            ctx.enable(gl::TEXTURE_2D);
        }
        if let Some(old) = self.textures.insert(unit, tex) {
            self.ctx.delete_textures(&[old]);
        }
    }
}
