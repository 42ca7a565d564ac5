//! ARB assembly program objects (`GL_ARB_vertex_program`, `GL_ARB_fragment_program`): names,
//! binding, `glProgramStringARB` with its error position and string, local and environment
//! parameters, `glGetProgramivARB`, and the executables that run them.
//!
//! A program string is translated to GLSL by [`tessera_glsl::arb`] and compiled like a
//! shader, so an enabled ARB program is an application shader for its stage: a stage whose
//! program is disabled is generated fixed function ([`crate::fixed`]), exactly as for a GLSL
//! program lacking that stage. A GLSL program in use wins over both (GL 2.0 section 2.15:
//! "the programmable vertex processor is used when a program object is in use"), which
//! [`Context::arb_active`] encodes. Executables are cached by the identities of the loaded
//! programs and the fixed-function key of the generated stage; the parameters are copied
//! into the reserved uniform arrays of the selected executable before every draw.

use std::collections::HashMap;
use std::sync::Arc;

use tessera_glsl::arb::{param_array_name, translate, Target, Translation, PROGRAM_MATRIX_ARRAY};
use tessera_glsl::{Shader, Stage};

use crate::context::Context;
use crate::error::GlError;
use crate::fixed::{FixedKey, KeyMap, Missing};
use crate::gl::{self, GLenum, GLint, GLuint};
use crate::lists::compiled;
use crate::math::transpose;
use crate::objects::build_executable;
use crate::pack::Executable;

/// One program object.
#[derive(Debug, Default)]
pub(crate) struct ArbProgram {
    /// The target it was first bound to (`None` for a name generated but never bound).
    target: Option<Target>,
    /// The last program string loaded successfully.
    source: String,
    /// Its translation and compiled shader.
    loaded: Option<(Translation, Arc<Shader>)>,
    /// Identity of the loaded string (unique in the context), for the executable cache.
    serial: u64,
    /// `program.local[]`.
    local: Vec<[f32; 4]>,
}

/// The ARB program state of a context.
#[derive(Debug)]
pub(crate) struct ArbState {
    programs: HashMap<GLuint, ArbProgram>,
    /// The default programs (name 0) of the vertex and fragment targets.
    defaults: [ArbProgram; 2],
    /// Bound program per target.
    bound: [GLuint; 2],
    /// `GL_VERTEX_PROGRAM_ARB`, `GL_FRAGMENT_PROGRAM_ARB` enables.
    pub enabled: [bool; 2],
    /// `program.env[]` per target.
    env: [Vec<[f32; 4]>; 2],
    /// `GL_PROGRAM_ERROR_POSITION_ARB`.
    pub error_position: GLint,
    /// `GL_PROGRAM_ERROR_STRING_ARB`.
    pub error_string: String,
    next_serial: u64,
    /// Executables by (vertex serial, fragment serial) and fixed-function key; a failed
    /// build is cached too (its log).
    cache: HashMap<(u64, u64), KeyMap<Result<Executable, String>>>,
    /// The cache entry the last prepared draw used.
    pub current: Option<((u64, u64), FixedKey)>,
    /// `glRasterPos`'s executable: the vertex program load it was built from, and it.
    raster_pos: Option<(u64, Executable)>,
}

impl Default for ArbState {
    fn default() -> Self {
        Self {
            programs: HashMap::new(),
            defaults: [ArbProgram::default(), ArbProgram::default()],
            bound: [0; 2],
            enabled: [false; 2],
            env: [Vec::new(), Vec::new()],
            error_position: -1,
            error_string: String::new(),
            next_serial: 1,
            cache: HashMap::new(),
            current: None,
            raster_pos: None,
        }
    }
}

fn slot(t: Target) -> usize {
    match t {
        Target::Vertex => 0,
        Target::Fragment => 1,
    }
}

/// The target of a GL enumerant.
fn target_of(target: GLenum) -> Result<Target, GlError> {
    match target {
        gl::VERTEX_PROGRAM_ARB => Ok(Target::Vertex),
        gl::FRAGMENT_PROGRAM_ARB => Ok(Target::Fragment),
        _ => Err(GlError::InvalidEnum),
    }
}

