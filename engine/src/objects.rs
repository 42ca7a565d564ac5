//! Shader and program objects (OpenGL 2.1 section 2.15): creation, sources, compilation,
//! attachment, linking, validation, use, queries, and GL's deferred deletion (a shader
//! attached to a program, or a program in use, is only flagged and goes away when released).
//!
//! Shaders and programs share one namespace, as in GL. A program without a vertex or a
//! fragment shader is linked with a generated fixed-function shader for the missing stage
//! ([`crate::fixed`]); because that shader depends on GL state, the program keeps one
//! executable per fixed-function key (the one linked at `glLinkProgram` holds the uniform
//! values and defines the locations; the others copy the user uniforms on use).

use std::collections::{BTreeMap, HashMap};
use std::sync::Arc;

use tessera_glsl::ir::UniformSource;
use tessera_glsl::program::ActiveUniform;
use tessera_glsl::{LinkOptions, Shader, Stage};
use tessera_jit::Precision;

use crate::context::Context;
use crate::error::GlError;
use crate::fixed::{
    fragment_source, sampler_unit, vertex_source, FixedKey, KeyMap, Missing, RESERVED_PREFIX,
};
use crate::gl::{self, GLenum, GLint, GLuint};
use crate::lists::compiled;
use crate::pack::Executable;
use crate::uniforms::Location;
use tessera_glsl::uniform_state::limits::MAX_VERTEX_ATTRIBS;

/// A shader object.
#[derive(Debug)]
pub(crate) struct ShaderObject {
    pub stage: Stage,
    pub sources: Vec<String>,
    /// The result of the last `glCompileShader`.
    pub compiled: Option<Arc<Shader>>,
    pub delete_pending: bool,
    /// Number of programs it is attached to.
    pub attachments: u32,
}

impl ShaderObject {
    fn compile_status(&self) -> bool {
        self.compiled.as_ref().is_some_and(|s| s.ok)
    }

    fn info_log(&self) -> &str {
        self.compiled.as_ref().map_or("", |s| s.info_log.as_str())
    }

    fn source_len(&self) -> usize {
        self.sources.iter().map(String::len).sum()
    }
}

/// An executable for another fixed-function key than the one linked at `glLinkProgram`.
#[derive(Debug)]
pub(crate) struct Variant {
    pub exe: Executable,
    /// `(entry in the primary executable, entry here)` of every user uniform both have.
    shared: Vec<(u32, u32)>,
    /// The primary's uniform generation last copied.
    copied: u64,
}

/// The result of a successful link.
#[derive(Debug)]
pub(crate) struct Linked {
    /// The application's shaders as they were compiled at link time.
    user: Vec<Arc<Shader>>,
    attrib_bindings: Vec<(String, u32)>,
    pub missing: Missing,
    /// The executable linked at `glLinkProgram`; user uniform values live in its block.
    pub primary: Executable,
    pub primary_key: FixedKey,
    pub variants: KeyMap<Result<Variant, String>>,
    /// The key the last prepared draw used.
    pub current_key: FixedKey,
    /// GL uniform locations: `locations[loc]`.
    pub locations: Vec<Location>,
    /// Indices of the active uniforms the API reports (generated ones hidden).
    pub visible: Vec<u32>,
    /// Bumped by every uniform write, so variants know when to copy.
    pub uniform_gen: u64,
}

impl Linked {
    /// The executable the last prepared draw selected.
    pub fn current(&self) -> &Executable {
        if self.current_key != self.primary_key {
            if let Some(Ok(v)) = self.variants.get(&self.current_key) {
                return &v.exe;
            }
        }
        &self.primary
    }

    /// [`Linked::current`], mutable (the draw path caches compiled kernels in it).
    pub(crate) fn current_mut(&mut self) -> &mut Executable {
        if self.current_key != self.primary_key {
            if let Some(Ok(v)) = self.variants.get_mut(&self.current_key) {
                return &mut v.exe;
            }
        }
        &mut self.primary
    }

