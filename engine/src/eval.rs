//! Evaluators (OpenGL 2.1 section 5.1): `glMap1`/`glMap2`, `glGetMap`, `glMapGrid`,
//! `glEvalCoord`, `glEvalPoint`, `glEvalMesh`, the nine map enables of each dimension and
//! `GL_AUTO_NORMAL`.
//!
//! **Evaluation.** A map is a Bézier curve or patch over its domain; it is evaluated by de
//! Casteljau's construction in f64 (stable for all 30 orders, and it gives the partial
//! derivatives `GL_AUTO_NORMAL` needs from its last level). An evaluated vertex goes through
//! immediate mode — `glColor`, `glNormal`, `glTexCoord` with the evaluated values, then
//! `glVertex` — so it draws, is selected and is fed back like any vertex; afterwards the
//! current colour, normal and texture coordinate are put back, because evaluated values do
//! not update the current values (section 5.1). `glEvalMesh` is the `glBegin`/`glEnd` loop
//! the specification gives for it.
//!
//! **Deviations.** There is no colour-index mode, so `GL_MAP*_INDEX` maps are stored and
//! queried but produce nothing. `glEvalCoord` and `glEvalPoint` between a `glBegin` and
//! `glEnd` that are being compiled into a display list are evaluated when compiled (the
//! list gathers the primitive's vertices), not when the list executes; outside a primitive
//! they and `glEvalMesh` are compiled as calls and evaluate at execution, as GL says.

use crate::context::Context;
use crate::error::GlError;
use crate::gl::{self, GLdouble, GLenum, GLfloat, GLint};
use crate::lists::compiled;

/// `GL_MAX_EVAL_ORDER`.
pub const MAX_EVAL_ORDER: usize = 30;

/// The map kinds in the order of their enumerants (`GL_MAP1_COLOR_4` + index).
const COLOR_4: usize = 0;
const NORMAL: usize = 2;
const TEXTURE_COORD_1: usize = 3;
const VERTEX_3: usize = 7;
const VERTEX_4: usize = 8;
const KINDS: usize = 9;
/// Values per control point of each kind.
const DIMS: [usize; KINDS] = [4, 1, 3, 1, 2, 3, 4, 3, 4];

/// The initial control point of each kind (table 6.35: order 1 maps of these values).
fn initial(kind: usize) -> Vec<f64> {
    match kind {
        COLOR_4 => vec![1.0, 1.0, 1.0, 1.0],
        1 => vec![1.0],
        NORMAL => vec![0.0, 0.0, 1.0],
        VERTEX_3 => vec![0.0, 0.0, 0.0],
        _ => [0.0, 0.0, 0.0, 1.0][4 - DIMS[kind]..].to_vec(),
    }
}

/// A one-dimensional map: `order` control points of its kind's size.
#[derive(Clone, Debug)]
struct Map1 {
    order: usize,
    domain: [f64; 2],
    points: Vec<f64>,
}

/// A two-dimensional map: control point (i, j) at `(i * order[1] + j) * dim`.
#[derive(Clone, Debug)]
struct Map2 {
    order: [usize; 2],
    domain: [f64; 4],
    points: Vec<f64>,
}

/// The evaluator state of a context.
#[derive(Clone, Debug)]
pub(crate) struct EvalState {
    map1: Vec<Map1>,
    map2: Vec<Map2>,
    enabled1: [bool; KINDS],
    enabled2: [bool; KINDS],
    auto_normal: bool,
    /// `glMapGrid1`: segments and domain.
    grid1: (GLint, [f64; 2]),
    /// `glMapGrid2`: segments in u and v, domain u1, u2, v1, v2.
    grid2: ([GLint; 2], [f64; 4]),
}

