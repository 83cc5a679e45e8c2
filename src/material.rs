//! Materials and the per-pair contact parameters of the spec's §3 and Table 1.

use crate::error::{check_positive, check_range, DemError, DemResult};

/// An elastic material. Walls have materials too (their density is unused).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Material {
    pub density: f64,
    pub young: f64,
    pub poisson: f64,
}

impl Material {
    /// From Young's modulus and Poisson's ratio.
    pub fn new(density: f64, young: f64, poisson: f64) -> DemResult<Self> {
        check_positive("density", density)?;
        check_positive("young", young)?;
        check_range("poisson", poisson, -0.99, 0.499)?;
        Ok(Material {
            density,
            young,
            poisson,
        })
    }
    /// From the shear modulus: Y = 2G(1 + ν).
    pub fn from_shear(density: f64, shear: f64, poisson: f64) -> DemResult<Self> {
        check_positive("shear_modulus", shear)?;
        check_range("poisson", poisson, -0.99, 0.499)?;
        Self::new(density, 2.0 * shear * (1.0 + poisson), poisson)
    }
    pub fn shear_modulus(&self) -> f64 {
        self.young / (2.0 * (1.0 + self.poisson))
    }
}

/// What the user sets per material pair.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PairSpec {
    pub restitution: f64,
    pub friction: f64,
    /// Rolling friction coefficient μ_r (used only when a rolling model is on).
    pub rolling_friction: f64,
}

impl PairSpec {
    pub fn new(restitution: f64, friction: f64) -> DemResult<Self> {
        if !(restitution.is_finite() && restitution > 0.0 && restitution <= 1.0) {
            return Err(DemError::invalid(
                "restitution",
                restitution,
                "must lie in (0, 1]",
            ));
        }
        check_range("friction", friction, 0.0, 1e3)?;
        Ok(PairSpec {
            restitution,
            friction,
            rolling_friction: 0.0,
        })
    }
    pub fn with_rolling(mut self, rolling_friction: f64) -> DemResult<Self> {
        self.rolling_friction = check_range("rolling_friction", rolling_friction, 0.0, 10.0)?;
        Ok(self)
    }
}

/// Derived constants of one material pair, precomputed for the force loop.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PairParams {
    /// Effective Young's modulus Y*.
    pub y_eff: f64,
    /// Effective shear modulus G*.
    pub g_eff: f64,
    /// β = ln e / sqrt(ln² e + π²) (≤ 0).
    pub beta: f64,
    pub friction: f64,
    pub restitution: f64,
    pub rolling_friction: f64,
}

impl PairParams {
    pub fn new(m1: &Material, m2: &Material, spec: &PairSpec) -> Self {
        let inv_y =
            (1.0 - m1.poisson * m1.poisson) / m1.young + (1.0 - m2.poisson * m2.poisson) / m2.young;
        let inv_g = 2.0 * (2.0 - m1.poisson) * (1.0 + m1.poisson) / m1.young
            + 2.0 * (2.0 - m2.poisson) * (1.0 + m2.poisson) / m2.young;
        let ln_e = spec.restitution.ln();
        let beta = ln_e / (ln_e * ln_e + std::f64::consts::PI.powi(2)).sqrt();
        PairParams {
            y_eff: 1.0 / inv_y,
            g_eff: 1.0 / inv_g,
            beta,
            friction: spec.friction,
            restitution: spec.restitution,
            rolling_friction: spec.rolling_friction,
        }
    }
}

/// Materials and the symmetric table of pair parameters.
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct MaterialTable {
    pub materials: Vec<Material>,
    specs: Vec<Option<PairSpec>>,
    params: Vec<PairParams>,
}

/// Default pair behaviour when none is set: the study's particle–particle values.
pub const DEFAULT_PAIR: PairSpec = PairSpec {
    restitution: 0.15,
    friction: 0.56,
    rolling_friction: 0.0,
};

impl MaterialTable {
    pub fn add(&mut self, m: Material) -> usize {
        let old_n = self.materials.len();
        self.materials.push(m);
        let n = old_n + 1;
        let mut specs = vec![None; n * n];
        for i in 0..old_n {
            for j in 0..old_n {
                specs[i * n + j] = self.specs[i * old_n + j];
            }
        }
        self.specs = specs;
        self.rebuild();
        n - 1
    }

    pub fn set_pair(&mut self, a: usize, b: usize, spec: PairSpec) -> DemResult<()> {
        let n = self.materials.len();
        for (name, idx) in [("material_a", a), ("material_b", b)] {
            if idx >= n {
                return Err(DemError::invalid(
                    name,
                    idx,
                    &format!("must be an existing material id in [0, {n})"),
                ));
            }
        }
        self.specs[a * n + b] = Some(spec);
        self.specs[b * n + a] = Some(spec);
        self.rebuild();
        Ok(())
    }

    pub fn pair_spec(&self, a: usize, b: usize) -> PairSpec {
        let n = self.materials.len();
        self.specs[a * n + b].unwrap_or(DEFAULT_PAIR)
    }

    fn rebuild(&mut self) {
        let n = self.materials.len();
        self.params = Vec::with_capacity(n * n);
        for i in 0..n {
            for j in 0..n {
                let spec = self.specs[i * n + j].unwrap_or(DEFAULT_PAIR);
                self.params.push(PairParams::new(
                    &self.materials[i],
                    &self.materials[j],
                    &spec,
                ));
            }
        }
    }

    #[inline]
    pub fn params(&self, a: usize, b: usize) -> &PairParams {
        &self.params[a * self.materials.len() + b]
    }

    pub fn len(&self) -> usize {
        self.materials.len()
    }
    /// Largest rolling friction coefficient set on any pair.
    pub fn max_rolling_friction(&self) -> f64 {
        self.params
            .iter()
            .map(|p| p.rolling_friction)
            .fold(0.0, f64::max)
    }
    pub fn is_empty(&self) -> bool {
        self.materials.is_empty()
    }
}
