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
    #[inline]
    pub fn pow(&self, t: f64) -> f64 {
        match self.int {
            Some(0) => 1.0,
            Some(1) => t,
            Some(k) => ipow(t, k),
            None => match self.frac {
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
            },
        }
    }
}