impl Default for EvalState {
    fn default() -> Self {
        Self {
            map1: (0..KINDS)
                .map(|k| Map1 {
                    order: 1,
                    domain: [0.0, 1.0],
                    points: initial(k),
                })
                .collect(),
            map2: (0..KINDS)
                .map(|k| Map2 {
                    order: [1, 1],
                    domain: [0.0, 1.0, 0.0, 1.0],
                    points: initial(k),
                })
                .collect(),
            enabled1: [false; KINDS],
            enabled2: [false; KINDS],
            auto_normal: false,
            grid1: (1, [0.0, 1.0]),
            grid2: ([1, 1], [0.0, 1.0, 0.0, 1.0]),
        }
    }
}

fn kind_of(base: GLenum, target: GLenum) -> Option<usize> {
    let k = target.wrapping_sub(base) as usize;
    (k < KINDS).then_some(k)
}

impl EvalState {
    /// The enable of `cap`, if it is one of the evaluator capabilities.
    pub fn capability(&self, cap: GLenum) -> Option<bool> {
        if cap == gl::AUTO_NORMAL {
            return Some(self.auto_normal);
        }
        kind_of(gl::MAP1_COLOR_4, cap)
            .map(|k| self.enabled1[k])
            .or_else(|| kind_of(gl::MAP2_COLOR_4, cap).map(|k| self.enabled2[k]))
    }

    /// Sets `cap` if it is an evaluator capability; returns whether it was.
    pub fn set_capability(&mut self, cap: GLenum, on: bool) -> bool {
        if cap == gl::AUTO_NORMAL {
            self.auto_normal = on;
        } else if let Some(k) = kind_of(gl::MAP1_COLOR_4, cap) {
            self.enabled1[k] = on;
        } else if let Some(k) = kind_of(gl::MAP2_COLOR_4, cap) {
            self.enabled2[k] = on;
        } else {
            return false;
        }
        true
    }
}

/// De Casteljau's construction over `n` control points of `dim` values (`points[i * dim..]`)
/// at parameter `t`: the point and its derivative with respect to `t`.
fn casteljau(points: &[f64], n: usize, dim: usize, t: f64) -> ([f64; 4], [f64; 4]) {
    let mut work: Vec<f64> = points[..n * dim].to_vec();
    let mut d = [0.0; 4];
    for level in (1..n).rev() {
        if level == 1 {
            for c in 0..dim {
                d[c] = (work[dim + c] - work[c]) * (n - 1) as f64;
            }
        }
        for i in 0..level {
            for c in 0..dim {
                let (a, b) = (work[i * dim + c], work[(i + 1) * dim + c]);
                work[i * dim + c] = a + t * (b - a);
            }
        }
    }
    let mut p = [0.0; 4];
    p[..dim].copy_from_slice(&work[..dim]);
    (p, d)
}

impl Map1 {
    fn eval(&self, dim: usize, u: f64) -> [f64; 4] {
        let t = (u - self.domain[0]) / (self.domain[1] - self.domain[0]);
        casteljau(&self.points, self.order, dim, t).0
    }
}

impl Map2 {
    /// The point at (u, v) and its partial derivatives in u and v.
    fn eval(&self, dim: usize, u: f64, v: f64) -> [[f64; 4]; 3] {
        let [u1, u2, v1, v2] = self.domain;
        let (s, t) = ((u - u1) / (u2 - u1), (v - v1) / (v2 - v1));
        let [nu, nv] = self.order;
        // Each row i (fixed u index) evaluated in v, then the column of results in u.
        let mut rows = Vec::with_capacity(nu * dim);
        let mut rows_dv = Vec::with_capacity(nu * dim);
        for i in 0..nu {
            let (p, d) = casteljau(&self.points[i * nv * dim..], nv, dim, t);
            rows.extend_from_slice(&p[..dim]);
            rows_dv.extend_from_slice(&d[..dim]);
        }
        let (p, dps) = casteljau(&rows, nu, dim, s);
        let (dpt, _) = casteljau(&rows_dv, nu, dim, s);
        // Chain rule: d/du = d/ds / (u2 - u1).
        let du = dps.map(|x| x / (u2 - u1));
        let dv = dpt.map(|x| x / (v2 - v1));
        [p, du, dv]
    }
}

