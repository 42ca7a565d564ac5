//! Display lists (OpenGL 2.1 section 5.4): `glGenLists`, `glNewList`/`glEndList`,
//! `glCallList`, `glCallLists`, `glListBase`, `glDeleteLists`, `glIsList`.
//!
//! **What a list holds.** A list is a sequence of [`Node`]s. A compiled call is data: a
//! boxed closure over owned copies of its arguments that makes the same call on the context
//! that executes the list ([`Command`]); it is validated only then, so the errors of
//! compiled commands are raised when the list executes, as section 5.4 says. Geometry is
//! the exception: the vertices given between `glBegin` and `glEnd` while compiling, and
//! those of `glDrawArrays`/`glDrawElements`/`glDrawRangeElements`/`glArrayElement` (whose
//! arrays GL dereferences at compile time), are gathered into one vertex array per
//! primitive ([`Geometry`]) that executes as a `glDrawArrays` from client arrays the list
//! owns, so a list of a static mesh draws as fast as the mesh from a buffer object. Only the
//! attributes the list gave are arrays; the others take the current values of the context
//! when the list executes, which is what executing the original calls would do. After the
//! draw the current values are those the original calls would have left.
//!
//! **Who sees lists.** The names and lists live in the context's
//! [`ShareGroup`](crate::share::ShareGroup); the list
//! being compiled, `GL_LIST_BASE` and the nesting depth are per context ([`ListState`]).
//!
//! **Adding recording to a GL call.** Every GL call that section 5.4 does not list as
//! executed immediately starts with one line:
//!
//! ```ignore
//! pub fn rotate_f(&mut self, angle: f32, x: f32, y: f32, z: f32) {
//!     compiled!(self, move |c| c.rotate_f(angle, x, y, z));
//!     // ... the call as before
//! }
//! ```
//!
//! The closure gets owned copies: slices become `Vec`s (`let v = v.to_vec(); move |c|
//! c.light_fv(light, pname, &v)`), pixel data is copied with the unpack state of the moment
//! ([`Context::unpacked`]), since GL dereferences pointers when a call is compiled. The
//! macro records the closure and returns from the method; under `GL_COMPILE_AND_EXECUTE`
//! it runs the closure first, with recording off, so the line can go at the top of every
//! method, including those that delegate to other recorded methods (`glLightf` to
//! `glLightfv`): only the outermost call is compiled. Methods that return a value name it
//! as a third argument (`compiled!(self, f, Ok(()))`). A call that GL allows between
//! `glBegin` and `glEnd` uses `compiled_in_begin!` instead; any other call compiled inside a
//! primitive records `GL_INVALID_OPERATION` in the list, which is what executing it there
//! would raise. Commands GL executes immediately (`glGen*`, `glGet*`, `glIs*`, pointers,
//! client state, pixel store, buffer data, shader and program object calls, `glFinish`,
//! ...) get no line. Vertex attributes go through [`Context::compile_attrib`] instead, which
//! feeds the primitive being gathered.

use std::collections::HashMap;
use std::sync::Arc;

use crate::attribs::{
    ArraySource, ArraySpec, Arrays, AttribType, ClientArray, Pointer, PrimitiveMode,
};
use crate::context::Context;
use crate::error::GlError;
use crate::gl::{self, GLboolean, GLenum, GLint, GLsizei, GLuint};
use crate::texture::format::Pixels;
use crate::texture::PixelStore;
use tessera_glsl::uniform_state::limits::{MAX_TEXTURE_COORDS, MAX_VERTEX_ATTRIBS};

/// `GL_MAX_LIST_NESTING`: how deep `glCallList` may nest; a call beyond it is ignored.
pub const MAX_LIST_NESTING: u32 = 64;

const TEX_UNITS: usize = MAX_TEXTURE_COORDS as usize;
const GENERIC: usize = MAX_VERTEX_ATTRIBS as usize;

/// A compiled call: the same call, with owned arguments, on the executing context.
pub(crate) type Command = Arc<dyn Fn(&mut Context) + Send + Sync>;

/// Compiles the enclosing GL call into the display list being built, if there is one (see
/// the module documentation). `$call` is a closure `|c: &mut Context|` making the same call.
macro_rules! compiled {
    ($ctx:expr, $call:expr) => {
        compiled!($ctx, $call, ())
    };
    ($ctx:expr, $call:expr, $ret:expr) => {
        if $ctx.lists.compiling() {
            $ctx.compile_call($call, false);
            return $ret;
        }
    };
}

