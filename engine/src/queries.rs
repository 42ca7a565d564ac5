//! Occlusion queries (`ARB_occlusion_query`, core in GL 1.5; GL 2.1 section 4.1.7):
//! `glGenQueries`, `glDeleteQueries`, `glIsQuery`, `glBeginQuery`/`glEndQuery` with
//! `GL_SAMPLES_PASSED`, `glGetQueryiv`, `glGetQueryObject{i,ui}v`.
//!
//! The count is the rasterizer's `DrawStats::fragments` of every draw between begin and
//! end: the fragments that passed the scissor, alpha, stencil and depth tests (with a test
//! disabled or its buffer absent counting as passed), whatever the colour and depth masks
//! say, which is GL's samples-passed rule for a single-sampled framebuffer. The rasterizer
//! counts those for every draw already, so a draw without an active query pays nothing
//! extra, and one with a query pays one addition. Draws complete before the call returns,
//! so a result is always available.
//!
//! As in Mesa, a name from `glGenQueries` becomes a query object at its first
//! `glBeginQuery`; `glIsQuery` is false before that.

use std::collections::HashMap;

use crate::context::Context;
use crate::error::GlError;
use crate::gl::{self, GLboolean, GLenum, GLint, GLsizei, GLuint};
use crate::lists::compiled;

/// `GL_QUERY_COUNTER_BITS`: the count is a 64-bit integer.
pub const QUERY_COUNTER_BITS: GLint = 64;

/// The query names and objects of a context.
#[derive(Debug)]
pub(crate) struct Queries {
    /// Every name in use: `Some(result)` once the name became an object by `glBeginQuery`.
    names: HashMap<GLuint, Option<u64>>,
    next_name: GLuint,
    /// The active `GL_SAMPLES_PASSED` query and its count so far.
    active: Option<(GLuint, u64)>,
}

impl Default for Queries {
    fn default() -> Self {
        Self {
            names: HashMap::new(),
            next_name: 1,
            active: None,
        }
    }
}

impl Queries {
    /// Adds a draw's passed fragments to the active query, if any.
    #[inline]
    pub fn count(&mut self, fragments: u64) {
        if let Some((_, n)) = &mut self.active {
            *n = n.saturating_add(fragments);
        }
    }
}

impl Context {
    /// `glGenQueries`.
    pub fn gen_queries(&mut self, n: GLsizei) -> Vec<GLuint> {
        if !self.check_outside_begin_end() {
            return Vec::new();
        }
        if n < 0 {
            self.record(GlError::InvalidValue);
            return Vec::new();
        }
        let q = &mut self.queries;
        let mut out = Vec::with_capacity(n as usize);
        for _ in 0..n {
            while q.next_name == 0 || q.names.contains_key(&q.next_name) {
                q.next_name = q.next_name.wrapping_add(1);
            }
            q.names.insert(q.next_name, None);
            out.push(q.next_name);
            q.next_name = q.next_name.wrapping_add(1);
        }
        out
    }

    /// `glDeleteQueries`: unknown names and 0 are ignored; deleting the active query ends
    /// it (its count is discarded with it).
    pub fn delete_queries(&mut self, ids: &[GLuint]) {
        if !self.check_outside_begin_end() {
            return;
        }
        let q = &mut self.queries;
        for id in ids {
            if q.active.is_some_and(|(a, _)| a == *id) {
                q.active = None;
            }
            q.names.remove(id);
        }
    }

    /// `glIsQuery`: whether `id` names a query object (one that has been begun).
    pub fn is_query(&mut self, id: GLuint) -> GLboolean {
        if !self.check_outside_begin_end() {
            return false;
        }
        matches!(self.queries.names.get(&id), Some(Some(_)))
    }

    /// `glBeginQuery(GL_SAMPLES_PASSED, id)`: `GL_INVALID_ENUM` for another target,
    /// `GL_INVALID_OPERATION` for id 0 or while a query is active.
    pub fn begin_query(&mut self, target: GLenum, id: GLuint) {
        compiled!(self, move |c| c.begin_query(target, id));
        if !self.check_outside_begin_end() {
            return;
        }
        if target != gl::SAMPLES_PASSED {
            return self.record(GlError::InvalidEnum);
        }
        if id == 0 || self.queries.active.is_some() {
            return self.record(GlError::InvalidOperation);
        }
        self.queries.names.insert(id, Some(0));
        self.queries.active = Some((id, 0));
    }

    /// `glEndQuery(GL_SAMPLES_PASSED)`: the count becomes the query's result.
    /// `GL_INVALID_OPERATION` when no query is active.
    pub fn end_query(&mut self, target: GLenum) {
        compiled!(self, move |c| c.end_query(target));
        if !self.check_outside_begin_end() {
            return;
        }
        if target != gl::SAMPLES_PASSED {
            return self.record(GlError::InvalidEnum);
        }
        match self.queries.active.take() {
            Some((id, n)) => {
                self.queries.names.insert(id, Some(n));
            }
            None => self.record(GlError::InvalidOperation),
        }
    }

    /// `glGetQueryiv(GL_SAMPLES_PASSED, pname)`: `GL_QUERY_COUNTER_BITS` or
    /// `GL_CURRENT_QUERY` (the active query's name, or 0); `None` on error.
    pub fn get_query_iv(&mut self, target: GLenum, pname: GLenum) -> Option<GLint> {
        if !self.check_outside_begin_end() {
            return None;
        }
        let r = match (target, pname) {
            (gl::SAMPLES_PASSED, gl::QUERY_COUNTER_BITS) => Ok(QUERY_COUNTER_BITS),
            (gl::SAMPLES_PASSED, gl::CURRENT_QUERY) => Ok(self
                .queries
                .active
                .map_or(0, |(id, _)| id.min(GLint::MAX as GLuint) as GLint)),
            _ => Err(GlError::InvalidEnum),
        };
        r.map_err(|e| self.record(e)).ok()
    }

    /// `glGetQueryObjectuiv`: `GL_QUERY_RESULT` (saturated to the type) or
    /// `GL_QUERY_RESULT_AVAILABLE` (always true: draws finish before they return).
    /// `GL_INVALID_OPERATION` for a name that is not a query object or is active.
    pub fn get_query_object_uiv(&mut self, id: GLuint, pname: GLenum) -> Option<GLuint> {
        self.query_result(id, pname)
            .map(|v| v.min(u64::from(GLuint::MAX)) as GLuint)
    }

    /// `glGetQueryObjectiv`, as [`Context::get_query_object_uiv`] with the result
    /// saturated to `GLint`.
    pub fn get_query_object_iv(&mut self, id: GLuint, pname: GLenum) -> Option<GLint> {
        self.query_result(id, pname)
            .map(|v| v.min(GLint::MAX as u64) as GLint)
    }

    fn query_result(&mut self, id: GLuint, pname: GLenum) -> Option<u64> {
        if !self.check_outside_begin_end() {
            return None;
        }
        let r = match self.queries.names.get(&id) {
            Some(Some(_)) if self.queries.active.is_some_and(|(a, _)| a == id) => {
                Err(GlError::InvalidOperation)
            }
            Some(Some(result)) => match pname {
                gl::QUERY_RESULT => Ok(*result),
                gl::QUERY_RESULT_AVAILABLE => Ok(1),
                _ => Err(GlError::InvalidEnum),
            },
            _ => Err(GlError::InvalidOperation),
        };
        r.map_err(|e| self.record(e)).ok()
    }
}