/// What `GL_EVAL_BIT` saves: the enables and the grids (the maps are not in the group).
#[derive(Clone, Debug)]
pub(crate) struct EvalGroup {
    enabled1: [bool; KINDS],
    enabled2: [bool; KINDS],
    auto_normal: bool,
    grid1: (GLint, [f64; 2]),
    grid2: ([GLint; 2], [f64; 4]),
}

impl EvalState {
    /// The `GL_EVAL_BIT` group of this state.
    pub fn group(&self) -> EvalGroup {
        EvalGroup {
            enabled1: self.enabled1,
            enabled2: self.enabled2,
            auto_normal: self.auto_normal,
            grid1: self.grid1,
            grid2: self.grid2,
        }
    }

    /// Restores a `GL_EVAL_BIT` group.
    pub fn restore_group(&mut self, g: &EvalGroup) {
        self.enabled1 = g.enabled1;
        self.enabled2 = g.enabled2;
        self.auto_normal = g.auto_normal;
        self.grid1 = g.grid1;
        self.grid2 = g.grid2;
    }
}

/// `glEvalMesh`'s modes.
#[derive(Clone, Copy, PartialEq, Eq)]
enum MeshMode {
    Point,
    Line,
    Fill,
}

impl Context {
    /// `glMap1f`: `order` control points of `target`'s size, `stride` floats apart in
    /// `points`, over the domain [`u1`, `u2`]. `GL_INVALID_ENUM` for an unknown target;
    /// `GL_INVALID_VALUE` when `u1 == u2`, the order is outside 1..=`GL_MAX_EVAL_ORDER`, the
    /// stride is below the point size or `points` is too short; `GL_INVALID_OPERATION`
    /// inside `glBegin`/`glEnd` or when the active texture unit is not 0.
    pub fn map_1f(
        &mut self,
        target: GLenum,
        u1: GLfloat,
        u2: GLfloat,
        stride: GLint,
        order: GLint,
        points: &[GLfloat],
    ) {
        let p: Vec<f64> = points.iter().map(|&x| f64::from(x)).collect();
        self.map_1d(target, f64::from(u1), f64::from(u2), stride, order, &p);
    }

    /// `glMap1d`: as [`Context::map_1f`].
    pub fn map_1d(
        &mut self,
        target: GLenum,
        u1: GLdouble,
        u2: GLdouble,
        stride: GLint,
        order: GLint,
        points: &[GLdouble],
    ) {
        let p = points.to_vec();
        compiled!(self, move |c| c.map_1d(target, u1, u2, stride, order, &p));
        if let Err(e) = self.try_map1(target, [u1, u2], stride, order, points) {
            self.record(e);
        }
    }

    fn map_checks(&self) -> Result<(), GlError> {
        if self.in_begin_end() || self.textures.active_unit() != 0 {
            return Err(GlError::InvalidOperation);
        }
        Ok(())
    }

    fn try_map1(
        &mut self,
        target: GLenum,
        domain: [f64; 2],
        stride: GLint,
        order: GLint,
        points: &[f64],
    ) -> Result<(), GlError> {
        let k = kind_of(gl::MAP1_COLOR_4, target).ok_or(GlError::InvalidEnum)?;
        self.map_checks()?;
        let dim = DIMS[k];
        let order = order_and_stride(order, stride, dim)?;
        let stride = stride as usize;
        if domain[0] == domain[1] {
            return Err(GlError::InvalidValue);
        }
        let mut pts = Vec::with_capacity(order * dim);
        for i in 0..order {
            let src = points
                .get(i * stride..i * stride + dim)
                .ok_or(GlError::InvalidValue)?;
            pts.extend_from_slice(src);
        }
        self.eval.map1[k] = Map1 {
            order,
            domain,
            points: pts,
        };
        Ok(())
    }