/// [`compiled!`] for the calls GL allows between `glBegin` and `glEnd` (`glMaterial`,
/// `glCallList`, `glCallLists`): inside a primitive being compiled they execute before its
/// draw, as the engine's own `glEnd` applies them to the whole primitive.
macro_rules! compiled_in_begin {
    ($ctx:expr, $call:expr) => {
        if $ctx.lists.compiling() {
            $ctx.compile_call($call, true);
            return;
        }
    };
}

pub(crate) use {compiled, compiled_in_begin};

/// One entry of a display list.
pub(crate) enum Node {
    /// A compiled call.
    Call(Command),
    /// An error GL raises when the list executes (a call compiled where it is not allowed,
    /// or a draw whose arrays could not be read when it was compiled).
    Error(GlError),
    /// A complete primitive, drawn from its arrays.
    Draw(Geometry),
    /// A `glBegin` the list leaves open (its `glEnd` is in another list or follows the
    /// call): replayed as the original calls.
    Open(Geometry),
}

/// A compiled display list.
#[derive(Default)]
pub(crate) struct DisplayList {
    nodes: Vec<Node>,
}

/// The display lists of a share group, by name.
#[derive(Default)]
pub(crate) struct ListStore {
    lists: HashMap<GLuint, Arc<DisplayList>>,
}

impl ListStore {
    /// The first of `range` consecutive unused names, or `None`.
    fn free_block(&self, range: u32) -> Option<GLuint> {
        let max = self.lists.keys().copied().max().unwrap_or(0);
        if let Some(first) = max
            .checked_add(1)
            .filter(|f| f.checked_add(range - 1).is_some())
        {
            return Some(first);
        }
        // The names above the largest are exhausted: look for a gap below it.
        let mut used: Vec<GLuint> = self.lists.keys().copied().collect();
        used.sort_unstable();
        let mut next = 1u32;
        for u in used {
            if u - next >= range {
                return Some(next);
            }
            next = u + 1;
        }
        None
    }
}

/// Per-context display-list state.
#[derive(Default)]
pub(crate) struct ListState {
    /// The list between `glNewList` and `glEndList` (boxed: a context that compiles
    /// nothing carries one pointer for it).
    building: Option<Box<Building>>,
    /// `GL_LIST_BASE`.
    pub(crate) base: GLuint,
    /// How deeply `glCallList`s nest now (for `GL_MAX_LIST_NESTING`).
    depth: u32,
    /// How many list executions and `GL_COMPILE_AND_EXECUTE` executions of a compiled call
    /// are running: the calls they make are not compiled again.
    executing: u32,
}

impl ListState {
    /// Whether calls are to be compiled: a list is open and not executing one of its calls.
    pub(crate) fn compiling(&self) -> bool {
        self.executing == 0 && self.building.is_some()
    }

    /// Whether calls are being compiled inside a `glBegin`/`glEnd` of the list.
    pub(crate) fn compiling_primitive(&self) -> bool {
        self.compiling()
            && self
                .building
                .as_ref()
                .is_some_and(|b| b.primitive.is_some())
    }
}

/// A list under construction.
struct Building {
    name: GLuint,
    execute: bool,
    nodes: Vec<Node>,
    /// A `glBegin` compiled into this list and not yet ended.
    primitive: Option<Primitive>,
}

/// Attribute slots of [`Context::compile_attrib`]: the vertex, the fixed-function
/// attributes, the texture coordinate sets, and the generic attributes (generic 0 inside a
/// primitive is a vertex too, outside it is the attribute's current value).
pub(crate) mod slot {
    use super::TEX_UNITS;
    pub const POSITION: usize = 0;
    pub const NORMAL: usize = 1;
    pub const COLOR: usize = 2;
    pub const SECONDARY: usize = 3;
    pub const FOG: usize = 4;
    pub const TEX: usize = 5;
    pub const GENERIC: usize = TEX + TEX_UNITS;
    pub const COUNT: usize = GENERIC + super::GENERIC;

    /// Components stored per vertex (the array sizes GL accepts for each).
    pub fn size(s: usize) -> usize {
        match s {
            NORMAL | SECONDARY => 3,
            FOG => 1,
            _ => 4,
        }
    }

