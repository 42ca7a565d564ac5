//! GLSL operators and constructors on flattened values, written once against [`Emit`].
//!
//! A value is its GLSL [`Type`] plus its scalars in flat order (matrices column-major). The
//! checker has already validated the operand types and inserted the implicit conversions, so
//! these functions only decide *which* scalar operations to perform, in which order. The
//! order is part of the contract: `m * v` is `((m0*v0 + m1*v1) + m2*v2) + m3*v3` per row, the
//! same whether a user writes it or `ftransform()` asks for it, so `invariant` outputs agree.

use super::emit::Emit;
use super::hir::{BinOp, UnOp};
use crate::ir::{self, ScalarType};
use crate::types::{Scalar, Type, Types};

/// The IR operator of GLSL operator `op` on scalars of base `s` (arithmetic and relational).
fn scalar_op(op: BinOp, s: Scalar) -> ir::BinOp {
    use ir::BinOp as I;
    match (op, s) {
        (BinOp::Add, Scalar::Int) => I::IAdd,
        (BinOp::Sub, Scalar::Int) => I::ISub,
        (BinOp::Mul, Scalar::Int) => I::IMul,
        (BinOp::Div, Scalar::Int) => I::IDiv,
        (BinOp::Lt, Scalar::Int) => I::ILt,
        (BinOp::Gt, Scalar::Int) => I::IGt,
        (BinOp::Le, Scalar::Int) => I::ILe,
        (BinOp::Ge, Scalar::Int) => I::IGe,
        (BinOp::Add, _) => I::FAdd,
        (BinOp::Sub, _) => I::FSub,
        (BinOp::Mul, _) => I::FMul,
        (BinOp::Div, _) => I::FDiv,
        (BinOp::Lt, _) => I::FLt,
        (BinOp::Gt, _) => I::FGt,
        (BinOp::Le, _) => I::FLe,
        (BinOp::Ge, _) => I::FGe,
        (BinOp::And, _) => I::And,
        (BinOp::Or, _) => I::Or,
        (BinOp::Xor, _) => I::BNe,
        (BinOp::Eq, _) | (BinOp::Ne, _) => I::BEq,
    }
}

/// The IR equality operator for slots of scalar type `s`.
pub(crate) fn eq_op(s: ScalarType) -> ir::BinOp {
    match s {
        ScalarType::Float => ir::BinOp::FEq,
        ScalarType::Int => ir::BinOp::IEq,
        ScalarType::Bool => ir::BinOp::BEq,
    }
}

/// `a == b` over every slot of type `ty`, reduced with `&&` in slot order.
pub(crate) fn equal<E: Emit>(e: &mut E, types: &Types, ty: &Type, a: &[E::V], b: &[E::V]) -> E::V {
    let leaves = types.leaf_scalars(ty);
    let mut acc: Option<E::V> = None;
    for ((s, &x), &y) in leaves.iter().zip(a).zip(b) {
        let c = e.binary(eq_op(*s), x, y);
        acc = Some(match acc {
            None => c,
            Some(p) => e.binary(ir::BinOp::And, p, c),
        });
    }
    match acc {
        Some(v) => v,
        None => e.boolean(true),
    }
}

/// Component `i` of an operand that is either a scalar (broadcast) or has `i` components.
fn comp<V: Copy>(v: &[V], i: usize) -> V {
    if v.len() == 1 {
        v[0]
    } else {
        v[i]
    }
}

/// The component-wise application of `op` to `a` and `b`, broadcasting a scalar operand.
pub(crate) fn componentwise<E: Emit>(
    e: &mut E,
    op: ir::BinOp,
    a: &[E::V],
    b: &[E::V],
) -> Vec<E::V> {
    let n = a.len().max(b.len());
    (0..n)
        .map(|i| e.binary(op, comp(a, i), comp(b, i)))
        .collect()
}

/// `m * v` for a `cols`x`rows` matrix and a `cols`-vector: a `rows`-vector.
pub(crate) fn mat_vec<E: Emit>(
    e: &mut E,
    cols: usize,
    rows: usize,
    m: &[E::V],
    v: &[E::V],
) -> Vec<E::V> {
    (0..rows)
        .map(|r| {
            let mut acc = e.binary(ir::BinOp::FMul, m[r], v[0]);
            for c in 1..cols {
                let p = e.binary(ir::BinOp::FMul, m[c * rows + r], v[c]);
                acc = e.binary(ir::BinOp::FAdd, acc, p);
            }
            acc
        })
        .collect()
}

/// `v * m` for a `rows`-vector and a `cols`x`rows` matrix: a `cols`-vector.
fn vec_mat<E: Emit>(e: &mut E, cols: usize, rows: usize, v: &[E::V], m: &[E::V]) -> Vec<E::V> {
    (0..cols)
        .map(|c| dot(e, v, &m[c * rows..(c + 1) * rows]))
        .collect()
}

/// `a * b` for matrices `ac`x`ar` and `bc`x`ac`: a `bc`x`ar` matrix.
fn mat_mat<E: Emit>(
    e: &mut E,
    ac: usize,
    ar: usize,
    a: &[E::V],
    bc: usize,
    b: &[E::V],
) -> Vec<E::V> {
    let mut out = Vec::with_capacity(bc * ar);
    for j in 0..bc {
        out.extend(mat_vec(e, ac, ar, a, &b[j * ac..(j + 1) * ac]));
    }
    out
}