    /// `glMap2f`: `uorder` x `vorder` control points, point (i, j) at
    /// `points[i * ustride + j * vstride..]`, over [`u1`, `u2`] x [`v1`, `v2`]. Errors as
    /// [`Context::map_1f`] for each direction.
    #[allow(clippy::too_many_arguments)] // GL's signature
    pub fn map_2f(
        &mut self,
        target: GLenum,
        u1: GLfloat,
        u2: GLfloat,
        ustride: GLint,
        uorder: GLint,
        v1: GLfloat,
        v2: GLfloat,
        vstride: GLint,
        vorder: GLint,
        points: &[GLfloat],
    ) {
        let p: Vec<f64> = points.iter().map(|&x| f64::from(x)).collect();
        let (u1, u2, v1, v2) = (f64::from(u1), f64::from(u2), f64::from(v1), f64::from(v2));
        self.map_2d(target, u1, u2, ustride, uorder, v1, v2, vstride, vorder, &p);
    }

    /// `glMap2d`: as [`Context::map_2f`].
    #[allow(clippy::too_many_arguments)] // GL's signature
    pub fn map_2d(
        &mut self,
        target: GLenum,
        u1: GLdouble,
        u2: GLdouble,
        ustride: GLint,
        uorder: GLint,
        v1: GLdouble,
        v2: GLdouble,
        vstride: GLint,
        vorder: GLint,
        points: &[GLdouble],
    ) {
        let p = points.to_vec();
        compiled!(self, move |c| c.map_2d(
            target, u1, u2, ustride, uorder, v1, v2, vstride, vorder, &p
        ));
        let r = self.try_map2(
            target,
            [u1, u2, v1, v2],
            [ustride, vstride],
            [uorder, vorder],
            points,
        );
        if let Err(e) = r {
            self.record(e);
        }
    }

    fn try_map2(
        &mut self,
        target: GLenum,
        domain: [f64; 4],
        stride: [GLint; 2],
        order: [GLint; 2],
        points: &[f64],
    ) -> Result<(), GlError> {
        let k = kind_of(gl::MAP2_COLOR_4, target).ok_or(GlError::InvalidEnum)?;
        self.map_checks()?;
        let dim = DIMS[k];
        let nu = order_and_stride(order[0], stride[0], dim)?;
        let nv = order_and_stride(order[1], stride[1], dim)?;
        if domain[0] == domain[1] || domain[2] == domain[3] {
            return Err(GlError::InvalidValue);
        }
        let (su, sv) = (stride[0] as usize, stride[1] as usize);
        let mut pts = Vec::with_capacity(nu * nv * dim);
        for i in 0..nu {
            for j in 0..nv {
                let at = i * su + j * sv;
                let src = points.get(at..at + dim).ok_or(GlError::InvalidValue)?;
                pts.extend_from_slice(src);
            }
        }
        self.eval.map2[k] = Map2 {
            order: [nu, nv],
            domain,
            points: pts,
        };
        Ok(())
    }

    /// `glGetMapdv`: `GL_COEFF` (the control points, u-major), `GL_ORDER` (1 or 2 values)
    /// or `GL_DOMAIN` (2 or 4 values) of map `target`, written to the start of `out`.
    /// `GL_INVALID_ENUM` for an unknown target or query, `GL_INVALID_VALUE` when `out` is
    /// too short, `GL_INVALID_OPERATION` inside `glBegin`/`glEnd` or when the active texture
    /// unit is not 0.
    pub fn get_map_dv(&mut self, target: GLenum, query: GLenum, out: &mut [GLdouble]) {
        if let Some(v) = self.map_values(target, query) {
            if out.len() < v.len() {
                return self.record(GlError::InvalidValue);
            }
            out[..v.len()].copy_from_slice(&v);
        }
    }

    /// `glGetMapfv`: as [`Context::get_map_dv`].
    pub fn get_map_fv(&mut self, target: GLenum, query: GLenum, out: &mut [GLfloat]) {
        if let Some(v) = self.map_values(target, query) {
            if out.len() < v.len() {
                return self.record(GlError::InvalidValue);
            }
            for (o, x) in out.iter_mut().zip(&v) {
                *o = *x as f32;
            }
        }
    }