    /// Texture coordinate set `unit` (below `MAX_TEXTURE_COORDS`).
    pub fn tex(unit: usize) -> usize {
        TEX + unit
    }

    /// Generic attribute `index` (below `MAX_VERTEX_ATTRIBS`).
    pub fn generic(index: usize) -> usize {
        GENERIC + index
    }
}

/// A primitive being compiled.
struct Primitive {
    mode: PrimitiveMode,
    count: usize,
    positions: Vec<f32>,
    /// The values given since `glBegin`, by slot.
    current: [Option<[f32; 4]>; slot::COUNT],
    /// The slots with a value, in the order they were first given.
    given: Vec<usize>,
    /// A column per slot given before some vertex: (slot, first vertex, values).
    columns: Vec<(usize, usize, Vec<f32>)>,
    column_of: [Option<usize>; slot::COUNT],
    /// Calls allowed inside the primitive (materials, nested lists) and deferred errors.
    before: Vec<Node>,
}

impl Primitive {
    fn new(mode: PrimitiveMode) -> Self {
        Self {
            mode,
            count: 0,
            positions: Vec::new(),
            current: [None; slot::COUNT],
            given: Vec::new(),
            columns: Vec::new(),
            column_of: [None; slot::COUNT],
            before: Vec::new(),
        }
    }

    fn attrib(&mut self, s: usize, v: [f32; 4]) {
        if self.current[s].replace(v).is_none() {
            self.given.push(s);
        }
    }

    /// A vertex at `position` with the values given so far.
    fn vertex(&mut self, position: [f32; 4]) -> Result<(), GlError> {
        let oom = |_| GlError::OutOfMemory;
        self.positions.try_reserve(4).map_err(oom)?;
        self.positions.extend_from_slice(&position);
        for &s in &self.given {
            let Some(v) = self.current[s] else { continue };
            let c = match self.column_of[s] {
                Some(c) => c,
                None => {
                    self.columns.push((s, self.count, Vec::new()));
                    self.column_of[s] = Some(self.columns.len() - 1);
                    self.columns.len() - 1
                }
            };
            let data = &mut self.columns[c].2;
            data.try_reserve(4).map_err(oom)?;
            data.extend_from_slice(&v[..slot::size(s)]);
        }
        self.count += 1;
        Ok(())
    }

    fn finish(self) -> Geometry {
        Geometry {
            mode: self.mode,
            count: self.count,
            positions: ClientArray::from_slice(&self.positions),
            columns: self
                .columns
                .into_iter()
                .map(|(s, first, data)| (s, first, ClientArray::from_slice(&data)))
                .collect(),
            last: self
                .given
                .iter()
                .filter_map(|&s| self.current[s].map(|v| (s, v)))
                .collect(),
            before: self.before,
        }
    }
}

/// A compiled primitive: positions and the attributes the list gave, one array each.
pub(crate) struct Geometry {
    mode: PrimitiveMode,
    count: usize,
    positions: ClientArray,
    /// (slot, first vertex with a value, values): vertices before the first take the
    /// current value of the executing context, as the original calls would.
    columns: Vec<(usize, usize, ClientArray)>,
    /// The value each given attribute has after the primitive.
    last: Vec<(usize, [f32; 4])>,
    before: Vec<Node>,
}

fn floats(a: &ClientArray) -> impl Iterator<Item = f32> + '_ {
    a.bytes()
        .chunks_exact(4)
        .map(|b| f32::from_ne_bytes([b[0], b[1], b[2], b[3]]))
}

fn float_array(size: usize, data: ClientArray) -> ArraySpec {
    ArraySpec {
        enabled: true,
        size: size as i32,
        ty: AttribType::Float,
        normalized: false,
        stride: 0,
        source: ArraySource::Client(data),
    }
}

/// Pixel data copied for a compiled texture upload (`Context::owned_pixels`).
pub(crate) enum OwnedPixels {
    None,
    U8(Vec<u8>),
    F32(Vec<f32>),
}

impl OwnedPixels {
    /// The copy as the upload calls take it.
    pub(crate) fn get(&self) -> Pixels<'_> {
        match self {
            OwnedPixels::None => Pixels::None,
            OwnedPixels::U8(b) => Pixels::U8(b),
            OwnedPixels::F32(f) => Pixels::F32(f),
        }
    }
}