impl ArbState {
    /// The executable the last prepared ARB draw selected.
    pub(crate) fn current_executable(&self) -> Option<&Executable> {
        let (ids, key) = self.current.as_ref()?;
        self.cache.get(ids)?.get(key)?.as_ref().ok()
    }

    /// [`ArbState::current_executable`], mutable.
    pub(crate) fn current_executable_mut(&mut self) -> Option<&mut Executable> {
        let (ids, key) = self.current.as_ref()?;
        self.cache.get_mut(ids)?.get_mut(key)?.as_mut().ok()
    }

    /// Drops the executables built from the load `serial` (0, "none", is kept: it stands
    /// for a disabled target), so reloading a program does not accumulate executables.
    fn forget(&mut self, serial: u64) {
        if serial == 0 {
            return;
        }
        self.cache.retain(|&(v, f), _| v != serial && f != serial);
        if self.raster_pos.as_ref().is_some_and(|(s, _)| *s == serial) {
            self.raster_pos = None;
        }
        if self
            .current
            .as_ref()
            .is_some_and(|((v, f), _)| *v == serial || *f == serial)
        {
            self.current = None;
        }
    }

    /// The raster position's executable ([`Context::prepare_arb_raster_pos`]).
    pub(crate) fn raster_pos_executable_mut(&mut self) -> Option<&mut Executable> {
        self.raster_pos.as_mut().map(|(_, e)| e)
    }

    fn bound_mut(&mut self, t: Target) -> &mut ArbProgram {
        let name = self.bound[slot(t)];
        if name == 0 {
            return &mut self.defaults[slot(t)];
        }
        // A bound name always has an object (binding creates it).
        self.programs.entry(name).or_default()
    }

    fn bound(&self, t: Target) -> Option<&ArbProgram> {
        let name = self.bound[slot(t)];
        if name == 0 {
            Some(&self.defaults[slot(t)])
        } else {
            self.programs.get(&name)
        }
    }

    /// The loaded program of an enabled target, `Err` if enabled without a valid program.
    fn enabled_program(&self, t: Target) -> Result<Option<&ArbProgram>, GlError> {
        if !self.enabled[slot(t)] {
            return Ok(None);
        }
        match self.bound(t) {
            Some(p) if p.loaded.is_some() => Ok(Some(p)),
            _ => Err(GlError::InvalidOperation),
        }
    }
}

impl Context {
    /// Whether ARB programs replace a stage at the next draw: no GLSL program is in use and
    /// one of the targets is enabled.
    pub(crate) fn arb_active(&self) -> bool {
        self.objects.current == 0 && self.arb.enabled.iter().any(|&e| e)
    }

    /// Whether an enabled ARB vertex program replaces fixed-function vertex processing.
    pub(crate) fn arb_vertex_active(&self) -> bool {
        self.objects.current == 0 && self.arb.enabled[0]
    }

    /// `glGenProgramsARB`.
    pub fn gen_programs_arb(&mut self, n: GLint) -> Vec<GLuint> {
        if n < 0 {
            self.record(GlError::InvalidValue);
            return Vec::new();
        }
        let mut out = Vec::with_capacity(n as usize);
        let mut next = 1;
        while out.len() < n as usize {
            if let std::collections::hash_map::Entry::Vacant(e) = self.arb.programs.entry(next) {
                e.insert(ArbProgram::default());
                out.push(next);
            }
            next += 1;
        }
        out
    }

    /// `glDeleteProgramsARB`: a bound program is unbound first (the target's default takes
    /// its place); 0 and unused names are ignored.
    pub fn delete_programs_arb(&mut self, names: &[GLuint]) {
        if !self.check_outside_begin_end() {
            return;
        }
        for &name in names {
            if name == 0 {
                continue;
            }
            if let Some(p) = self.arb.programs.remove(&name) {
                self.arb.forget(p.serial);
                for b in &mut self.arb.bound {
                    if *b == name {
                        *b = 0;
                    }
                }
            }
        }
    }