    /// `glGetMapiv`: as [`Context::get_map_dv`], coefficients and domains rounded to the
    /// nearest integer.
    pub fn get_map_iv(&mut self, target: GLenum, query: GLenum, out: &mut [GLint]) {
        if let Some(v) = self.map_values(target, query) {
            if out.len() < v.len() {
                return self.record(GlError::InvalidValue);
            }
            for (o, x) in out.iter_mut().zip(&v) {
                *o = x
                    .round()
                    .clamp(f64::from(GLint::MIN), f64::from(GLint::MAX))
                    as GLint;
            }
        }
    }

    fn map_values(&mut self, target: GLenum, query: GLenum) -> Option<Vec<f64>> {
        let r = self.try_map_values(target, query);
        r.map_err(|e| self.record(e)).ok()
    }

    fn try_map_values(&self, target: GLenum, query: GLenum) -> Result<Vec<f64>, GlError> {
        let e = &self.eval;
        let (k1, k2) = (
            kind_of(gl::MAP1_COLOR_4, target),
            kind_of(gl::MAP2_COLOR_4, target),
        );
        if k1.is_none() && k2.is_none() {
            return Err(GlError::InvalidEnum);
        }
        if !matches!(query, gl::COEFF | gl::ORDER | gl::DOMAIN) {
            return Err(GlError::InvalidEnum);
        }
        self.map_checks()?;
        Ok(match (k1, k2, query) {
            (Some(k), _, gl::COEFF) => e.map1[k].points.clone(),
            (Some(k), _, gl::ORDER) => vec![e.map1[k].order as f64],
            (Some(k), _, _) => e.map1[k].domain.to_vec(),
            (_, Some(k), gl::COEFF) => e.map2[k].points.clone(),
            (_, Some(k), gl::ORDER) => e.map2[k].order.iter().map(|&o| o as f64).collect(),
            (_, Some(k), _) => e.map2[k].domain.to_vec(),
            (None, None, _) => return Err(GlError::InvalidEnum),
        })
    }

    /// `glMapGrid1f`: `un` segments over [`u1`, `u2`]; `GL_INVALID_VALUE` when `un <= 0`,
    /// `GL_INVALID_OPERATION` inside `glBegin`/`glEnd`.
    pub fn map_grid_1f(&mut self, un: GLint, u1: GLfloat, u2: GLfloat) {
        self.map_grid_1d(un, f64::from(u1), f64::from(u2));
    }

    /// `glMapGrid1d`: as [`Context::map_grid_1f`].
    pub fn map_grid_1d(&mut self, un: GLint, u1: GLdouble, u2: GLdouble) {
        compiled!(self, move |c| c.map_grid_1d(un, u1, u2));
        if !self.check_outside_begin_end() {
            return;
        }
        if un <= 0 {
            return self.record(GlError::InvalidValue);
        }
        self.eval.grid1 = (un, [u1, u2]);
    }

    /// `glMapGrid2f`: `un` x `vn` segments over [`u1`, `u2`] x [`v1`, `v2`]; errors as
    /// [`Context::map_grid_1f`].
    pub fn map_grid_2f(
        &mut self,
        un: GLint,
        u1: GLfloat,
        u2: GLfloat,
        vn: GLint,
        v1: GLfloat,
        v2: GLfloat,
    ) {
        let f = f64::from;
        self.map_grid_2d(un, f(u1), f(u2), vn, f(v1), f(v2));
    }

    /// `glMapGrid2d`: as [`Context::map_grid_2f`].
    pub fn map_grid_2d(
        &mut self,
        un: GLint,
        u1: GLdouble,
        u2: GLdouble,
        vn: GLint,
        v1: GLdouble,
        v2: GLdouble,
    ) {
        compiled!(self, move |c| c.map_grid_2d(un, u1, u2, vn, v1, v2));
        if !self.check_outside_begin_end() {
            return;
        }
        if un <= 0 || vn <= 0 {
            return self.record(GlError::InvalidValue);
        }
        self.eval.grid2 = ([un, vn], [u1, u2, v1, v2]);
    }

