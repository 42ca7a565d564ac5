//! The offline fit that produced the polynomial coefficients in `math/mod.rs`, kept so the
//! derivation can be re-run and checked (`cargo test --release -p tessera-jit fit -- --nocapture`
//! prints the table; the test fails if a stored coefficient drifts from the fit).
//!
//! Method: the Remez exchange algorithm in f64 for a weighted minimax fit of
//! `P(u) = sum c_i u^i` to a target `F(u)` on `[a, b]`, with weight `w(u)` chosen so that
//! `w * (F - P)` is the relative error of the final function (e.g. for `sin r = r + r^3 P(r^2)`
//! the target is `(sin r - r) / r^3` and the weight `r^3 / sin r`). Start: Chebyshev extrema.
//! Each step solves the (n+2)-point equioscillation system `P(u_j) + (-1)^j E / w(u_j) = F(u_j)`
//! by Gaussian elimination, then moves the reference to the alternating extrema of the error on
//! a 20,000-point grid. The coefficients are finally rounded to f32, which is what the kernels
//! evaluate (with FMA Horner steps).

/// A weighted minimax fit problem.
pub(crate) struct Problem {
    /// Human-readable name.
    pub name: &'static str,
    /// Polynomial degree.
    pub degree: usize,
    /// Interval.
    pub a: f64,
    pub b: f64,
    /// Target function of the reduced variable.
    pub f: fn(f64) -> f64,
    /// Weight (1 / the scale that makes the error relative).
    pub w: fn(f64) -> f64,
}

/// Coefficients (lowest degree first) and the final weighted error of the f64 fit.
pub(crate) fn remez(p: &Problem) -> (Vec<f64>, f64) {
    let n = p.degree;
    let m = n + 2;
    let mut pts: Vec<f64> = (0..m)
        .map(|j| {
            let t = (std::f64::consts::PI * j as f64 / (m - 1) as f64).cos();
            0.5 * (p.a + p.b) - 0.5 * (p.b - p.a) * t
        })
        .collect();
    let mut coeffs = vec![0.0; n + 1];
    let mut err = 0.0;
    for _ in 0..30 {
        // Solve for c_0..c_n and E.
        let mut mat = vec![vec![0.0f64; m + 1]; m];
        for (j, &u) in pts.iter().enumerate() {
            let mut pw = 1.0;
            for cell in mat[j].iter_mut().take(n + 1) {
                *cell = pw;
                pw *= u;
            }
            let sign = if j % 2 == 0 { 1.0 } else { -1.0 };
            mat[j][n + 1] = sign / (p.w)(u);
            mat[j][m] = (p.f)(u);
        }
        let sol = gauss(mat);
        coeffs.copy_from_slice(&sol[..=n]);
        err = sol[n + 1].abs();
        // New reference: extrema of alternating sign runs of the error on a dense grid.
        let grid = 20_000;
        let e = |u: f64| (p.w)(u) * ((p.f)(u) - horner(&coeffs, u));
        let mut ext: Vec<(f64, f64)> = Vec::new();
        for g in 0..=grid {
            let u = p.a + (p.b - p.a) * g as f64 / grid as f64;
            let v = e(u);
            match ext.last_mut() {
                Some(last) if (last.1 >= 0.0) == (v >= 0.0) => {
                    if v.abs() > last.1.abs() {
                        *last = (u, v);
                    }
                }
                _ => ext.push((u, v)),
            }
        }
        // Keep m points: drop the smallest extrema at the ends while too many.
        while ext.len() > m {
            if ext[0].1.abs() < ext[ext.len() - 1].1.abs() {
                ext.remove(0);
            } else {
                ext.pop();
            }
        }
        if ext.len() < m {
            break;
        }
        pts = ext.iter().map(|x| x.0).collect();
    }
    (coeffs, err)
}

fn horner(c: &[f64], u: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &ci| acc * u + ci)
}

fn gauss(mut a: Vec<Vec<f64>>) -> Vec<f64> {
    let n = a.len();
    for col in 0..n {
        let piv = (col..n)
            .max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))
            .unwrap_or(col);
        a.swap(col, piv);
        for r in 0..n {
            if r != col {
                let f = a[r][col] / a[col][col];
                let pivot = a[col].clone();
                for (x, p) in a[r].iter_mut().zip(pivot).skip(col) {
                    *x -= f * p;
                }
            }
        }
    }
    (0..n).map(|i| a[i][n] / a[i][i]).collect()
}