impl Context {
    /// Records `call` into the list being built and, under `GL_COMPILE_AND_EXECUTE`,
    /// executes it (the calls it makes in turn are not compiled: the recorded call makes
    /// them again when the list executes). Inside a compiled primitive a call that GL does
    /// not allow there (`in_begin` false) becomes a deferred `GL_INVALID_OPERATION`.
    // Out of line: the recording lines sit at the top of every GL call, and only the
    // check of `ListState::compiling` belongs on their path.
    #[cold]
    #[inline(never)]
    pub(crate) fn compile_call<F>(&mut self, call: F, in_begin: bool)
    where
        F: Fn(&mut Context) + Send + Sync + 'static,
    {
        let call: Command = Arc::new(call);
        if self.compile_node(Node::Call(call.clone()), in_begin) {
            self.lists.executing += 1;
            call(self);
            self.lists.executing -= 1;
        }
    }

    /// Records an error that the compiled call raises when the list executes (for calls
    /// whose arguments are checked before their recording line); returns whether to execute.
    #[cold]
    #[inline(never)]
    pub(crate) fn compile_error(&mut self, e: GlError) -> bool {
        self.compile_node(Node::Error(e), true)
    }

    fn compile_node(&mut self, node: Node, in_begin: bool) -> bool {
        let Some(b) = self.lists.building.as_mut() else {
            return true;
        };
        match b.primitive.as_mut() {
            Some(p) if in_begin => p.before.push(node),
            Some(p) => p.before.push(Node::Error(GlError::InvalidOperation)),
            None => b.nodes.push(node),
        }
        b.execute
    }

    /// The recording line of the vertex-attribute calls (`slot` 0 is a vertex): inside a
    /// compiled primitive the value joins its arrays, outside it is compiled as the call.
    /// Returns whether the caller goes on to execute it.
    #[cold]
    #[inline(never)]
    pub(crate) fn compile_attrib(&mut self, s: usize, v: [f32; 4]) -> bool {
        let Some(b) = self.lists.building.as_mut() else {
            return true;
        };
        let execute = b.execute;
        match b.primitive.as_mut() {
            Some(p) if s == slot::POSITION || s == slot::GENERIC => {
                if let Err(e) = p.vertex(v) {
                    self.record(e);
                }
            }
            Some(p) => p.attrib(s, v),
            None => b
                .nodes
                .push(Node::Call(Arc::new(move |c| set_attrib(c, s, v)))),
        }
        execute
    }

    /// The recording line of `glBegin`; returns whether to execute.
    #[cold]
    #[inline(never)]
    pub(crate) fn compile_begin(&mut self, mode: GLenum) -> bool {
        let Some(b) = self.lists.building.as_mut() else {
            return true;
        };
        match (b.primitive.as_mut(), PrimitiveMode::from_gl(mode)) {
            (Some(p), _) => p.before.push(Node::Error(GlError::InvalidOperation)),
            (None, Some(m)) => b.primitive = Some(Primitive::new(m)),
            (None, None) => b.nodes.push(Node::Error(GlError::InvalidEnum)),
        }
        b.execute
    }

    /// The recording line of `glEnd`; returns whether to execute.
    #[cold]
    #[inline(never)]
    pub(crate) fn compile_end(&mut self) -> bool {
        let Some(b) = self.lists.building.as_mut() else {
            return true;
        };
        match b.primitive.take() {
            Some(p) => b.nodes.push(Node::Draw(p.finish())),
            // The matching glBegin may come from another list when this one executes.
            None => b.nodes.push(Node::Call(Arc::new(|c| c.end()))),
        }
        b.execute
    }

    /// The recording line of `glDrawArrays`; returns whether to execute. Arguments GL
    /// rejects are compiled as the call, which raises the error when the list executes.
    #[cold]
    #[inline(never)]
    pub(crate) fn compile_draw_arrays(
        &mut self,
        mode: GLenum,
        first: GLint,
        count: GLsizei,
    ) -> bool {
        match PrimitiveMode::from_gl(mode) {
            Some(m) if first >= 0 && count >= 0 => {
                self.compile_array_draw(m, first as u64..first as u64 + count as u64)
            }
            _ => {
                self.compile_call(move |c| c.draw_arrays(mode, first, count), false);
                false
            }
        }
    }

