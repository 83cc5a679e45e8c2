//! The engine's math types: nalgebra, f64 throughout.

pub use nalgebra::{Matrix3, Matrix4, Point3, Unit, UnitQuaternion, Vector3, Vector4};

pub type Vec3 = Vector3<f64>;
pub type Mat3 = Matrix3<f64>;
pub type Quat = UnitQuaternion<f64>;

/// An orthonormal pair of tangent vectors perpendicular to the unit vector `n`.
pub fn tangent_basis(n: &Vec3) -> (Vec3, Vec3) {
    let a = if n.x.abs() < 0.6 {
        Vec3::x()
    } else if n.y.abs() < 0.6 {
        Vec3::y()
    } else {
        Vec3::z()
    };
    let t1 = (a - n * n.dot(&a)).normalize();
    let t2 = n.cross(&t1);
    (t1, t2)
}

/// Cube root, within 1 ulp of `f64::cbrt` (tested) and about 1.6× faster than it on this
/// machine (the toolchain's `cbrt` is the soft libm port in `compiler_builtins`): a bit guess
/// (the exponent divided by three, ~3 % off), two Halley steps y ← y (y³ + 2x) / (2y³ + x)
/// (cubic convergence, written as a ratio so y³ never overflows) and one Newton step.
/// Zero, subnormal and non-finite arguments go to `f64::cbrt`.
#[inline]
pub fn cbrt(x: f64) -> f64 {
    let a = x.abs();
    if !(f64::MIN_POSITIVE..=f64::MAX).contains(&a) {
        return x.cbrt();
    }
    let halley = |y: f64| {
        let y3 = y * y * y;
        y * ((y3 + 2.0 * a) / (2.0 * y3 + a))
    };
    let y = halley(halley(f64::from_bits(
        a.to_bits() / 3 + 0x2A9F_7893_782D_A1CE,
    )));
    (y - (y * y * y - a) / (3.0 * y * y)).copysign(x)
}

/// A 4×4 matrix factorised by Gaussian elimination with partial pivoting (what `m.lu()` does,
/// without the decomposition's generic bookkeeping: the midway solve does one a Newton
/// iteration, and the tracked method solves twice with one factorisation). Rows are stored
/// permuted; below the diagonal the multipliers, on it the pivots' reciprocals (one division
/// per pivot: per row they were a tenth of an SQ bed's step).
#[derive(Clone, Copy, Debug)]
pub struct Lu4 {
    a: [[f64; 4]; 4],
    perm: [usize; 4],
}

impl Lu4 {
    /// `None` when a pivot is exactly zero or not finite.
    #[inline]
    #[allow(clippy::needless_range_loop)] // constant index ranges: the loops unroll
    pub fn new(m: &Matrix4<f64>) -> Option<Self> {
        let mut a = [[0.0f64; 4]; 4];
        for (r, row) in a.iter_mut().enumerate() {
            for (c, v) in row.iter_mut().enumerate() {
                *v = m[(r, c)];
            }
        }
        let mut perm = [0, 1, 2, 3];
        for k in 0..4 {
            let mut p = k;
            for r in k + 1..4 {
                if a[r][k].abs() > a[p][k].abs() {
                    p = r;
                }
            }
            a.swap(k, p);
            perm.swap(k, p);
            let piv = a[k][k];
            if piv == 0.0 || !piv.is_finite() {
                return None;
            }
            let inv = 1.0 / piv;
            a[k][k] = inv;
            for r in k + 1..4 {
                let f = a[r][k] * inv;
                a[r][k] = f;
                for c in k + 1..4 {
                    a[r][c] -= f * a[k][c];
                }
            }
        }
        Some(Lu4 { a, perm })
    }

    /// x with m x = b.
    #[inline]
    #[allow(clippy::needless_range_loop)]
    pub fn solve(&self, b: &Vector4<f64>) -> Vector4<f64> {
        let a = &self.a;
        let mut y = [0.0f64; 4];
        for k in 0..4 {
            let mut s = b[self.perm[k]];
            for c in 0..k {
                s -= a[k][c] * y[c];
            }
            y[k] = s;
        }
        let mut x = Vector4::zeros();
        for k in (0..4).rev() {
            let mut s = y[k];
            for c in k + 1..4 {
                s -= a[k][c] * x[c];
            }
            x[k] = s * a[k][k];
        }
        x
    }
}

/// Solves `m x = b` for a 4×4 system ([`Lu4`]). `None` when a pivot is exactly zero or not
/// finite.
#[inline]
pub fn solve4(m: &Matrix4<f64>, b: &Vector4<f64>) -> Option<Vector4<f64>> {
    Lu4::new(m).map(|lu| lu.solve(b))
}

/// `t^k` for an integer `k`: the small exponents unrolled in exactly the order of
/// `f64::powi`'s square-and-multiply (so the results are bit-identical to it, without the call).
#[inline]
pub fn ipow(t: f64, k: i32) -> f64 {
    match k {
        0 => 1.0,
        1 => t,
        2 => t * t,
        3 => t * (t * t),
        4 => {
            let s = t * t;
            s * s
        }
        5 => {
            let s = t * t;
            t * (s * s)
        }
        6 => {
            let s = t * t;
            s * (s * s)
        }
        8 => {
            let s = t * t;
            let q = s * s;
            q * q
        }
        _ => t.powi(k),
    }
}

/// `t^k` for a non-negative base, with integer fast path when the exponent is integral.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Power {
    pub value: f64,
    int: Option<i32>,
    /// value = num / den with den ∈ {2, 3, 4}: t^value = (t^(1/den))^num by sqrt / cbrt.
    frac: Option<(i32, u8)>,
}

impl Power {
    pub fn new(value: f64) -> Self {
        let near_int = |x: f64| {
            let r = x.round();
            ((x - r).abs() < 1e-12 && r.abs() < 1000.0).then_some(r as i32)
        };
        let int = near_int(value);
        let frac = if int.is_some() {
            None
        } else {
            [2u8, 3, 4]
                .into_iter()
                .find_map(|den| near_int(value * den as f64).map(|num| (num, den)))
        };
        Power { value, int, frac }
    }
    /// The exponent when it is an integer.
    #[inline]
    pub fn int(&self) -> Option<i32> {
        self.int
    }
    #[inline(always)]
    pub fn pow(&self, t: f64) -> f64 {
        // The integer exponents (every N of the study) inline; the rest out of line.
        match self.int {
            Some(k) => ipow(t, k),
            None => self.pow_fractional(t),
        }
    }
    #[inline(never)]
    fn pow_fractional(&self, t: f64) -> f64 {
        match self.frac {
            Some((num, den)) => {
                let root = match den {
                    2 => t.sqrt(),
                    3 => cbrt(t),
                    _ => t.sqrt().sqrt(),
                };
                ipow(root, num)
            }
            None if t == 0.0 => {
                if self.value > 0.0 {
                    0.0
                } else {
                    1.0
                }
            }
            None => t.powf(self.value),
        }
    }
}