/// The problems behind each coefficient table, in the order of `math::TABLES`.
pub(crate) fn problems() -> Vec<Problem> {
    use std::f64::consts::{FRAC_PI_4, LN_2, SQRT_2};
    let t_max = (SQRT_2 - 1.0) / (SQRT_2 + 1.0);
    vec![
        // 2^f, f in [-1/2, 1/2], relative.
        Problem {
            name: "EXP2",
            degree: 6,
            a: -0.5,
            b: 0.5,
            f: |f| f.exp2(),
            w: |f| 1.0 / f.exp2(),
        },
        // e^r, r in [-ln2/2, ln2/2], relative.
        Problem {
            name: "EXP",
            degree: 6,
            a: -LN_2 / 2.0,
            b: LN_2 / 2.0,
            f: |r| r.exp(),
            w: |r| 1.0 / r.exp(),
        },
        // log2 m = t * P(t^2), t = (m-1)/(m+1), m in [sqrt(1/2), sqrt 2), relative.
        Problem {
            name: "LOG2",
            degree: 4,
            a: 1e-12,
            b: t_max * t_max,
            f: |u| atanh2(u.sqrt()) / LN_2 / u.sqrt(),
            w: |u| u.sqrt() * LN_2 / atanh2(u.sqrt()),
        },
        // ln m = t * P(t^2).
        Problem {
            name: "LN",
            degree: 4,
            a: 1e-12,
            b: t_max * t_max,
            f: |u| atanh2(u.sqrt()) / u.sqrt(),
            w: |u| u.sqrt() / atanh2(u.sqrt()),
        },
        // sin r = r + r^3 P(r^2), r in [-pi/4, pi/4], relative.
        Problem {
            name: "SIN",
            degree: 3,
            a: 1e-12,
            b: FRAC_PI_4 * FRAC_PI_4,
            f: |u| (u.sqrt().sin() - u.sqrt()) / (u * u.sqrt()),
            w: |u| u * u.sqrt() / u.sqrt().sin(),
        },
        // cos r = 1 - r^2/2 + r^4 P(r^2), relative.
        Problem {
            name: "COS",
            degree: 3,
            a: 1e-3,
            b: FRAC_PI_4 * FRAC_PI_4,
            f: |u| (u.sqrt().cos() - 1.0 + u / 2.0) / (u * u),
            w: |u| u * u / u.sqrt().cos(),
        },
        // atan x = x + x^3 P(x^2), |x| <= tan(pi/8), relative.
        Problem {
            name: "ATAN",
            degree: 4,
            a: 1e-12,
            b: t_max,
            f: |u| (u.sqrt().atan() - u.sqrt()) / (u * u.sqrt()),
            w: |u| u * u.sqrt() / u.sqrt().atan(),
        },
        // asin x = x + x^3 P(x^2), |x| <= 1/2, relative.
        Problem {
            name: "ASIN",
            degree: 5,
            a: 1e-12,
            b: 0.25,
            f: |u| (u.sqrt().asin() - u.sqrt()) / (u * u.sqrt()),
            w: |u| u * u.sqrt() / u.sqrt().asin(),
        },
    ]
}

/// The problems behind the fast tier's tables (`math::coeffs::fast::TABLES`): the same
/// targets and intervals at lower degrees.
pub(crate) fn fast_problems() -> Vec<Problem> {
    let degrees = [
        ("EXP2", 3),
        ("LOG2", 1),
        ("SIN", 1),
        ("COS", 1),
        ("ATAN", 2),
        ("ASIN", 2),
    ];
    let mut all = problems();
    degrees
        .iter()
        .filter_map(|&(name, degree)| {
            let i = all.iter().position(|p| p.name == name)?;
            let mut p = all.swap_remove(i);
            p.degree = degree;
            Some(p)
        })
        .collect()
}

/// 2 atanh(t) = ln((1 + t) / (1 - t)).
fn atanh2(t: f64) -> f64 {
    ((1.0 + t) / (1.0 - t)).ln()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The stored coefficient tables are the fit's output rounded to f32 (within one f32 ulp,
    /// so a re-run that lands on the neighbouring float still passes).
    #[test]
    fn stored_coefficients_are_the_fit() {
        let precise = problems().into_iter().zip(crate::math::coeffs::TABLES);
        let fast = fast_problems()
            .into_iter()
            .zip(crate::math::coeffs::fast::TABLES);
        let all: Vec<_> = precise.chain(fast).collect();
        assert_eq!(all.len(), 14, "a table without its problem");
        for (p, table) in &all {
            let (c, err) = remez(p);
            println!(
                "{}: degree {}, weighted minimax error {err:e}",
                p.name, p.degree
            );
            assert_eq!(c.len(), table.len(), "{}", p.name);
            for (i, (&fit, &stored)) in c.iter().zip(table.iter()).enumerate() {
                println!("    c{i} = {:?}", fit as f32);
                let ulp =
                    (stored.abs().to_bits() as i64 - (fit as f32).abs().to_bits() as i64).abs();
                assert!(ulp <= 1, "{} c{i}: stored {stored:e}, fit {fit:e}", p.name);
            }
        }
    }
}