    /// The recording line of `glDrawElements` and `glDrawRangeElements` (`range`); the
    /// indices are read now, from the element buffer bound now, as is the rest.
    #[cold]
    #[inline(never)]
    pub(crate) fn compile_draw_elements(
        &mut self,
        mode: GLenum,
        range: Option<(GLuint, GLuint)>,
        count: GLsizei,
        ty: GLenum,
        indices: &Pointer,
    ) -> bool {
        let index_type = matches!(
            ty,
            gl::UNSIGNED_BYTE | gl::UNSIGNED_SHORT | gl::UNSIGNED_INT
        );
        let valid = PrimitiveMode::from_gl(mode)
            .filter(|_| count >= 0 && index_type && range.is_none_or(|(s, e)| e >= s));
        let Some(m) = valid else {
            let indices = indices.clone();
            self.compile_call(
                move |c| match range {
                    Some((s, e)) => c.draw_range_elements(mode, s, e, count, ty, &indices),
                    None => c.draw_elements(mode, count, ty, &indices),
                },
                false,
            );
            return false;
        };
        let mut list = Vec::new();
        match self.read_indices(count, ty, indices, &mut list) {
            Ok(()) => self.compile_array_draw(m, list.into_iter().map(u64::from)),
            Err(e) => self.compile_node(Node::Error(e), false),
        }
    }

    /// The recording line of the array draws: the vertices `indices` of the enabled arrays
    /// are read now, as GL dereferences arrays when a draw is compiled. Returns whether to
    /// execute.
    pub(crate) fn compile_array_draw(
        &mut self,
        mode: PrimitiveMode,
        indices: impl Iterator<Item = u64>,
    ) -> bool {
        let inside = self
            .lists
            .building
            .as_ref()
            .is_some_and(|b| b.primitive.is_some());
        if inside {
            return self.compile_node(Node::Error(GlError::InvalidOperation), false);
        }
        let node = match self.gather(mode, indices) {
            Ok(g) => Node::Draw(g),
            Err(e) => Node::Error(e),
        };
        self.compile_node(node, false)
    }

    /// The enabled arrays at `indices` as a primitive (section 2.8: each index is an
    /// `glArrayElement`; without a vertex or generic 0 array nothing is drawn).
    fn gather(
        &self,
        mode: PrimitiveMode,
        indices: impl Iterator<Item = u64>,
    ) -> Result<Geometry, GlError> {
        let mut p = Primitive::new(mode);
        let sources = self.enabled_arrays();
        let position = sources.iter().position(|(s, _)| *s == slot::POSITION);
        for i in indices {
            for (s, spec) in &sources {
                if *s != slot::POSITION {
                    p.attrib(*s, self.array_element_value(spec, i)?);
                }
            }
            if let Some(at) = position {
                p.vertex(self.array_element_value(sources[at].1, i)?)?;
            }
        }
        Ok(p.finish())
    }

    /// The enabled arrays by slot; generic array 0 takes precedence over the vertex array.
    pub(crate) fn enabled_arrays(&self) -> Vec<(usize, &ArraySpec)> {
        let a = &self.arrays;
        let mut out = Vec::new();
        let fixed = [
            (slot::NORMAL, &a.normal),
            (slot::COLOR, &a.color),
            (slot::SECONDARY, &a.secondary_color),
            (slot::FOG, &a.fog_coord),
        ];
        out.extend(fixed.into_iter().filter(|(_, s)| s.enabled));
        for (u, t) in a.tex_coord.iter().enumerate() {
            if t.enabled {
                out.push((slot::tex(u), t));
            }
        }
        for (i, g) in a.generic.iter().enumerate().skip(1) {
            if g.enabled {
                out.push((slot::generic(i), g));
            }
        }
        if a.generic[0].enabled {
            out.push((slot::POSITION, &a.generic[0]));
        } else if a.vertex.enabled {
            out.push((slot::POSITION, &a.vertex));
        }
        out
    }

    /// `f` with the pixel unpack state `store`, for a compiled upload (GL unpacks the data
    /// of a compiled call with the state of its compilation).
    pub(crate) fn unpacked(&mut self, store: PixelStore, f: impl FnOnce(&mut Context)) {
        let saved = std::mem::replace(&mut self.pixel_store, store);
        f(self);
        self.pixel_store = saved;
    }