    /// `glEvalCoord1f`.
    pub fn eval_coord_1f(&mut self, u: GLfloat) {
        self.eval_coord_1d(f64::from(u));
    }

    /// `glEvalCoord1fv`.
    pub fn eval_coord_1fv(&mut self, u: &[GLfloat; 1]) {
        self.eval_coord_1d(f64::from(u[0]));
    }

    /// `glEvalCoord1dv`.
    pub fn eval_coord_1dv(&mut self, u: &[GLdouble; 1]) {
        self.eval_coord_1d(u[0]);
    }

    /// `glEvalCoord1d`: evaluates the enabled one-dimensional maps at `u`; with
    /// `GL_MAP1_VERTEX_4` or `_3` enabled this is a vertex with the evaluated colour,
    /// normal and texture coordinate (the current ones where no map is enabled), which
    /// leaves the current values as they were. Nothing happens without a vertex map.
    pub fn eval_coord_1d(&mut self, u: GLdouble) {
        if !self.lists.compiling_primitive() {
            compiled!(self, move |c| c.eval_coord_1d(u));
        }
        self.eval_1(u);
    }

    /// `glEvalCoord2f`.
    pub fn eval_coord_2f(&mut self, u: GLfloat, v: GLfloat) {
        self.eval_coord_2d(f64::from(u), f64::from(v));
    }

    /// `glEvalCoord2fv`.
    pub fn eval_coord_2fv(&mut self, uv: &[GLfloat; 2]) {
        self.eval_coord_2d(f64::from(uv[0]), f64::from(uv[1]));
    }

    /// `glEvalCoord2dv`.
    pub fn eval_coord_2dv(&mut self, uv: &[GLdouble; 2]) {
        self.eval_coord_2d(uv[0], uv[1]);
    }

    /// `glEvalCoord2d`: as [`Context::eval_coord_1d`] for the two-dimensional maps; with
    /// `GL_AUTO_NORMAL` enabled the normal is the normalised cross product of the vertex
    /// map's partial derivatives (and `GL_MAP2_NORMAL` is not used).
    pub fn eval_coord_2d(&mut self, u: GLdouble, v: GLdouble) {
        if !self.lists.compiling_primitive() {
            compiled!(self, move |c| c.eval_coord_2d(u, v));
        }
        self.eval_2(u, v);
    }

    /// `glEvalPoint1`: `glEvalCoord1` at grid point `i` of `glMapGrid1`.
    pub fn eval_point_1(&mut self, i: GLint) {
        if !self.lists.compiling_primitive() {
            compiled!(self, move |c| c.eval_point_1(i));
        }
        let (n, [u1, u2]) = self.eval.grid1;
        self.eval_1(grid(i, n, u1, u2));
    }

    /// `glEvalPoint2`: `glEvalCoord2` at grid point (`i`, `j`) of `glMapGrid2`.
    pub fn eval_point_2(&mut self, i: GLint, j: GLint) {
        if !self.lists.compiling_primitive() {
            compiled!(self, move |c| c.eval_point_2(i, j));
        }
        let ([nu, nv], [u1, u2, v1, v2]) = self.eval.grid2;
        self.eval_2(grid(i, nu, u1, u2), grid(j, nv, v1, v2));
    }

    /// `glEvalMesh1`: `GL_POINT` (points) or `GL_LINE` (a line strip) through grid points
    /// `i1..=i2`. `GL_INVALID_ENUM` for another mode, `GL_INVALID_OPERATION` inside
    /// `glBegin`/`glEnd`.
    pub fn eval_mesh_1(&mut self, mode: GLenum, i1: GLint, i2: GLint) {
        compiled!(self, move |c| c.eval_mesh_1(mode, i1, i2));
        if !self.check_outside_begin_end() {
            return;
        }
        let prim = match mode {
            gl::POINT => gl::POINTS,
            gl::LINE => gl::LINE_STRIP,
            _ => return self.record(GlError::InvalidEnum),
        };
        let (n, [u1, u2]) = self.eval.grid1;
        self.begin(prim);
        for i in i1..=i2 {
            self.eval_1(grid(i, n, u1, u2));
        }
        self.end();
    }

