//! What every built-in function computes, in scalar operations, written once against
//! [`Emit`] so that the constant folder and the IR lowering agree bit for bit.
//!
//! The formulas are the ones of the GLSL 1.20 specification, chapter 8, evaluated left to
//! right; where the specification gives one (`smoothstep`, `refract`, `reflect`,
//! `faceforward`) it is used literally, because Mesa does the same and piglit's expected
//! values follow it (e.g. `smoothstep` with `edge0 > edge1`).

use super::functions::{Func, LodArg, Overload};
use crate::ir::{BinOp, TexDim, UnOp};
use crate::sema::emit::{Emit, TexLodArg, TexRequest};
use crate::sema::ops;
use crate::types::{sampler_dim, Scalar, Type};

/// One argument: its type and flat scalars.
pub(crate) type Arg<'a, V> = (&'a Type, &'a [V]);

/// Component `i`, broadcasting scalars.
fn c<V: Copy>(v: &[V], i: usize) -> V {
    if v.len() == 1 {
        v[0]
    } else {
        v[i]
    }
}

/// Evaluates built-in `ov` on `args`. `sampler` is the resolved sampler of a texture lookup
/// (the first argument). Returns the flat scalars of the result.
pub(crate) fn call<E: Emit>(
    e: &mut E,
    ov: &Overload,
    args: &[Arg<'_, E::V>],
    sampler: Option<E::Sampler>,
) -> Vec<E::V> {
    let n = ov.ret.components().unwrap_or(1) as usize;
    let un =
        |e: &mut E, op: UnOp| -> Vec<E::V> { args[0].1.iter().map(|&x| e.unary(op, x)).collect() };
    let bin =
        |e: &mut E, op: BinOp| -> Vec<E::V> { ops::componentwise(e, op, args[0].1, args[1].1) };
    let a = |i: usize| args[i].1;
    match ov.func {
        Func::Radians => scale(e, a(0), std::f32::consts::PI / 180.0),
        Func::Degrees => scale(e, a(0), 180.0 / std::f32::consts::PI),
        Func::Sin => un(e, UnOp::Sin),
        Func::Cos => un(e, UnOp::Cos),
        Func::Tan => un(e, UnOp::Tan),
        Func::Asin => un(e, UnOp::Asin),
        Func::Acos => un(e, UnOp::Acos),
        Func::Atan => un(e, UnOp::Atan),
        Func::Atan2 => bin(e, BinOp::Atan2),
        Func::Pow => bin(e, BinOp::Pow),
        Func::Exp => un(e, UnOp::Exp),
        Func::Log => un(e, UnOp::Log),
        Func::Exp2 => un(e, UnOp::Exp2),
        Func::Log2 => un(e, UnOp::Log2),
        Func::Sqrt => un(e, UnOp::Sqrt),
        Func::InverseSqrt => un(e, UnOp::InverseSqrt),
        Func::Abs => un(e, UnOp::FAbs),
        Func::Sign => un(e, UnOp::FSign),
        Func::Floor => un(e, UnOp::Floor),
        Func::Ceil => un(e, UnOp::Ceil),
        Func::Fract => un(e, UnOp::Fract),
        Func::Mod => bin(e, BinOp::FMod),
        Func::Min => bin(e, BinOp::FMin),
        Func::Max => bin(e, BinOp::FMax),
        Func::Min3 => {
            let m = ops::componentwise(e, BinOp::FMin, a(0), a(1));
            ops::componentwise(e, BinOp::FMin, &m, a(2))
        }
        Func::Max3 => {
            let m = ops::componentwise(e, BinOp::FMax, a(0), a(1));
            ops::componentwise(e, BinOp::FMax, &m, a(2))
        }
        Func::Mid3 => {
            // The median: max(min(x, y), min(max(x, y), z)).
            let lo = ops::componentwise(e, BinOp::FMin, a(0), a(1));
            let hi = ops::componentwise(e, BinOp::FMax, a(0), a(1));
            let m = ops::componentwise(e, BinOp::FMin, &hi, a(2));
            ops::componentwise(e, BinOp::FMax, &lo, &m)
        }
        Func::Clamp => {
            let lo = ops::componentwise(e, BinOp::FMax, a(0), a(1));
            ops::componentwise(e, BinOp::FMin, &lo, a(2))
        }
        Func::Mix => (0..n)
            .map(|i| {
                let (x, y, t) = (c(a(0), i), c(a(1), i), c(a(2), i));
                let one = e.float(1.0);
                let s = e.binary(BinOp::FSub, one, t);
                let xs = e.binary(BinOp::FMul, x, s);
                let yt = e.binary(BinOp::FMul, y, t);
                e.binary(BinOp::FAdd, xs, yt)
            })
            .collect(),
        Func::Step => (0..n)
            .map(|i| {
                let lt = e.binary(BinOp::FLt, c(a(1), i), c(a(0), i));
                let (zero, one) = (e.float(0.0), e.float(1.0));
                e.select(lt, zero, one)
            })
            .collect(),
        Func::Smoothstep => (0..n)
            .map(|i| {
                let (e0, e1, x) = (c(a(0), i), c(a(1), i), c(a(2), i));
                let num = e.binary(BinOp::FSub, x, e0);
                let den = e.binary(BinOp::FSub, e1, e0);
                let q = e.binary(BinOp::FDiv, num, den);
                let (zero, one) = (e.float(0.0), e.float(1.0));
                let t = e.binary(BinOp::FMax, q, zero);
                let t = e.binary(BinOp::FMin, t, one);
                let (two, three) = (e.float(2.0), e.float(3.0));
                let tt = e.binary(BinOp::FMul, two, t);
                let k = e.binary(BinOp::FSub, three, tt);
                let t2 = e.binary(BinOp::FMul, t, t);
                e.binary(BinOp::FMul, t2, k)
            })
            .collect(),
        Func::Length => vec![length(e, a(0))],
        Func::Distance => {
            let d = ops::componentwise(e, BinOp::FSub, a(0), a(1));
            vec![length(e, &d)]
        }
        Func::Dot => vec![ops::dot(e, a(0), a(1))],
        Func::Cross => {
            let (x, y) = (a(0), a(1));
            let term = |e: &mut E, i: usize, j: usize| {
                let p = e.binary(BinOp::FMul, x[i], y[j]);
                let q = e.binary(BinOp::FMul, y[i], x[j]);
                e.binary(BinOp::FSub, p, q)
            };
            vec![term(e, 1, 2), term(e, 2, 0), term(e, 0, 1)]
        }
        Func::Normalize => normalize(e, a(0)),
        Func::Ftransform => {
            let (m, v) = e.ftransform_operands();
            ops::mat_vec(e, 4, 4, &m, &v)
        }
        Func::Faceforward => {
            let d = ops::dot(e, a(2), a(1));
            let zero = e.float(0.0);
            let neg = e.binary(BinOp::FLt, d, zero);
            a(0).iter()
                .map(|&x| {
                    let nx = e.unary(UnOp::FNeg, x);
                    e.select(neg, x, nx)
                })
                .collect()
        }
        Func::Reflect => {
            let (i, nrm) = (a(0), a(1));
            let d = ops::dot(e, nrm, i);
            let two = e.float(2.0);
            let k = e.binary(BinOp::FMul, two, d);
            (0..n)
                .map(|j| {
                    let kn = e.binary(BinOp::FMul, k, nrm[j]);
                    e.binary(BinOp::FSub, i[j], kn)
                })
                .collect()
        }
        Func::Refract => {
            let (i, nrm, eta) = (a(0), a(1), a(2)[0]);
            let d = ops::dot(e, nrm, i);
            let one = e.float(1.0);
            let dd = e.binary(BinOp::FMul, d, d);
            let omd = e.binary(BinOp::FSub, one, dd);
            let ee = e.binary(BinOp::FMul, eta, eta);
            let t = e.binary(BinOp::FMul, ee, omd);
            let k = e.binary(BinOp::FSub, one, t);
            let zero = e.float(0.0);
            let tir = e.binary(BinOp::FLt, k, zero);
            let sk = e.unary(UnOp::Sqrt, k);
            let ed = e.binary(BinOp::FMul, eta, d);
            let f = e.binary(BinOp::FAdd, ed, sk);
            (0..n)
                .map(|j| {
                    let ei = e.binary(BinOp::FMul, eta, i[j]);
                    let fnrm = e.binary(BinOp::FMul, f, nrm[j]);
                    let r = e.binary(BinOp::FSub, ei, fnrm);
                    e.select(tir, zero, r)
                })
                .collect()
        }
        Func::MatrixCompMult => bin(e, BinOp::FMul),
        Func::OuterProduct => {
            let (col, row) = (a(0), a(1));
            let mut out = Vec::with_capacity(col.len() * row.len());
            for &r in row {
                for &cc in col {
                    out.push(e.binary(BinOp::FMul, cc, r));
                }
            }
            out
        }
        Func::Transpose => {
            let (cols, rows) = args[0]
                .0
                .shape()
                .map_or((1, 1), |(c, r)| (c as usize, r as usize));
            let m = a(0);
            let mut out = Vec::with_capacity(cols * rows);
            for r in 0..rows {
                for cc in 0..cols {
                    out.push(m[cc * rows + r]);
                }
            }
            out
        }
        Func::LessThan | Func::LessThanEqual | Func::GreaterThan | Func::GreaterThanEqual => {
            let int = args[0].0.scalar() == Some(Scalar::Int);
            let op = match (ov.func, int) {
                (Func::LessThan, false) => BinOp::FLt,
                (Func::LessThan, true) => BinOp::ILt,
                (Func::LessThanEqual, false) => BinOp::FLe,
                (Func::LessThanEqual, true) => BinOp::ILe,
                (Func::GreaterThan, false) => BinOp::FGt,
                (Func::GreaterThan, true) => BinOp::IGt,
                (_, false) => BinOp::FGe,
                (_, true) => BinOp::IGe,
            };
            bin(e, op)
        }
        Func::Equal | Func::NotEqual => {
            let op = match (ov.func, args[0].0.scalar()) {
                (Func::Equal, Some(Scalar::Int)) => BinOp::IEq,
                (Func::Equal, Some(Scalar::Bool)) => BinOp::BEq,
                (Func::Equal, _) => BinOp::FEq,
                (_, Some(Scalar::Int)) => BinOp::INe,
                (_, Some(Scalar::Bool)) => BinOp::BNe,
                _ => BinOp::FNe,
            };
            bin(e, op)
        }
        Func::Any | Func::All => {
            let op = if ov.func == Func::Any {
                BinOp::Or
            } else {
                BinOp::And
            };
            let v = a(0);
            let mut acc = v[0];
            for &x in &v[1..] {
                acc = e.binary(op, acc, x);
            }
            vec![acc]
        }
        Func::Not => un(e, UnOp::Not),
        Func::DFdx => un(e, UnOp::DFdx),
        Func::DFdy => un(e, UnOp::DFdy),
        Func::Fwidth => a(0)
            .iter()
            .map(|&x| {
                let dx = e.unary(UnOp::DFdx, x);
                let dy = e.unary(UnOp::DFdy, x);
                let ax = e.unary(UnOp::FAbs, dx);
                let ay = e.unary(UnOp::FAbs, dy);
                e.binary(BinOp::FAdd, ax, ay)
            })
            .collect(),
        Func::Noise => (0..n as u8).map(|i| e.noise(i, a(0))).collect(),
        Func::Texture(t) => {
            let Type::Sampler(kind) = args[0].0 else {
                return vec![];
            };
            let Some(sampler) = sampler else {
                return vec![];
            };
            let (dim, shadow) = sampler_dim(*kind);
            let p = a(1);
            let ncoord = dim.coords();
            // Projective forms divide every used component by the last one; a shadow
            // lookup's reference is the third component (`p`) in every form.
            let (coords, rref) = if t.proj {
                let q = p[p.len() - 1];
                let mut div = |x| e.binary(BinOp::FDiv, x, q);
                let coords: Vec<E::V> = p[..ncoord].iter().map(|&x| div(x)).collect();
                let rref = shadow.then(|| div(p[2]));
                (coords, rref)
            } else {
                (p[..ncoord].to_vec(), shadow.then(|| p[2]))
            };
            let lod = match t.lod {
                LodArg::Implicit => TexLodArg::Implicit,
                LodArg::Bias => TexLodArg::Bias(a(2)[0]),
                LodArg::Lod => TexLodArg::Explicit(a(2)[0]),
                LodArg::Grad => {
                    let pad = |v: &[E::V]| [0, 1, 2].map(|k| v.get(k).copied().unwrap_or(v[0]));
                    TexLodArg::Grad(pad(a(2)), pad(a(3)))
                }
            };
            debug_assert!(dim != TexDim::Cube || !t.proj);
            e.texture(TexRequest {
                sampler,
                dim,
                coords,
                shadow_ref: rref,
                lod,
            })
            .to_vec()
        }
    }
}

fn scale<E: Emit>(e: &mut E, v: &[E::V], k: f32) -> Vec<E::V> {
    let k = e.float(k);
    v.iter().map(|&x| e.binary(BinOp::FMul, x, k)).collect()
}

fn length<E: Emit>(e: &mut E, v: &[E::V]) -> E::V {
    if v.len() == 1 {
        return e.unary(UnOp::FAbs, v[0]);
    }
    let d = ops::dot(e, v, v);
    e.unary(UnOp::Sqrt, d)
}

fn normalize<E: Emit>(e: &mut E, v: &[E::V]) -> Vec<E::V> {
    let d = ops::dot(e, v, v);
    let r = e.unary(UnOp::InverseSqrt, d);
    v.iter().map(|&x| e.binary(BinOp::FMul, x, r)).collect()
}