    /// `glArrayElement` (section 2.8): element `i` of each enabled array as the attribute
    /// call, then a vertex if the vertex or generic 0 array is enabled. An element outside
    /// its array is `GL_INVALID_OPERATION` (C would read out of bounds), a negative `i`
    /// `GL_INVALID_VALUE`. Compiled with the array values read at compile time.
    pub fn array_element(&mut self, i: GLint) {
        let values = match u64::try_from(i) {
            Ok(i) => self
                .enabled_arrays()
                .into_iter()
                .map(|(s, spec)| Ok((s, self.array_element_value(spec, i)?)))
                .collect::<Result<Vec<_>, GlError>>(),
            Err(_) => Err(GlError::InvalidValue),
        };
        match values {
            Ok(values) => {
                for (s, v) in values {
                    set_attrib(self, s, v);
                }
            }
            Err(e) if self.lists.compiling() => {
                if self.compile_error(e) {
                    self.record(e);
                }
            }
            Err(e) => self.record(e),
        }
    }

    /// `glGenLists`: the first of `range` consecutive new names, each with an empty list;
    /// 0 when `range` is 0 or no such block is free. Executed immediately.
    pub fn gen_lists(&mut self, range: GLsizei) -> GLuint {
        if !self.check_outside_begin_end() {
            return 0;
        }
        if range < 0 {
            self.record(GlError::InvalidValue);
            return 0;
        }
        if range == 0 {
            return 0;
        }
        let mut store = self.share.lists();
        let Some(first) = store.free_block(range as u32) else {
            return 0;
        };
        for name in first..=first + (range as u32 - 1) {
            store.lists.insert(name, Arc::default());
        }
        first
    }

    /// `glNewList`: starts compiling list `list` in `mode` (`GL_COMPILE` or
    /// `GL_COMPILE_AND_EXECUTE`). The list replaces any list of that name at `glEndList`.
    pub fn new_list(&mut self, list: GLuint, mode: GLenum) {
        if !self.check_outside_begin_end() {
            return;
        }
        if list == 0 {
            return self.record(GlError::InvalidValue);
        }
        let execute = match mode {
            gl::COMPILE => false,
            gl::COMPILE_AND_EXECUTE => true,
            _ => return self.record(GlError::InvalidEnum),
        };
        if self.lists.building.is_some() {
            return self.record(GlError::InvalidOperation);
        }
        self.lists.building = Some(Box::new(Building {
            name: list,
            execute,
            nodes: Vec::new(),
            primitive: None,
        }));
    }

    /// `glEndList`: stores the list under its name. `GL_INVALID_OPERATION` without a
    /// `glNewList`, or between an executed `glBegin` and `glEnd`. A `glBegin` compiled into
    /// the list without its `glEnd` is kept open for the commands that follow the call.
    pub fn end_list(&mut self) {
        if !self.check_outside_begin_end() {
            return;
        }
        let Some(mut b) = self.lists.building.take() else {
            return self.record(GlError::InvalidOperation);
        };
        if let Some(p) = b.primitive.take() {
            b.nodes.push(Node::Open(p.finish()));
        }
        let list = Arc::new(DisplayList { nodes: b.nodes });
        self.share.lists().lists.insert(b.name, list);
    }

    /// `glCallList`: executes list `list`; an undefined list, or a call nested deeper than
    /// [`MAX_LIST_NESTING`], does nothing.
    pub fn call_list(&mut self, list: GLuint) {
        compiled_in_begin!(self, move |c| c.call_list(list));
        self.execute_list(list);
    }