    /// `glEvalMesh2`: `GL_POINT`, `GL_LINE` (line strips along both grid directions) or
    /// `GL_FILL` (one quad strip per grid row) over grid points `i1..=i2` x `j1..=j2`, in
    /// the order of the specification's equivalent loops. Errors as
    /// [`Context::eval_mesh_1`].
    pub fn eval_mesh_2(&mut self, mode: GLenum, i1: GLint, i2: GLint, j1: GLint, j2: GLint) {
        compiled!(self, move |c| c.eval_mesh_2(mode, i1, i2, j1, j2));
        if !self.check_outside_begin_end() {
            return;
        }
        let mode = match mode {
            gl::POINT => MeshMode::Point,
            gl::LINE => MeshMode::Line,
            gl::FILL => MeshMode::Fill,
            _ => return self.record(GlError::InvalidEnum),
        };
        let ([nu, nv], [u1, u2, v1, v2]) = self.eval.grid2;
        let u = |i: GLint| grid(i, nu, u1, u2);
        let v = |j: GLint| grid(j, nv, v1, v2);
        match mode {
            MeshMode::Point => {
                self.begin(gl::POINTS);
                for j in j1..=j2 {
                    for i in i1..=i2 {
                        self.eval_2(u(i), v(j));
                    }
                }
                self.end();
            }
            MeshMode::Line => {
                for j in j1..=j2 {
                    self.begin(gl::LINE_STRIP);
                    for i in i1..=i2 {
                        self.eval_2(u(i), v(j));
                    }
                    self.end();
                }
                for i in i1..=i2 {
                    self.begin(gl::LINE_STRIP);
                    for j in j1..=j2 {
                        self.eval_2(u(i), v(j));
                    }
                    self.end();
                }
            }
            MeshMode::Fill => {
                for j in j1..j2 {
                    self.begin(gl::QUAD_STRIP);
                    for i in i1..=i2 {
                        self.eval_2(u(i), v(j));
                        self.eval_2(u(i), v(j + 1));
                    }
                    self.end();
                }
            }
        }
    }

    fn eval_1(&mut self, u: f64) {
        let e = &self.eval;
        let on = e.enabled1;
        let vertex = if on[VERTEX_4] {
            VERTEX_4
        } else if on[VERTEX_3] {
            VERTEX_3
        } else {
            return;
        };
        let at = |k: usize| e.map1[k].eval(DIMS[k], u);
        let color = on[COLOR_4].then(|| at(COLOR_4));
        let normal = on[NORMAL].then(|| at(NORMAL));
        let tex = (TEXTURE_COORD_1..TEXTURE_COORD_1 + 4)
            .rev()
            .find(|&k| on[k])
            .map(|k| (k, at(k)));
        let p = at(vertex);
        self.emit_evaluated(vertex, p, color, normal, tex);
    }

    fn eval_2(&mut self, u: f64, v: f64) {
        let e = &self.eval;
        let on = e.enabled2;
        let vertex = if on[VERTEX_4] {
            VERTEX_4
        } else if on[VERTEX_3] {
            VERTEX_3
        } else {
            return;
        };
        let at = |k: usize| e.map2[k].eval(DIMS[k], u, v);
        let color = on[COLOR_4].then(|| at(COLOR_4)[0]);
        let [p, du, dv] = at(vertex);
        let normal = if e.auto_normal {
            Some(auto_normal(vertex == VERTEX_4, p, du, dv))
        } else {
            on[NORMAL].then(|| at(NORMAL)[0])
        };
        let tex = (TEXTURE_COORD_1..TEXTURE_COORD_1 + 4)
            .rev()
            .find(|&k| on[k])
            .map(|k| (k, at(k)[0]));
        self.emit_evaluated(vertex, p, color, normal, tex);
    }

