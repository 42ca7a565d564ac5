//! Draw preparation: everything a draw call does before vertices are fetched and kernels run.
//! It selects the executable (the current program's, with its generated fixed-function
//! stage for the current state, or the fixed-function program for program 0), links it on
//! first use of a new fixed-function key, brings its uniform block up to date (user
//! uniforms copied to a variant, stale built-in state rewritten), and applies the draw-time
//! validation of GL 2.1 section 2.15.4.

use crate::context::Context;
use crate::derived::StateView;
use crate::error::GlError;
use crate::fixed::{FixedKey, Missing};
use crate::objects::build_executable;
use crate::pack::Executable;
use crate::uniforms::sampler_conflict;

impl Context {
    /// Prepares the current program for a draw. Errors are also recorded: drawing inside
    /// `glBegin`/`glEnd`, a generated fixed-function stage that fails to build (a generator
    /// or front-end bug; for program 0 the log is kept, see [`Context::fixed_function_log`]),
    /// and two samplers of different types on one texture unit are `GL_INVALID_OPERATION`.
    pub fn prepare_draw(&mut self) -> Result<(), GlError> {
        let r = self.try_prepare_draw();
        if let Err(e) = r {
            self.record(e);
        }
        r
    }

    fn try_prepare_draw(&mut self) -> Result<(), GlError> {
        if self.immediate.is_some() {
            return Err(GlError::InvalidOperation);
        }
        let cur = self.objects.current;
        let key = match self
            .objects
            .programs
            .get(&cur)
            .and_then(|p| p.linked.as_ref())
        {
            Some(l) => self.fixed_key(l.missing),
            None => self.fixed_key(Missing {
                vertex: true,
                fragment: true,
            }),
        };
        let Context {
            objects,
            transform,
            lighting,
            fog,
            raster,
            textures,
            gens,
            fixed,
            ..
        } = self;
        let exe: &mut Executable = if cur == 0 {
            let entry = fixed.programs.entry(key.clone()).or_insert_with(|| {
                build_executable(
                    &[],
                    &key,
                    &[],
                    Missing {
                        vertex: true,
                        fragment: true,
                    },
                )
            });
            fixed.current = Some(key);
            entry.as_mut().map_err(|_| GlError::InvalidOperation)?
        } else {
            let linked = objects
                .programs
                .get_mut(&cur)
                .and_then(|p| p.linked.as_mut())
                .ok_or(GlError::InvalidOperation)?;
            linked.select(&key).map_err(|_| GlError::InvalidOperation)?
        };
        let mut view = StateView {
            transform,
            lighting,
            fog,
            raster,
            units: &textures.fixed,
            gens,
        };
        exe.pack(&mut view);
        if sampler_conflict(exe).is_some() {
            return Err(GlError::InvalidOperation);
        }
        Ok(())
    }

    /// The executable the last successful [`Context::prepare_draw`] selected for the current
    /// program (`None` before any, or after its program was deleted).
    pub fn current_executable(&self) -> Option<&Executable> {
        let cur = self.objects.current;
        if cur == 0 {
            let key = self.fixed.current.as_ref()?;
            return self.fixed.programs.get(key)?.as_ref().ok();
        }
        Some(self.objects.programs.get(&cur)?.linked.as_ref()?.current())
    }

    /// The build log of program 0's fixed-function program for `key`, if building it failed
    /// (the log of a generator or front-end bug; applications never cause one).
    pub fn fixed_function_log(&self, key: &FixedKey) -> Option<&str> {
        match self.fixed.programs.get(key)? {
            Err(log) => Some(log),
            Ok(_) => None,
        }
    }
}