    /// `glIsProgramARB`: a name that has been bound (generated alone is not enough).
    pub fn is_program_arb(&self, name: GLuint) -> bool {
        self.arb
            .programs
            .get(&name)
            .is_some_and(|p| p.target.is_some())
    }

    /// `glBindProgramARB`: binding a program of the other target is `GL_INVALID_OPERATION`.
    pub fn bind_program_arb(&mut self, target: GLenum, name: GLuint) {
        compiled!(self, move |c| c.bind_program_arb(target, name));
        if !self.check_outside_begin_end() {
            return;
        }
        let t = match target_of(target) {
            Ok(t) => t,
            Err(e) => return self.record(e),
        };
        if name != 0 {
            let p = self.arb.programs.entry(name).or_default();
            match p.target {
                Some(other) if other != t => return self.record(GlError::InvalidOperation),
                _ => p.target = Some(t),
            }
        }
        self.arb.bound[slot(t)] = name;
    }

    /// `glProgramStringARB`: loads `source` into the bound program of `target`. A string
    /// that does not parse or exceeds a limit is `GL_INVALID_OPERATION`, sets the error
    /// position and string, and leaves the program as it was.
    pub fn program_string_arb(&mut self, target: GLenum, format: GLenum, source: &[u8]) {
        if !self.check_outside_begin_end() {
            return;
        }
        let t = match target_of(target) {
            Ok(t) => t,
            Err(e) => return self.record(e),
        };
        if format != gl::PROGRAM_FORMAT_ASCII_ARB {
            return self.record(GlError::InvalidEnum);
        }
        let text = String::from_utf8_lossy(source);
        let result = translate(t, &text).and_then(|tr| {
            let stage = match t {
                Target::Vertex => Stage::Vertex,
                Target::Fragment => Stage::Fragment,
            };
            let shader = tessera_glsl::compile(stage, &[&tr.glsl]);
            if shader.ok {
                Ok((tr, Arc::new(shader)))
            } else {
                // The translation of a valid program always compiles; reaching this is a
                // Tessera bug, reported rather than hidden.
                Err(tessera_glsl::arb::ArbError {
                    position: 0,
                    message: format!(
                        "internal error: the GLSL translation does not compile:\n{}",
                        shader.info_log
                    ),
                })
            }
        });
        match result {
            Ok(loaded) => {
                let serial = self.arb.next_serial;
                self.arb.next_serial += 1;
                let p = self.arb.bound_mut(t);
                let old = std::mem::replace(&mut p.serial, serial);
                p.source = text.into_owned();
                p.loaded = Some(loaded);
                self.arb.forget(old);
                self.arb.error_position = -1;
                self.arb.error_string.clear();
            }
            Err(e) => {
                self.arb.error_position = GLint::try_from(e.position).unwrap_or(GLint::MAX);
                self.arb.error_string = e.message;
                self.record(GlError::InvalidOperation);
            }
        }
    }

    /// `GL_PROGRAM_ERROR_STRING_ARB` (`glGetString`): the message of the last failed load,
    /// empty after a successful one.
    pub fn program_error_string_arb(&self) -> &str {
        &self.arb.error_string
    }

    /// `glProgramEnvParameter4fARB`.
    pub fn program_env_parameter_4f_arb(&mut self, target: GLenum, index: GLuint, v: [f32; 4]) {
        compiled!(self, move |c| c
            .program_env_parameter_4f_arb(target, index, v));
        if let Some(params) = self.checked_params(target, index, Params::Env) {
            set_param(params, index, v);
        }
    }

    /// `glProgramLocalParameter4fARB`: sets a local parameter of the bound program.
    pub fn program_local_parameter_4f_arb(&mut self, target: GLenum, index: GLuint, v: [f32; 4]) {
        compiled!(self, move |c| c
            .program_local_parameter_4f_arb(target, index, v));
        if let Some(params) = self.checked_params(target, index, Params::Local) {
            set_param(params, index, v);
        }
    }

    /// `glGetProgramEnvParameterfvARB`.
    pub fn get_program_env_parameter_arb(
        &mut self,
        target: GLenum,
        index: GLuint,
    ) -> Option<[f32; 4]> {
        let params = self.checked_params(target, index, Params::Env)?;
        Some(get_param(params, index))
    }

