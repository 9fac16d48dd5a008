//! Dense LU factorisation with partial pivoting, and the solve with its
//! factors, for the small linear systems W x = b of the Rosenbrock method
//! (theory (V.77)).
//!
//! Written here rather than taken from `nalgebra` (a dependency of the
//! crate): the matrices are a few components square, of a size known only
//! at run time (a [`DynState`](super::DynState)'s length), and must be
//! factored in place in buffers allocated once per solver; nalgebra's
//! `LU` takes its matrix by value and allocates its permutation for a
//! dynamic size, on every factorisation. Row-major storage, `n × n` values
//! at the front of the slice.

/// Factors the `n × n` row-major matrix `a` in place into P A = L U, L unit
/// lower triangular (below the diagonal) and U upper (on and above it),
/// choosing in column k the row of the largest |a_ik| (partial pivoting);
/// `pivots[k]` is the row swapped with row k. Returns false, leaving `a`
/// partly factored, when a pivot is zero or not finite (A singular to
/// working precision, or holding a NaN).
pub(crate) fn lu_factor(a: &mut [f64], n: usize, pivots: &mut [usize]) -> bool {
    let a = &mut a[..n * n];
    for k in 0..n {
        let mut pivot_row = k;
        let mut largest = a[k * n + k].abs();
        for i in k + 1..n {
            let v = a[i * n + k].abs();
            if v > largest {
                largest = v;
                pivot_row = i;
            }
        }
        pivots[k] = pivot_row;
        if !(largest > 0.0 && largest.is_finite()) {
            return false;
        }
        if pivot_row != k {
            for j in 0..n {
                a.swap(k * n + j, pivot_row * n + j);
            }
        }
        let inverse = 1.0 / a[k * n + k];
        let (upper, lower) = a.split_at_mut((k + 1) * n);
        let row_k = &upper[k * n..];
        for row in lower.chunks_exact_mut(n) {
            let l = row[k] * inverse;
            row[k] = l;
            if l != 0.0 {
                for j in k + 1..n {
                    row[j] -= l * row_k[j];
                }
            }
        }
    }
    true
}

/// Solves A x = b in place (`b` becomes x) with the factors and pivots of
/// [`lu_factor`].
pub(crate) fn lu_solve(lu: &[f64], n: usize, pivots: &[usize], b: &mut [f64]) {
    let lu = &lu[..n * n];
    let b = &mut b[..n];
    for (k, &pivot_row) in pivots[..n].iter().enumerate() {
        b.swap(k, pivot_row);
    }
    for i in 1..n {
        let row = &lu[i * n..i * n + i];
        let mut sum = b[i];
        for (l, x) in row.iter().zip(&b[..i]) {
            sum -= l * x;
        }
        b[i] = sum;
    }
    for i in (0..n).rev() {
        let row = &lu[i * n..(i + 1) * n];
        let mut sum = b[i];
        for j in i + 1..n {
            sum -= row[j] * b[j];
        }
        b[i] = sum / row[i];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A permuted, non-symmetric 4 × 4 system needing row swaps (a zero
    /// first pivot) is solved to round-off, and a singular one refused.
    #[test]
    fn lu_solves_a_system_that_needs_pivoting_and_refuses_a_singular_one() {
        let a = [
            0.0, 2.0, 1.0, -1.0, //
            3.0, -1.0, 0.5, 2.0, //
            1.0, 1.0, 4.0, 0.0, //
            -2.0, 0.0, 1.0, 5.0,
        ];
        let x = [1.0, -2.0, 0.5, 3.0];
        let mut b = [0.0; 4];
        for i in 0..4 {
            b[i] = (0..4).map(|j| a[i * 4 + j] * x[j]).sum();
        }
        let mut lu = a;
        let mut pivots = [0; 4];
        assert!(lu_factor(&mut lu, 4, &mut pivots));
        assert_ne!(pivots[0], 0, "the zero pivot must be swapped away");
        lu_solve(&lu, 4, &pivots, &mut b);
        for (got, want) in b.iter().zip(x) {
            assert!(
                (got - want).abs() <= 1e-14 * want.abs().max(1.0),
                "{got} vs {want}"
            );
        }
        let mut singular = [1.0, 2.0, 2.0, 4.0];
        assert!(!lu_factor(&mut singular, 2, &mut pivots));
    }
}