    /// The immediate-mode calls of one evaluated vertex, with the current values restored.
    fn emit_evaluated(
        &mut self,
        vertex: usize,
        p: [f64; 4],
        color: Option<[f64; 4]>,
        normal: Option<[f64; 4]>,
        tex: Option<(usize, [f64; 4])>,
    ) {
        let f = |x: f64| x as f32;
        let saved = (
            self.current.color,
            self.current.normal,
            self.current.tex_coord[0],
        );
        if let Some(c) = color {
            self.color_4f(f(c[0]), f(c[1]), f(c[2]), f(c[3]));
        }
        if let Some(n) = normal {
            self.normal_3f(f(n[0]), f(n[1]), f(n[2]));
        }
        if let Some((k, t)) = tex {
            // TEXTURE_COORD_1..4 give s, st, str, strq; the rest as glTexCoord fills them.
            let n = k - TEXTURE_COORD_1 + 1;
            let mut q = [0.0, 0.0, 0.0, 1.0];
            q[..n].copy_from_slice(&t[..n]);
            self.tex_coord_4f(f(q[0]), f(q[1]), f(q[2]), f(q[3]));
        }
        let w = if vertex == VERTEX_4 { p[3] } else { 1.0 };
        self.vertex_4f(f(p[0]), f(p[1]), f(p[2]), f(w));
        self.current.color = saved.0;
        self.current.normal = saved.1;
        self.current.tex_coord[0] = saved.2;
        if color.is_some() {
            self.sync_color_material();
        }
    }

    /// The `glGet` values of this module, if `pname` is one.
    pub(crate) fn eval_query(&self, pname: GLenum) -> Option<Vec<f64>> {
        let e = &self.eval;
        Some(match pname {
            gl::MAX_EVAL_ORDER => vec![MAX_EVAL_ORDER as f64],
            gl::MAP1_GRID_DOMAIN => e.grid1.1.to_vec(),
            gl::MAP1_GRID_SEGMENTS => vec![f64::from(e.grid1.0)],
            gl::MAP2_GRID_DOMAIN => e.grid2.1.to_vec(),
            gl::MAP2_GRID_SEGMENTS => e.grid2.0.iter().map(|&n| f64::from(n)).collect(),
            _ => return None,
        })
    }
}

/// Checks a map's order and stride for points of `dim` values; returns the order.
fn order_and_stride(order: GLint, stride: GLint, dim: usize) -> Result<usize, GlError> {
    if !(1..=MAX_EVAL_ORDER as GLint).contains(&order) || stride < dim as GLint {
        return Err(GlError::InvalidValue);
    }
    Ok(order as usize)
}

/// Grid point `i` of `n` segments over [`a`, `b`]: exactly `b` at `i == n` (section 5.1).
fn grid(i: GLint, n: GLint, a: f64, b: f64) -> f64 {
    if i == n {
        b
    } else {
        a + f64::from(i) * (b - a) / f64::from(n)
    }
}

/// Section 5.1's analytic normal: the normalised cross product of the partial derivatives.
/// For a four-component map they are those of the projected point x/w times w^2
/// (`w dx - x dw`), a positive factor the normalisation removes.
fn auto_normal(homogeneous: bool, p: [f64; 4], mut du: [f64; 4], mut dv: [f64; 4]) -> [f64; 4] {
    if homogeneous {
        for d in [&mut du, &mut dv] {
            let dw = d[3];
            for c in 0..3 {
                d[c] = d[c] * p[3] - p[c] * dw;
            }
        }
    }
    let n = [
        du[1] * dv[2] - du[2] * dv[1],
        du[2] * dv[0] - du[0] * dv[2],
        du[0] * dv[1] - du[1] * dv[0],
    ];
    let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    if len > 0.0 {
        [n[0] / len, n[1] / len, n[2] / len, 1.0]
    } else {
        [n[0], n[1], n[2], 1.0]
    }
}