/// The dot product, summed left to right.
pub(crate) fn dot<E: Emit>(e: &mut E, a: &[E::V], b: &[E::V]) -> E::V {
    let mut acc = e.binary(ir::BinOp::FMul, a[0], b[0]);
    for i in 1..a.len().min(b.len()) {
        let p = e.binary(ir::BinOp::FMul, a[i], b[i]);
        acc = e.binary(ir::BinOp::FAdd, acc, p);
    }
    acc
}

/// A binary operator on two checked operands. `And`/`Or` here are the evaluated-both-sides
/// forms; the lowering handles short circuits before calling this.
pub(crate) fn binary<E: Emit>(
    e: &mut E,
    types: &Types,
    op: BinOp,
    lt: &Type,
    a: &[E::V],
    rt: &Type,
    b: &[E::V],
) -> Vec<E::V> {
    match op {
        BinOp::Eq => vec![equal(e, types, lt, a, b)],
        BinOp::Ne => {
            let eq = equal(e, types, lt, a, b);
            vec![e.unary(ir::UnOp::Not, eq)]
        }
        BinOp::Mul => match (lt, rt) {
            (Type::Matrix { cols, rows }, Type::Vector(..)) => {
                mat_vec(e, *cols as usize, *rows as usize, a, b)
            }
            (Type::Vector(..), Type::Matrix { cols, rows }) => {
                vec_mat(e, *cols as usize, *rows as usize, a, b)
            }
            (Type::Matrix { cols, rows }, Type::Matrix { cols: bc, .. }) => {
                mat_mat(e, *cols as usize, *rows as usize, a, *bc as usize, b)
            }
            _ => componentwise(e, scalar_op(op, lt.scalar().unwrap_or(Scalar::Float)), a, b),
        },
        _ => componentwise(e, scalar_op(op, lt.scalar().unwrap_or(Scalar::Float)), a, b),
    }
}

/// A unary operator.
pub(crate) fn unary<E: Emit>(e: &mut E, op: UnOp, ty: &Type, a: &[E::V]) -> Vec<E::V> {
    let u = match (op, ty.scalar()) {
        (UnOp::Not, _) => ir::UnOp::Not,
        (UnOp::Neg, Some(Scalar::Int)) => ir::UnOp::INeg,
        (UnOp::Neg, _) => ir::UnOp::FNeg,
    };
    a.iter().map(|&x| e.unary(u, x)).collect()
}

/// Converts one scalar between base types, as the constructors do.
pub(crate) fn convert<E: Emit>(e: &mut E, from: Scalar, to: Scalar, v: E::V) -> E::V {
    use ir::UnOp as U;
    let op = match (from, to) {
        (a, b) if a == b => return v,
        (Scalar::Int, Scalar::Float) => U::IToF,
        (Scalar::Bool, Scalar::Float) => U::BToF,
        (Scalar::Float, Scalar::Int) => U::FToI,
        (Scalar::Bool, Scalar::Int) => U::BToI,
        (Scalar::Float, Scalar::Bool) => U::FToB,
        (Scalar::Int, Scalar::Bool) => U::IToB,
        _ => return v,
    };
    e.unary(op, v)
}

/// A constructor of `target` from checked arguments (type and flat scalars each).
pub(crate) fn construct<E: Emit>(
    e: &mut E,
    target: &Type,
    args: &[(&Type, Vec<E::V>)],
) -> Vec<E::V> {
    let to = target.scalar().unwrap_or(Scalar::Float);
    match target {
        // Struct and array constructors take their members as they are (already converted).
        Type::Struct(_) | Type::Array(..) => {
            args.iter().flat_map(|(_, v)| v.iter().copied()).collect()
        }
        Type::Matrix { cols, rows } => {
            let (c, r) = (*cols as usize, *rows as usize);
            if let [(ty, v)] = args {
                match ty {
                    Type::Scalar(s) => {
                        let x = convert(e, *s, Scalar::Float, v[0]);
                        let zero = e.float(0.0);
                        return (0..c * r)
                            .map(|i| if i / r == i % r { x } else { zero })
                            .collect();
                    }
                    Type::Matrix { cols: sc, rows: sr } => {
                        let (sc, sr) = (*sc as usize, *sr as usize);
                        let (zero, one) = (e.float(0.0), e.float(1.0));
                        return (0..c * r)
                            .map(|i| {
                                let (col, row) = (i / r, i % r);
                                if col < sc && row < sr {
                                    v[col * sr + row]
                                } else if col == row {
                                    one
                                } else {
                                    zero
                                }
                            })
                            .collect();
                    }
                    _ => {}
                }
            }
            gather(e, to, c * r, args)
        }
        _ => {
            let n = target.components().unwrap_or(1) as usize;
            if let [(ty, v)] = args {
                if v.len() == 1 || n == 1 {
                    let x = convert(e, ty.scalar().unwrap_or(to), to, v[0]);
                    return vec![x; n];
                }
            }
            gather(e, to, n, args)
        }
    }
}

/// The first `n` components of the arguments, in order, converted to `to`.
fn gather<E: Emit>(e: &mut E, to: Scalar, n: usize, args: &[(&Type, Vec<E::V>)]) -> Vec<E::V> {
    let mut out = Vec::with_capacity(n);
    for (ty, v) in args {
        let from = ty.scalar().unwrap_or(to);
        for &x in v {
            if out.len() == n {
                return out;
            }
            out.push(convert(e, from, to, x));
        }
    }
    out
}