    /// `glGetProgramLocalParameterfvARB`.
    pub fn get_program_local_parameter_arb(
        &mut self,
        target: GLenum,
        index: GLuint,
    ) -> Option<[f32; 4]> {
        let params = self.checked_params(target, index, Params::Local)?;
        Some(get_param(params, index))
    }

    /// The env parameters of `target`, or the local parameters of its bound program, after
    /// GL's checks (outside `glBegin`/`glEnd`, the target, `index` under the limit); a failed
    /// check is recorded and gives `None`.
    fn checked_params(
        &mut self,
        target: GLenum,
        index: GLuint,
        which: Params,
    ) -> Option<&mut Vec<[f32; 4]>> {
        if !self.check_outside_begin_end() {
            return None;
        }
        let t = match target_of(target) {
            Ok(t) => t,
            Err(e) => {
                self.record(e);
                return None;
            }
        };
        let limit = match which {
            Params::Env => t.limits().env_parameters,
            Params::Local => t.limits().local_parameters,
        };
        if index >= limit {
            self.record(GlError::InvalidValue);
            return None;
        }
        Some(match which {
            Params::Env => &mut self.arb.env[slot(t)],
            Params::Local => &mut self.arb.bound_mut(t).local,
        })
    }

    /// `glGetProgramStringARB` (`pname` `GL_PROGRAM_STRING_ARB`): the bound program's
    /// string.
    pub fn get_program_string_arb(&mut self, target: GLenum, pname: GLenum) -> Option<String> {
        let t = match target_of(target) {
            Ok(t) => t,
            Err(e) => {
                self.record(e);
                return None;
            }
        };
        if pname != gl::PROGRAM_STRING_ARB {
            self.record(GlError::InvalidEnum);
            return None;
        }
        Some(
            self.arb
                .bound(t)
                .map(|p| p.source.clone())
                .unwrap_or_default(),
        )
    }