    /// Selects (building if needed) the executable for `key` and brings its user uniforms
    /// up to date. `Err` carries the link log of a failed variant build (cached, so a
    /// failing key is not rebuilt at every draw).
    pub fn select(&mut self, key: &FixedKey) -> Result<&mut Executable, String> {
        self.current_key = key.clone();
        if *key == self.primary_key {
            return Ok(&mut self.primary);
        }
        if !self.variants.contains_key(key) {
            let built =
                build_executable(&self.user, key, &self.attrib_bindings, self.missing).map(|exe| {
                    let shared = shared_user_entries(&self.primary, &exe);
                    Variant {
                        exe,
                        shared,
                        copied: 0,
                    }
                });
            self.variants.insert(key.clone(), built);
        }
        let primary = &self.primary;
        let gen = self.uniform_gen;
        match self.variants.get_mut(key) {
            Some(Ok(v)) => {
                // `uniform_gen` starts at 1, so a new variant (copied = 0) is always filled.
                if v.copied < gen {
                    copy_user_uniforms(primary, &mut v.exe, &v.shared);
                    v.copied = gen;
                }
                Ok(&mut v.exe)
            }
            Some(Err(log)) => Err(log.clone()),
            None => Err(String::new()),
        }
    }
}

impl Linked {
    /// The program's vertex shaders linked with `fragment` in place of its own fragment
    /// stage, with the current user uniform values: the raster position's executable, which
    /// must keep vertex outputs the program's fragment stage may not read.
    pub(crate) fn with_fragment(&self, fragment: Arc<Shader>) -> Result<Executable, String> {
        let shaders: Vec<Arc<Shader>> = self
            .user
            .iter()
            .filter(|s| s.stage == Stage::Vertex)
            .cloned()
            .chain([fragment])
            .collect();
        let key = FixedKey {
            vertex: None,
            fragment: None,
        };
        let none = Missing {
            vertex: false,
            fragment: false,
        };
        let mut exe = build_executable(&shaders, &key, &self.attrib_bindings, none)?;
        let shared = shared_user_entries(&self.primary, &exe);
        copy_user_uniforms(&self.primary, &mut exe, &shared);
        Ok(exe)
    }
}

/// A program object.
#[derive(Debug, Default)]
pub(crate) struct ProgramObject {
    pub attached: Vec<GLuint>,
    /// `glBindAttribLocation` bindings for the next link.
    pub bindings: BTreeMap<String, u32>,
    pub link_status: bool,
    pub validate_status: bool,
    pub info_log: String,
    pub delete_pending: bool,
    /// The executable(s) of the last successful link; kept after a failed relink while
    /// the program is current, as GL requires.
    pub linked: Option<Linked>,
    /// The precision tier chosen for this program ([`Context::set_program_precision`]);
    /// `None` follows the context's.
    pub precision: Option<Precision>,
}

/// The shader and program namespace.
#[derive(Debug)]
pub(crate) struct Objects {
    next_name: GLuint,
    pub shaders: HashMap<GLuint, ShaderObject>,
    pub programs: HashMap<GLuint, ProgramObject>,
    /// `GL_CURRENT_PROGRAM`.
    pub current: GLuint,
}

impl Default for Objects {
    fn default() -> Self {
        Self {
            next_name: 1,
            shaders: HashMap::new(),
            programs: HashMap::new(),
            current: 0,
        }
    }
}

impl Objects {
    fn new_name(&mut self) -> GLuint {
        while self.next_name == 0
            || self.shaders.contains_key(&self.next_name)
            || self.programs.contains_key(&self.next_name)
        {
            self.next_name = self.next_name.wrapping_add(1);
        }
        let n = self.next_name;
        self.next_name = self.next_name.wrapping_add(1);
        n
    }

    /// The shader `name`: `GL_INVALID_VALUE` if unused, `GL_INVALID_OPERATION` if a program.
    fn shader(&self, name: GLuint) -> Result<&ShaderObject, GlError> {
        match self.shaders.get(&name) {
            Some(s) => Ok(s),
            None if self.programs.contains_key(&name) => Err(GlError::InvalidOperation),
            None => Err(GlError::InvalidValue),
        }
    }

    fn shader_mut(&mut self, name: GLuint) -> Result<&mut ShaderObject, GlError> {
        if self.programs.contains_key(&name) {
            return Err(GlError::InvalidOperation);
        }
        self.shaders.get_mut(&name).ok_or(GlError::InvalidValue)
    }

    /// The program `name`: `GL_INVALID_VALUE` if unused, `GL_INVALID_OPERATION` if a shader.
    pub fn program(&self, name: GLuint) -> Result<&ProgramObject, GlError> {
        match self.programs.get(&name) {
            Some(p) => Ok(p),
            None if self.shaders.contains_key(&name) => Err(GlError::InvalidOperation),
            None => Err(GlError::InvalidValue),
        }
    }