    /// `glCallLists`: executes the lists `GL_LIST_BASE + lists[i]` for `i < n`, `lists`
    /// holding `n` values of type `ty` (`GL_BYTE` ... `GL_FLOAT`, `GL_2_BYTES` ...
    /// `GL_4_BYTES`, in native byte order except the `_BYTES` types, which are big-endian
    /// by definition). `GL_INVALID_VALUE` for a negative `n` or a slice shorter than `n`
    /// values; `GL_INVALID_ENUM` for another type.
    pub fn call_lists(&mut self, n: GLsizei, ty: GLenum, lists: &[u8]) {
        compiled_in_begin!(self, {
            let lists = lists.to_vec();
            move |c| c.call_lists(n, ty, &lists)
        });
        if n < 0 {
            return self.record(GlError::InvalidValue);
        }
        let size = match ty {
            gl::BYTE | gl::UNSIGNED_BYTE => 1,
            gl::SHORT | gl::UNSIGNED_SHORT | gl::TWO_BYTES => 2,
            gl::THREE_BYTES => 3,
            gl::INT | gl::UNSIGNED_INT | gl::FLOAT | gl::FOUR_BYTES => 4,
            _ => return self.record(GlError::InvalidEnum),
        };
        let Some(bytes) = lists.get(..n as usize * size) else {
            return self.record(GlError::InvalidValue);
        };
        let base = self.lists.base;
        for b in bytes.chunks_exact(size) {
            // Section 5.4: the offsets are signed for the signed types, and added to the
            // base in unsigned arithmetic (as Mesa does, so a negative offset wraps).
            let offset = match ty {
                gl::BYTE => b[0] as i8 as u32,
                gl::UNSIGNED_BYTE => b[0] as u32,
                gl::SHORT => i16::from_ne_bytes([b[0], b[1]]) as u32,
                gl::UNSIGNED_SHORT => u16::from_ne_bytes([b[0], b[1]]) as u32,
                gl::INT | gl::UNSIGNED_INT => u32::from_ne_bytes([b[0], b[1], b[2], b[3]]),
                gl::FLOAT => f32::from_ne_bytes([b[0], b[1], b[2], b[3]]) as i32 as u32,
                _ => b.iter().fold(0u32, |acc, &x| acc << 8 | x as u32),
            };
            self.execute_list(base.wrapping_add(offset));
        }
    }

    /// `glListBase`.
    pub fn list_base(&mut self, base: GLuint) {
        compiled!(self, move |c| c.list_base(base));
        if !self.check_outside_begin_end() {
            return;
        }
        self.lists.base = base;
    }

    /// `glDeleteLists`: deletes the lists `list .. list + range`; names without a list are
    /// skipped. A list that is executing finishes. Executed immediately.
    pub fn delete_lists(&mut self, list: GLuint, range: GLsizei) {
        if !self.check_outside_begin_end() {
            return;
        }
        if range < 0 {
            return self.record(GlError::InvalidValue);
        }
        let last = list as u64 + range as u64;
        let mut store = self.share.lists();
        if range as usize > store.lists.len() {
            store
                .lists
                .retain(|&n, _| !(list as u64..last).contains(&(n as u64)));
        } else {
            for n in list as u64..last.min(u32::MAX as u64 + 1) {
                store.lists.remove(&(n as u32));
            }
        }
    }

    /// `glIsList`: whether `list` names a display list (one from `glGenLists` counts, even
    /// before `glNewList`). Executed immediately.
    pub fn is_list(&mut self, list: GLuint) -> GLboolean {
        if !self.check_outside_begin_end() {
            return false;
        }
        self.share.lists().lists.contains_key(&list)
    }

    /// `GL_LIST_INDEX`, `GL_LIST_MODE`, `GL_LIST_BASE`, `GL_MAX_LIST_NESTING` for `glGet`.
    pub(crate) fn list_query(&self, pname: GLenum) -> Option<i64> {
        let b = self.lists.building.as_ref();
        Some(match pname {
            gl::LIST_INDEX => b.map_or(0, |b| b.name) as i64,
            gl::LIST_MODE => b.map_or(0, |b| match b.execute {
                false => gl::COMPILE,
                true => gl::COMPILE_AND_EXECUTE,
            }) as i64,
            gl::LIST_BASE => self.lists.base as i64,
            gl::MAX_LIST_NESTING => MAX_LIST_NESTING as i64,
            _ => return None,
        })
    }

    fn execute_list(&mut self, list: GLuint) {
        if self.lists.depth >= MAX_LIST_NESTING {
            return;
        }
        // Cloned out of the store so that the lock is not held while the list runs (it may
        // call, delete or redefine lists, and other contexts of the group may too).
        let Some(list) = self.share.lists().lists.get(&list).cloned() else {
            return;
        };
        self.lists.depth += 1;
        self.lists.executing += 1;
        for node in &list.nodes {
            self.execute_node(node);
        }
        self.lists.executing -= 1;
        self.lists.depth -= 1;
    }