    /// `glGetProgramivARB`.
    pub fn get_program_iv_arb(&mut self, target: GLenum, pname: GLenum) -> Option<GLint> {
        if !self.check_outside_begin_end() {
            return None;
        }
        let t = match target_of(target) {
            Ok(t) => t,
            Err(e) => {
                self.record(e);
                return None;
            }
        };
        let l = t.limits();
        let bound = self.arb.bound(t);
        let tr = bound.and_then(|p| p.loaded.as_ref()).map(|(tr, _)| tr);
        let count = |f: fn(&Translation) -> u32| tr.map_or(0, f) as GLint;
        let fp = t == Target::Fragment;
        let v = match pname {
            gl::PROGRAM_LENGTH_ARB => bound.map_or(0, |p| p.source.len()) as GLint,
            gl::PROGRAM_FORMAT_ARB => gl::PROGRAM_FORMAT_ASCII_ARB as GLint,
            gl::PROGRAM_BINDING_ARB => self.arb.bound[slot(t)] as GLint,
            gl::PROGRAM_INSTRUCTIONS_ARB | gl::PROGRAM_NATIVE_INSTRUCTIONS_ARB => {
                count(|t| t.instructions)
            }
            gl::MAX_PROGRAM_INSTRUCTIONS_ARB | gl::MAX_PROGRAM_NATIVE_INSTRUCTIONS_ARB => {
                l.instructions as GLint
            }
            gl::PROGRAM_TEMPORARIES_ARB | gl::PROGRAM_NATIVE_TEMPORARIES_ARB => {
                count(|t| t.temporaries)
            }
            gl::MAX_PROGRAM_TEMPORARIES_ARB | gl::MAX_PROGRAM_NATIVE_TEMPORARIES_ARB => {
                l.temporaries as GLint
            }
            gl::PROGRAM_PARAMETERS_ARB | gl::PROGRAM_NATIVE_PARAMETERS_ARB => {
                count(|t| t.parameters)
            }
            gl::MAX_PROGRAM_PARAMETERS_ARB | gl::MAX_PROGRAM_NATIVE_PARAMETERS_ARB => {
                l.parameters as GLint
            }
            gl::PROGRAM_ATTRIBS_ARB | gl::PROGRAM_NATIVE_ATTRIBS_ARB => count(|t| t.attribs),
            gl::MAX_PROGRAM_ATTRIBS_ARB | gl::MAX_PROGRAM_NATIVE_ATTRIBS_ARB => l.attribs as GLint,
            // Fragment programs have none (0), as Mesa answers; the ALU/TEX queries below
            // are fragment-only, `GL_INVALID_ENUM` for vertex programs (Mesa's rule too).
            gl::PROGRAM_ADDRESS_REGISTERS_ARB | gl::PROGRAM_NATIVE_ADDRESS_REGISTERS_ARB => {
                count(|t| t.address_registers)
            }
            gl::MAX_PROGRAM_ADDRESS_REGISTERS_ARB
            | gl::MAX_PROGRAM_NATIVE_ADDRESS_REGISTERS_ARB => l.address_registers as GLint,
            gl::MAX_PROGRAM_LOCAL_PARAMETERS_ARB => l.local_parameters as GLint,
            gl::MAX_PROGRAM_ENV_PARAMETERS_ARB => l.env_parameters as GLint,
            gl::PROGRAM_UNDER_NATIVE_LIMITS_ARB => GLint::from(tr.is_some()),
            gl::PROGRAM_ALU_INSTRUCTIONS_ARB | gl::PROGRAM_NATIVE_ALU_INSTRUCTIONS_ARB if fp => {
                count(|t| t.alu_instructions)
            }
            gl::PROGRAM_TEX_INSTRUCTIONS_ARB | gl::PROGRAM_NATIVE_TEX_INSTRUCTIONS_ARB if fp => {
                count(|t| t.tex_instructions)
            }
            gl::PROGRAM_TEX_INDIRECTIONS_ARB | gl::PROGRAM_NATIVE_TEX_INDIRECTIONS_ARB if fp => {
                count(|t| t.tex_indirections)
            }
            gl::MAX_PROGRAM_ALU_INSTRUCTIONS_ARB | gl::MAX_PROGRAM_NATIVE_ALU_INSTRUCTIONS_ARB
                if fp =>
            {
                l.alu_instructions as GLint
            }
            gl::MAX_PROGRAM_TEX_INSTRUCTIONS_ARB | gl::MAX_PROGRAM_NATIVE_TEX_INSTRUCTIONS_ARB
                if fp =>
            {
                l.tex_instructions as GLint
            }
            gl::MAX_PROGRAM_TEX_INDIRECTIONS_ARB | gl::MAX_PROGRAM_NATIVE_TEX_INDIRECTIONS_ARB
                if fp =>
            {
                l.tex_indirections as GLint
            }
            _ => {
                self.record(GlError::InvalidEnum);
                return None;
            }
        };
        Some(v)
    }

    /// Draw preparation with ARB programs active ([`Context::arb_active`]): selects (building
    /// on first use) the executable of the enabled programs with generated fixed-function
    /// stages for the disabled target, and copies the parameters into it. An enabled target
    /// without a valid program is `GL_INVALID_OPERATION`.
    pub(crate) fn select_arb_executable(&mut self) -> Result<(), GlError> {
        let vp = self.arb.enabled_program(Target::Vertex)?;
        let fp = self.arb.enabled_program(Target::Fragment)?;
        let ids = (vp.map_or(0, |p| p.serial), fp.map_or(0, |p| p.serial));
        let missing = Missing {
            vertex: vp.is_none(),
            fragment: fp.is_none(),
        };
        let key = self.fixed_key(missing);
        if !self
            .arb
            .cache
            .get(&ids)
            .is_some_and(|m| m.contains_key(&key))
        {
            let vp = self.arb.enabled_program(Target::Vertex)?;
            let fp = self.arb.enabled_program(Target::Fragment)?;
            let mut shaders = Vec::new();
            let mut bindings = Vec::new();
            for (tr, shader) in [vp, fp]
                .into_iter()
                .flatten()
                .filter_map(|p| p.loaded.as_ref())
            {
                shaders.push(Arc::clone(shader));
                bindings.extend(tr.attrib_bindings.iter().cloned());
            }
            let built = build_executable(&shaders, &key, &bindings, missing);
            self.arb
                .cache
                .entry(ids)
                .or_default()
                .insert(key.clone(), built);
        }
        self.arb.current = Some((ids, key.clone()));
        let Context { arb, transform, .. } = self;
        let ArbState {
            cache,
            env,
            programs,
            defaults,
            bound,
            ..
        } = arb;
        let exe = cache
            .get_mut(&ids)
            .and_then(|m| m.get_mut(&key))
            .ok_or(GlError::InvalidOperation)?
            .as_mut()
            .map_err(|_| GlError::InvalidOperation)?;
        fill_values(exe, env, programs, defaults, bound, transform);
        Ok(())
    }