    pub fn program_mut(&mut self, name: GLuint) -> Result<&mut ProgramObject, GlError> {
        if self.shaders.contains_key(&name) {
            return Err(GlError::InvalidOperation);
        }
        self.programs.get_mut(&name).ok_or(GlError::InvalidValue)
    }

    /// Detaches `shader` from `program`'s list and frees it if it was flagged for deletion
    /// and is attached nowhere else.
    fn release_shader(&mut self, shader: GLuint) {
        if let Some(s) = self.shaders.get_mut(&shader) {
            s.attachments = s.attachments.saturating_sub(1);
            if s.delete_pending && s.attachments == 0 {
                self.shaders.remove(&shader);
            }
        }
    }

    /// Frees program `name` and releases its shaders.
    fn destroy_program(&mut self, name: GLuint) {
        if let Some(p) = self.programs.remove(&name) {
            for s in p.attached {
                self.release_shader(s);
            }
        }
    }
}

/// The stage of a `glCreateShader` type.
fn stage_of(ty: GLenum) -> Option<Stage> {
    match ty {
        gl::VERTEX_SHADER => Some(Stage::Vertex),
        gl::FRAGMENT_SHADER => Some(Stage::Fragment),
        _ => None,
    }
}

/// The GL length of a string as the `*_LENGTH` queries report it: with the terminating
/// NUL, or 0 for an empty string.
fn gl_len(n: usize) -> GLint {
    if n == 0 {
        0
    } else {
        GLint::try_from(n + 1).unwrap_or(GLint::MAX)
    }
}

/// Compiles the generated stages of `key`, links them with `user` and sets the generated
/// samplers to their units.
pub(crate) fn build_executable(
    user: &[Arc<Shader>],
    key: &FixedKey,
    bindings: &[(String, u32)],
    missing: Missing,
) -> Result<Executable, String> {
    let mut generated = Vec::new();
    if let Some(k) = &key.vertex {
        generated.push(tessera_glsl::compile(Stage::Vertex, &[&vertex_source(k)]));
    }
    if let Some(k) = &key.fragment {
        generated.push(tessera_glsl::compile(
            Stage::Fragment,
            &[&fragment_source(k)],
        ));
    }
    if let Some(bad) = generated.iter().find(|s| !s.ok) {
        return Err(format!(
            "error: the generated fixed-function {} shader does not compile (a Tessera bug):\n{}",
            bad.stage, bad.info_log
        ));
    }
    let shaders: Vec<&Shader> = user.iter().map(|s| &**s).chain(generated.iter()).collect();
    let options = LinkOptions {
        attrib_bindings: bindings.to_vec(),
        generated_stage: match (missing.vertex, missing.fragment) {
            (true, false) => Some(Stage::Vertex),
            (false, true) => Some(Stage::Fragment),
            _ => None,
        },
        ..LinkOptions::default()
    };
    let program = tessera_glsl::link(&shaders, &options)?;
    let mut exe = Executable::new(program);
    let program = Arc::clone(&exe.program);
    let words = exe.block.as_mut_slice();
    for e in &program.uniforms {
        if let (UniformSource::User, Some(unit)) = (&e.source, sampler_unit(&e.name)) {
            if let Some(w) = words.get_mut(e.offset as usize) {
                *w = f32::from_bits(unit);
            }
        }
    }
    Ok(exe)
}

/// User uniform entries of `b` that `a` has too (by name), for copying values.
fn shared_user_entries(a: &Executable, b: &Executable) -> Vec<(u32, u32)> {
    let user = |e: &tessera_glsl::ir::UniformEntry| {
        e.source == UniformSource::User && !e.name.starts_with(RESERVED_PREFIX)
    };
    let by_name: HashMap<&str, u32> = a
        .program
        .uniforms
        .iter()
        .enumerate()
        .filter(|(_, e)| user(e))
        .map(|(i, e)| (e.name.as_str(), i as u32))
        .collect();
    b.program
        .uniforms
        .iter()
        .enumerate()
        .filter(|(_, e)| user(e))
        .filter_map(|(j, e)| by_name.get(e.name.as_str()).map(|&i| (i, j as u32)))
        .collect()
}