    fn execute_node(&mut self, node: &Node) {
        match node {
            Node::Call(f) => f(self),
            Node::Error(e) => self.record(*e),
            Node::Draw(g) => self.draw_geometry(g),
            Node::Open(g) => self.replay_geometry(g),
        }
    }

    /// The value of attribute slot `s` in the current values.
    fn current_value(&self, s: usize) -> [f32; 4] {
        let c = &self.current;
        match s {
            slot::NORMAL => [c.normal[0], c.normal[1], c.normal[2], 1.0],
            slot::COLOR => c.color,
            slot::SECONDARY => c.secondary_color,
            slot::FOG => [c.fog_coord, 0.0, 0.0, 1.0],
            s if s >= slot::GENERIC => c.generic[s - slot::GENERIC],
            s if s >= slot::TEX => c.tex_coord[s - slot::TEX],
            _ => c.generic[0],
        }
    }

    /// A compiled primitive: one `glDrawArrays` from the list's arrays.
    fn draw_geometry(&mut self, g: &Geometry) {
        for n in &g.before {
            self.execute_node(n);
        }
        if g.count > 0 {
            let mut arrays = Arrays {
                vertex: float_array(4, g.positions.clone()),
                ..Arrays::default()
            };
            for (s, first, data) in &g.columns {
                let size = slot::size(*s);
                let data = if *first == 0 {
                    data.clone()
                } else {
                    // Vertices before the attribute was given take the current value.
                    let v = self.current_value(*s);
                    let prefix = (0..*first).flat_map(|_| v[..size].iter().copied());
                    ClientArray::from_slice(&prefix.chain(floats(data)).collect::<Vec<_>>())
                };
                let spec = match *s {
                    slot::NORMAL => &mut arrays.normal,
                    slot::COLOR => &mut arrays.color,
                    slot::SECONDARY => &mut arrays.secondary_color,
                    slot::FOG => &mut arrays.fog_coord,
                    s if s >= slot::GENERIC => &mut arrays.generic[s - slot::GENERIC],
                    s => &mut arrays.tex_coord[s - slot::TEX],
                };
                *spec = float_array(size, data);
            }
            let saved = std::mem::replace(&mut self.arrays, arrays);
            // The count was bounded by the memory of the list's arrays; clamp rather than
            // wrap should it not fit a GLsizei.
            self.draw_arrays(g.mode.to_gl(), 0, g.count.min(i32::MAX as usize) as i32);
            self.arrays = saved;
        }
        for &(s, v) in &g.last {
            set_attrib(self, s, v);
        }
    }

    /// A primitive the list left open: `glBegin` and the vertices as the original calls.
    fn replay_geometry(&mut self, g: &Geometry) {
        self.begin(g.mode.to_gl());
        for n in &g.before {
            self.execute_node(n);
        }
        let columns: Vec<(usize, usize, Vec<f32>)> = g
            .columns
            .iter()
            .map(|(s, first, d)| (*s, *first, floats(d).collect()))
            .collect();
        let positions: Vec<f32> = floats(&g.positions).collect();
        for (v, p) in positions.chunks_exact(4).enumerate() {
            for (s, first, data) in &columns {
                if v >= *first {
                    let n = slot::size(*s);
                    let mut value = [0.0, 0.0, 0.0, 1.0];
                    value[..n].copy_from_slice(&data[(v - first) * n..][..n]);
                    set_attrib(self, *s, value);
                }
            }
            self.vertex_4f(p[0], p[1], p[2], p[3]);
        }
        for &(s, v) in &g.last {
            set_attrib(self, s, v);
        }
    }
}

/// The call that gives attribute slot `s` the value `v` (slot 0: a vertex).
pub(crate) fn set_attrib(c: &mut Context, s: usize, v: [f32; 4]) {
    let [x, y, z, w] = v;
    match s {
        slot::POSITION => c.vertex_4f(x, y, z, w),
        slot::NORMAL => c.normal_3f(x, y, z),
        slot::COLOR => c.color_4f(x, y, z, w),
        slot::SECONDARY => c.secondary_color_3f(x, y, z),
        slot::FOG => c.fog_coord_f(x),
        s if s >= slot::GENERIC => c.vertex_attrib_4f((s - slot::GENERIC) as GLuint, x, y, z, w),
        s => c.multi_tex_coord_4f(gl::TEXTURE0 + (s - slot::TEX) as GLenum, x, y, z, w),
    }
}