    /// `glRasterPos` with an enabled ARB vertex program (ARB_vertex_program section 2.13: the
    /// raster position is transformed by the program): the program linked with `fragment`
    /// (the raster position's stand-in that reads every output), cached per load, its
    /// parameters copied. `GL_INVALID_OPERATION` without a valid vertex program.
    pub(crate) fn prepare_arb_raster_pos(
        &mut self,
        fragment: impl FnOnce() -> String,
    ) -> Result<(), GlError> {
        let vp = self
            .arb
            .enabled_program(Target::Vertex)?
            .ok_or(GlError::InvalidOperation)?;
        let serial = vp.serial;
        let (tr, shader) = vp.loaded.as_ref().ok_or(GlError::InvalidOperation)?;
        if self
            .arb
            .raster_pos
            .as_ref()
            .is_none_or(|(s, _)| *s != serial)
        {
            let frag = tessera_glsl::compile(tessera_glsl::Stage::Fragment, &[&fragment()]);
            let none = Missing {
                vertex: false,
                fragment: false,
            };
            let key = FixedKey {
                vertex: None,
                fragment: None,
            };
            let exe = build_executable(
                &[Arc::clone(shader), Arc::new(frag)],
                &key,
                &tr.attrib_bindings,
                none,
            )
            .map_err(|_| GlError::InvalidOperation)?;
            self.arb.raster_pos = Some((serial, exe));
        }
        let Context { arb, transform, .. } = self;
        let ArbState {
            env,
            programs,
            defaults,
            bound,
            raster_pos,
            ..
        } = arb;
        let (_, exe) = raster_pos.as_mut().ok_or(GlError::InvalidOperation)?;
        fill_values(exe, env, programs, defaults, bound, transform);
        Ok(())
    }

    /// The executable [`Context::prepare_arb_raster_pos`] prepared.
    pub(crate) fn arb_raster_pos_executable(&self) -> Option<&Executable> {
        self.arb.raster_pos.as_ref().map(|(_, e)| e)
    }

    /// The value of `GL_VERTEX_PROGRAM_ARB` / `GL_FRAGMENT_PROGRAM_ARB`.
    pub(crate) fn arb_capability(&self, cap: GLenum) -> Option<bool> {
        target_of(cap).ok().map(|t| self.arb.enabled[slot(t)])
    }

    /// Sets `GL_VERTEX_PROGRAM_ARB` / `GL_FRAGMENT_PROGRAM_ARB`; false for other caps.
    pub(crate) fn set_arb_capability(&mut self, cap: GLenum, on: bool) -> bool {
        match target_of(cap) {
            Ok(t) => {
                self.arb.enabled[slot(t)] = on;
                true
            }
            Err(_) => false,
        }
    }
}

/// Which parameter array a `glProgram*ParameterARB` call names.
#[derive(Clone, Copy)]
enum Params {
    /// `program.env[n]`, per target.
    Env,
    /// `program.local[n]`, per program.
    Local,
}

fn set_param(v: &mut Vec<[f32; 4]>, index: GLuint, value: [f32; 4]) {
    let i = index as usize;
    if v.len() <= i {
        v.resize(i + 1, [0.0; 4]);
    }
    v[i] = value;
}