fn copy_user_uniforms(from: &Executable, to: &mut Executable, shared: &[(u32, u32)]) {
    let src = from.block.as_slice();
    let (pa, pb) = (Arc::clone(&from.program), Arc::clone(&to.program));
    let dst = to.block.as_mut_slice();
    for &(i, j) in shared {
        let (Some(ea), Some(eb)) = (pa.uniforms.get(i as usize), pb.uniforms.get(j as usize))
        else {
            continue;
        };
        let n = (ea.components * ea.array_len).min(eb.components * eb.array_len) as usize;
        let (a, b) = (ea.offset as usize, eb.offset as usize);
        if let (Some(s), Some(d)) = (src.get(a..a + n), dst.get_mut(b..b + n)) {
            d.copy_from_slice(s);
        }
    }
}

/// The GL locations of a program's active uniforms: each active uniform of the application
/// gets `size` consecutive locations (one per array element); built-in state and generated
/// uniforms get none.
fn locations(program: &tessera_glsl::Program) -> (Vec<Location>, Vec<u32>) {
    let mut locs = Vec::new();
    let mut visible = Vec::new();
    for (i, au) in program.active_uniforms.iter().enumerate() {
        if au.name.starts_with(RESERVED_PREFIX) {
            continue;
        }
        visible.push(i as u32);
        let state = program
            .uniforms
            .get(au.entry as usize)
            .is_some_and(|e| matches!(e.source, UniformSource::State(_)));
        if state || au.name.starts_with("gl_") {
            continue;
        }
        for element in 0..au.size.max(1) {
            locs.push(Location {
                active: i as u32,
                element,
            });
        }
    }
    (locs, visible)
}

/// What `glGetActiveUniform` / `glGetActiveAttrib` return.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ActiveInfo {
    /// The name (`lights[0].pos`, `t[0]`, `gl_Vertex`).
    pub name: String,
    /// Array size (1 if not an array).
    pub size: GLint,
    /// The GL type enumerant (`GL_FLOAT_VEC4`, ...).
    pub ty: GLenum,
}

impl Context {
    /// `glCreateShader`; 0 (and `GL_INVALID_ENUM`) for an unknown type.
    pub fn create_shader(&mut self, ty: GLenum) -> GLuint {
        if !self.check_outside_begin_end() {
            return 0;
        }
        let Some(stage) = stage_of(ty) else {
            self.record(GlError::InvalidEnum);
            return 0;
        };
        let name = self.objects.new_name();
        self.objects.shaders.insert(
            name,
            ShaderObject {
                stage,
                sources: Vec::new(),
                compiled: None,
                delete_pending: false,
                attachments: 0,
            },
        );
        name
    }

    /// `glShaderSource`: the strings replace the previous source (concatenated at compile).
    pub fn shader_source(&mut self, shader: GLuint, strings: &[&str]) {
        if !self.check_outside_begin_end() {
            return;
        }
        match self.objects.shader_mut(shader) {
            Ok(s) => s.sources = strings.iter().map(|s| s.to_string()).collect(),
            Err(e) => self.record(e),
        }
    }

    /// `glCompileShader`.
    pub fn compile_shader(&mut self, shader: GLuint) {
        if !self.check_outside_begin_end() {
            return;
        }
        match self.objects.shader_mut(shader) {
            Ok(s) => {
                let sources: Vec<&str> = s.sources.iter().map(String::as_str).collect();
                s.compiled = Some(Arc::new(tessera_glsl::compile(s.stage, &sources)));
            }
            Err(e) => self.record(e),
        }
    }

    /// `glGetShaderiv`: `GL_SHADER_TYPE`, `GL_DELETE_STATUS`, `GL_COMPILE_STATUS`,
    /// `GL_INFO_LOG_LENGTH`, `GL_SHADER_SOURCE_LENGTH`; `None` on error.
    pub fn get_shader_iv(&mut self, shader: GLuint, pname: GLenum) -> Option<GLint> {
        let r = self.objects.shader(shader).and_then(|s| {
            Ok(match pname {
                gl::SHADER_TYPE => match s.stage {
                    Stage::Vertex => gl::VERTEX_SHADER as GLint,
                    Stage::Fragment => gl::FRAGMENT_SHADER as GLint,
                },
                gl::DELETE_STATUS => s.delete_pending as GLint,
                gl::COMPILE_STATUS => s.compile_status() as GLint,
                gl::INFO_LOG_LENGTH => gl_len(s.info_log().len()),
                gl::SHADER_SOURCE_LENGTH => gl_len(s.source_len()),
                _ => return Err(GlError::InvalidEnum),
            })
        });
        r.map_err(|e| self.record(e)).ok()
    }

    /// `glGetShaderInfoLog`.
    pub fn get_shader_info_log(&mut self, shader: GLuint) -> String {
        match self.objects.shader(shader) {
            Ok(s) => s.info_log().to_string(),
            Err(e) => {
                self.record(e);
                String::new()
            }
        }
    }

    /// `glGetShaderSource`: the concatenated strings.
    pub fn get_shader_source(&mut self, shader: GLuint) -> String {
        match self.objects.shader(shader) {
            Ok(s) => s.sources.concat(),
            Err(e) => {
                self.record(e);
                String::new()
            }
        }
    }

    /// `glIsShader`.
    pub fn is_shader(&self, name: GLuint) -> bool {
        self.objects.shaders.contains_key(&name)
    }

    /// `glDeleteShader`: flagged while attached, freed at the last detach. 0 is ignored.
    pub fn delete_shader(&mut self, shader: GLuint) {
        if shader == 0 || !self.check_outside_begin_end() {
            return;
        }
        match self.objects.shader_mut(shader) {
            Ok(s) if s.attachments > 0 => s.delete_pending = true,
            Ok(_) => {
                self.objects.shaders.remove(&shader);
            }
            Err(e) => self.record(e),
        }
    }

    /// `glCreateProgram`.
    pub fn create_program(&mut self) -> GLuint {
        if !self.check_outside_begin_end() {
            return 0;
        }
        let name = self.objects.new_name();
        self.objects.programs.insert(name, ProgramObject::default());
        name
    }

    /// `glAttachShader`: attaching twice is `GL_INVALID_OPERATION`.
    pub fn attach_shader(&mut self, program: GLuint, shader: GLuint) {
        if !self.check_outside_begin_end() {
            return;
        }
        let r = self.objects.program(program).and_then(|p| {
            self.objects.shader(shader)?;
            if p.attached.contains(&shader) {
                Err(GlError::InvalidOperation)
            } else {
                Ok(())
            }
        });
        if let Err(e) = r {
            return self.record(e);
        }
        if let Some(p) = self.objects.programs.get_mut(&program) {
            p.attached.push(shader);
        }
        if let Some(s) = self.objects.shaders.get_mut(&shader) {
            s.attachments += 1;
        }
    }

    /// `glDetachShader`: detaching a shader that is not attached is `GL_INVALID_OPERATION`.
    pub fn detach_shader(&mut self, program: GLuint, shader: GLuint) {
        if !self.check_outside_begin_end() {
            return;
        }
        let r = self.objects.program(program).and_then(|p| {
            self.objects.shader(shader)?;
            p.attached
                .iter()
                .position(|&s| s == shader)
                .ok_or(GlError::InvalidOperation)
        });
        match r {
            Ok(i) => {
                if let Some(p) = self.objects.programs.get_mut(&program) {
                    p.attached.remove(i);
                }
                self.objects.release_shader(shader);
            }
            Err(e) => self.record(e),
        }
    }

    /// `glGetAttachedShaders`.
    pub fn get_attached_shaders(&mut self, program: GLuint) -> Vec<GLuint> {
        match self.objects.program(program) {
            Ok(p) => p.attached.clone(),
            Err(e) => {
                self.record(e);
                Vec::new()
            }
        }
    }

    /// `glBindAttribLocation`: takes effect at the next link. Names starting with `gl_`
    /// are `GL_INVALID_OPERATION`, indices at or above `GL_MAX_VERTEX_ATTRIBS`
    /// `GL_INVALID_VALUE`.
    pub fn bind_attrib_location(&mut self, program: GLuint, index: GLuint, name: &str) {
        if !self.check_outside_begin_end() {
            return;
        }
        if index >= MAX_VERTEX_ATTRIBS {
            return self.record(GlError::InvalidValue);
        }
        let r = self.objects.program_mut(program).and_then(|p| {
            if name.starts_with("gl_") {
                return Err(GlError::InvalidOperation);
            }
            p.bindings.insert(name.to_string(), index);
            Ok(())
        });
        if let Err(e) = r {
            self.record(e);
        }
    }