fn get_param(v: &[[f32; 4]], index: GLuint) -> [f32; 4] {
    v.get(index as usize).copied().unwrap_or([0.0; 4])
}

/// Copies the parameters of the bound programs and the program matrices into `exe`.
fn fill_values(
    exe: &mut Executable,
    env: &[Vec<[f32; 4]>; 2],
    programs: &HashMap<GLuint, ArbProgram>,
    defaults: &[ArbProgram; 2],
    bound: &[GLuint; 2],
    transform: &mut crate::matrix::Transform,
) {
    for t in [Target::Vertex, Target::Fragment] {
        let name = bound[slot(t)];
        let local = if name == 0 {
            Some(&defaults[slot(t)].local)
        } else {
            programs.get(&name).map(|p| &p.local)
        };
        copy_params(exe, param_array_name(t, true), &env[slot(t)]);
        if let Some(local) = local {
            copy_params(exe, param_array_name(t, false), local);
        }
    }
    copy_program_matrices(exe, &mut transform.program);
}

/// Fills [`PROGRAM_MATRIX_ARRAY`] of `exe`, if it has it, from the tops of the program
/// matrix stacks: each matrix, its inverse, transpose and inverse transpose.
fn copy_program_matrices(exe: &mut Executable, stacks: &mut [crate::matrix::Stack]) {
    let program = Arc::clone(&exe.program);
    let Some(e) = program
        .uniforms
        .iter()
        .find(|e| e.name.strip_suffix("[]") == Some(PROGRAM_MATRIX_ARRAY))
    else {
        return;
    };
    let words = exe.block.as_mut_slice();
    for (n, stack) in stacks.iter_mut().enumerate() {
        let m = *stack.top().cols();
        let inv = *stack.top_mut().inverse();
        for (k, v) in [m, inv, transpose(&m), transpose(&inv)].iter().enumerate() {
            let at = e.offset as usize + (4 * n + k) * e.components as usize;
            if let Some(d) = words.get_mut(at..at + 16) {
                d.copy_from_slice(v);
            }
        }
    }
}

/// Copies `values` (unset entries 0) into the uniform array `name` of `exe`, if it has one.
fn copy_params(exe: &mut Executable, name: &str, values: &[[f32; 4]]) {
    let program = Arc::clone(&exe.program);
    let Some(e) = program
        .uniforms
        .iter()
        .find(|e| e.name.strip_suffix("[]") == Some(name))
    else {
        return;
    };
    let words = exe.block.as_mut_slice();
    for i in 0..e.array_len as usize {
        let v = values.get(i).copied().unwrap_or([0.0; 4]);
        let at = e.offset as usize + i * e.components as usize;
        if let Some(d) = words.get_mut(at..at + 4) {
            d.copy_from_slice(&v);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reloading a program replaces its executables instead of adding to them, and the new
    /// string is what draws use.
    #[test]
    fn reloading_keeps_one_executable_per_program() {
        let mut c = Context::with_framebuffer(4, 4, false);
        let name = c.gen_programs_arb(1)[0];
        c.bind_program_arb(gl::VERTEX_PROGRAM_ARB, name);
        c.enable(gl::VERTEX_PROGRAM_ARB);
        for i in 0..20 {
            let src = format!(
                "!!ARBvp1.0\nOPTION ARB_position_invariant;\n\
                 MOV result.color, {{0, {}, 0, 1}};\nEND\n",
                f64::from(i) / 19.0
            );
            c.program_string_arb(
                gl::VERTEX_PROGRAM_ARB,
                gl::PROGRAM_FORMAT_ASCII_ARB,
                src.as_bytes(),
            );
            c.rect_f(-1.0, -1.0, 1.0, 1.0);
            assert_eq!(c.get_error(), None);
            let cached: usize = c.arb.cache.values().map(|m| m.len()).sum();
            assert_eq!(cached, 1, "after load {i}");
            let px = c.read_pixels_rgba8(1, 1, 1, 1);
            assert_eq!(px[1], ((f64::from(i) / 19.0) * 255.0).round() as u8);
        }
        c.delete_programs_arb(&[name]);
        assert!(c.arb.cache.is_empty());
    }
}