    /// `glLinkProgram`. Uniforms are reset to zero; a program in use stays in use (with
    /// the new executable, or the old one if the link fails).
    pub fn link_program(&mut self, program: GLuint) {
        if !self.check_outside_begin_end() {
            return;
        }
        let p = match self.objects.program(program) {
            Ok(p) => p,
            Err(e) => return self.record(e),
        };
        let mut log = String::new();
        let mut user = Vec::new();
        for &s in &p.attached {
            match self
                .objects
                .shaders
                .get(&s)
                .and_then(|s| s.compiled.clone())
            {
                Some(c) if c.ok => user.push(c),
                _ => log.push_str("error: linking with uncompiled shader\n"),
            }
        }
        let missing = Missing {
            vertex: !user.iter().any(|s| s.stage == Stage::Vertex),
            fragment: !user.iter().any(|s| s.stage == Stage::Fragment),
        };
        let bindings: Vec<(String, u32)> =
            p.bindings.iter().map(|(k, &v)| (k.clone(), v)).collect();
        let key = self.fixed_key(missing);
        let built = if log.is_empty() {
            build_executable(&user, &key, &bindings, missing)
        } else {
            Err(log)
        };
        if let Ok(exe) = &built {
            if !missing.vertex && !missing.fragment {
                self.compile_ahead(program, &exe.program);
            }
        }
        let current = self.objects.current == program;
        let Ok(p) = self.objects.program_mut(program) else {
            return;
        };
        p.validate_status = false;
        match built {
            Ok(exe) => {
                let (locs, visible) = locations(&exe.program);
                p.info_log = exe.program.info_log.clone();
                p.link_status = true;
                p.linked = Some(Linked {
                    user,
                    attrib_bindings: bindings,
                    missing,
                    primary: exe,
                    primary_key: key.clone(),
                    variants: KeyMap::default(),
                    current_key: key,
                    locations: locs,
                    visible,
                    uniform_gen: 1,
                });
            }
            Err(log) => {
                p.info_log = log;
                p.link_status = false;
                if !current {
                    p.linked = None;
                }
            }
        }
    }

    /// `glUseProgram`: 0 selects fixed-function processing; an unlinked program is
    /// `GL_INVALID_OPERATION`. Leaving a program flagged for deletion frees it.
    pub fn use_program(&mut self, program: GLuint) {
        compiled!(self, move |c| c.use_program(program));
        if !self.check_outside_begin_end() {
            return;
        }
        if program != 0 {
            match self.objects.program(program) {
                Ok(p) if p.link_status => {}
                Ok(_) => return self.record(GlError::InvalidOperation),
                Err(e) => return self.record(e),
            }
        }
        let previous = std::mem::replace(&mut self.objects.current, program);
        if previous == program {
            return;
        }
        match self.objects.programs.get_mut(&previous) {
            Some(p) if p.delete_pending => self.objects.destroy_program(previous),
            // The executable a failed relink left in use is no longer reachable.
            Some(p) if !p.link_status => p.linked = None,
            _ => {}
        }
    }

    /// `glDeleteProgram`: flagged while current, freed when no longer used. 0 is ignored.
    pub fn delete_program(&mut self, program: GLuint) {
        if program == 0 || !self.check_outside_begin_end() {
            return;
        }
        let current = self.objects.current == program;
        match self.objects.program_mut(program) {
            Ok(p) if current => p.delete_pending = true,
            Ok(_) => self.objects.destroy_program(program),
            Err(e) => self.record(e),
        }
    }

    /// `glIsProgram`.
    pub fn is_program(&self, name: GLuint) -> bool {
        self.objects.programs.contains_key(&name)
    }

    /// `glValidateProgram`: linked, and no two samplers of different types share a texture
    /// unit (the condition under which a draw is `GL_INVALID_OPERATION`).
    pub fn validate_program(&mut self, program: GLuint) {
        if !self.check_outside_begin_end() {
            return;
        }
        let r = self
            .objects
            .program(program)
            .map(|p| match (&p.linked, p.link_status) {
                (Some(l), true) => crate::uniforms::sampler_conflict(&l.primary),
                _ => Some("error: program is not linked\n".to_string()),
            });
        match r {
            Ok(problem) => {
                if let Ok(p) = self.objects.program_mut(program) {
                    p.validate_status = problem.is_none();
                    if let Some(msg) = problem {
                        p.info_log = msg;
                    }
                }
            }
            Err(e) => self.record(e),
        }
    }

    /// `glGetProgramiv`; `None` on error.
    pub fn get_program_iv(&mut self, program: GLuint, pname: GLenum) -> Option<GLint> {
        let r = self.objects.program(program).and_then(|p| {
            let linked = p.linked.as_ref().filter(|_| p.link_status);
            let uniforms = || -> Vec<&ActiveUniform> {
                linked.map_or(Vec::new(), |l| {
                    l.visible
                        .iter()
                        .filter_map(|&i| l.primary.program.active_uniforms.get(i as usize))
                        .collect()
                })
            };
            let attribs = || linked.map_or(&[][..], |l| l.primary.program.attributes.as_slice());
            let count = |n: usize| GLint::try_from(n).unwrap_or(GLint::MAX);
            Ok(match pname {
                gl::DELETE_STATUS => p.delete_pending as GLint,
                gl::LINK_STATUS => p.link_status as GLint,
                gl::VALIDATE_STATUS => p.validate_status as GLint,
                gl::INFO_LOG_LENGTH => gl_len(p.info_log.len()),
                gl::ATTACHED_SHADERS => count(p.attached.len()),
                gl::ACTIVE_UNIFORMS => count(uniforms().len()),
                gl::ACTIVE_UNIFORM_MAX_LENGTH => {
                    gl_len(uniforms().iter().map(|u| u.name.len()).max().unwrap_or(0))
                }
                gl::ACTIVE_ATTRIBUTES => count(attribs().len()),
                gl::ACTIVE_ATTRIBUTE_MAX_LENGTH => {
                    gl_len(attribs().iter().map(|a| a.name.len()).max().unwrap_or(0))
                }
                _ => return Err(GlError::InvalidEnum),
            })
        });
        r.map_err(|e| self.record(e)).ok()
    }

    /// `glGetProgramInfoLog`.
    pub fn get_program_info_log(&mut self, program: GLuint) -> String {
        match self.objects.program(program) {
            Ok(p) => p.info_log.clone(),
            Err(e) => {
                self.record(e);
                String::new()
            }
        }
    }

    /// `glGetActiveUniform`: index below `GL_ACTIVE_UNIFORMS`, else `GL_INVALID_VALUE`.
    pub fn get_active_uniform(&mut self, program: GLuint, index: GLuint) -> Option<ActiveInfo> {
        let r = self.objects.program(program).and_then(|p| {
            let l = p
                .linked
                .as_ref()
                .filter(|_| p.link_status)
                .ok_or(GlError::InvalidValue)?;
            let i = *l.visible.get(index as usize).ok_or(GlError::InvalidValue)?;
            let au = l
                .primary
                .program
                .active_uniforms
                .get(i as usize)
                .ok_or(GlError::InvalidValue)?;
            Ok(ActiveInfo {
                name: au.name.clone(),
                size: GLint::try_from(au.size).unwrap_or(GLint::MAX),
                ty: au.ty as GLenum,
            })
        });
        r.map_err(|e| self.record(e)).ok()
    }

    /// `glGetActiveAttrib`: index below `GL_ACTIVE_ATTRIBUTES`, else `GL_INVALID_VALUE`.
    pub fn get_active_attrib(&mut self, program: GLuint, index: GLuint) -> Option<ActiveInfo> {
        let r = self.objects.program(program).and_then(|p| {
            let l = p
                .linked
                .as_ref()
                .filter(|_| p.link_status)
                .ok_or(GlError::InvalidValue)?;
            let a = l
                .primary
                .program
                .attributes
                .get(index as usize)
                .ok_or(GlError::InvalidValue)?;
            // GLSL 1.x attributes cannot be arrays.
            Ok(ActiveInfo {
                name: a.name.clone(),
                size: 1,
                ty: a.ty as GLenum,
            })
        });
        r.map_err(|e| self.record(e)).ok()
    }

    /// `glGetAttribLocation`: -1 for built-ins (`gl_*`) and unknown names;
    /// `GL_INVALID_OPERATION` if the program is not linked.
    pub fn get_attrib_location(&mut self, program: GLuint, name: &str) -> GLint {
        let r = self.objects.program(program).and_then(|p| {
            let l = p
                .linked
                .as_ref()
                .filter(|_| p.link_status)
                .ok_or(GlError::InvalidOperation)?;
            if name.starts_with("gl_") {
                return Ok(-1);
            }
            Ok(l.primary
                .program
                .attributes
                .iter()
                .find(|a| a.builtin.is_none() && a.name == name)
                .and_then(|a| a.location)
                .map_or(-1, |loc| loc as GLint))
        });
        r.unwrap_or_else(|e| {
            self.record(e);
            -1
        })
    }
}
