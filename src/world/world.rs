//! The world: its state ([`World`]) and the shapes it holds ([`ShapeEntry`]), with the
//! methods that add to it and read it.

use super::contact_list::ContactList;
use super::effects::Effects;
use super::particles::Particles;
use super::settings::{ContactSettings, StepStats};
use super::time_step::TimeStep;
use crate::apparatus::periodic::Periodic;
use crate::apparatus::removal::Removal;
use crate::apparatus::wall::Wall;
use crate::contact::key::ContactKey;
use crate::dynamics::DofLocks;
use crate::error::{check_finite_vec, check_positive, DemError, DemResult};
use crate::material::{Material, MaterialTable, PairSpec};
use crate::math::{Quat, Vec3};
use crate::pipeline::buffers::StepBuffers;
use crate::pipeline::history::HistoryStore;
use crate::pipeline::neighbour_list::NeighbourList;
use crate::pipeline::odometer::Odometer;
use crate::shape::Shape;

/// A shape registered in a world, with what the loops need precomputed.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct ShapeEntry {
    pub shape: Shape,
    pub volume: f64,
    pub inertia: crate::math::Vec3,
    pub bounding_radius: f64,
    pub equivalent_radius: f64,
}

/// The simulation world.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct World {
    /// The time step (s): read with [`World::dt`], set with [`World::set_dt`], held against
    /// the stability bounds by `time_step`'s policy.
    pub(crate) dt: f64,
    pub time: f64,
    pub steps: u64,
    pub gravity: Vec3,
    pub settings: ContactSettings,
    pub effects: Effects,
    pub shapes: Vec<ShapeEntry>,
    pub materials: MaterialTable,
    pub particles: Particles,
    pub walls: Vec<Wall>,
    /// Contacts of the last force evaluation of the last `step(n)` call (or `compute_forces`),
    /// sorted by key; the evaluations inside a call keep none (nothing can see them).
    pub contacts: ContactList,
    /// Spring histories of the last force evaluation (only for models that have them).
    pub history: HistoryStore,
    /// Separating axes (world frame) of the SQ–SQ pairs the last evaluation proved apart, sorted
    /// by key: next step the pair is first tested along its axis (see `contact/separation.rs`).
    pub separations: Vec<(ContactKey, Vec3)>,
    /// The budget of each entry of `separations` (see `contact/separation.rs`). Not checkpointed: a
    /// resumed run tests every cached axis exactly once (the same contacts either way).
    #[serde(skip)]
    pub(crate) separation_budgets: Vec<f64>,
    /// Whether this evaluation may use `separation_budgets` (kept against the odometers'
    /// readings since they last started).
    #[serde(skip)]
    pub(crate) budgets_valid: bool,
    /// Each particle's odometer (empty: no budgets).
    #[serde(skip)]
    pub(crate) odometer: Odometer,
    /// Last evaluation's lists, kept for the next one to fill (see `StepBuffers`).
    #[serde(skip)]
    pub(crate) spare: StepBuffers,
    pub stats: StepStats,
    pub neighbours: NeighbourList,
    /// Periodic axes (see `apparatus/periodic.rs`).
    pub periodic: Periodic,
    /// The id the next added particle gets.
    pub next_id: u64,
    /// Removal rules and the log of removed particles (see `apparatus/removal_control.rs`).
    pub removal: Removal,
    pub(crate) forces_valid: bool,
    /// For tests and benchmarks: make every multi-sphere's sub-sphere centres on the spot for
    /// each pair and wall, as the narrow phase did before the contact pass cached them once per
    /// pass (`StepBuffers::ms_world`). The results are the same bit for bit (tested).
    #[serde(skip)]
    #[doc(hidden)]
    pub ms_centres_uncached: bool,
    /// The time the springs advance by in the current force evaluation: dt in a step, 0 in a
    /// re-evaluation at an unchanged time (after a set_* call), which must not advance them.
    pub(crate) spring_dt: f64,
    /// How dt is checked against the stability bounds, and the record of those checks (see
    /// `time_step.rs`). Not checkpointed: a run setting, like the thread count.
    #[serde(skip)]
    pub(crate) time_step: TimeStep,
}

impl World {
    pub fn new(dt: f64, gravity: Vec3) -> DemResult<Self> {
        check_positive("dt", dt)?;
        check_finite_vec("gravity", gravity.as_slice())?;
        Ok(World {
            dt,
            time: 0.0,
            steps: 0,
            gravity,
            settings: ContactSettings::default(),
            effects: Effects::default(),
            shapes: Vec::new(),
            materials: MaterialTable::default(),
            particles: Particles::default(),
            walls: Vec::new(),
            contacts: ContactList::default(),
            history: HistoryStore::default(),
            separations: Vec::new(),
            separation_budgets: Vec::new(),
            budgets_valid: false,
            odometer: Odometer::default(),
            spare: Default::default(),
            stats: StepStats::default(),
            neighbours: Default::default(),
            periodic: Default::default(),
            next_id: 0,
            removal: Default::default(),
            forces_valid: false,
            ms_centres_uncached: false,
            spring_dt: 0.0,
            time_step: TimeStep::default(),
        })
    }

    /// Choose the physics of the scene (see [`Effects`]).
    ///
    /// Setting the effects the world already has changes nothing: the forces stay valid (see
    /// [`World::set_pair`]).
    pub fn set_effects(&mut self, effects: Effects) -> DemResult<()> {
        effects.validate()?;
        if effects != self.effects {
            self.effects = effects;
            self.forces_valid = false;
        }
        Ok(())
    }

    /// The time step (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Set the time step (s); with the adaptive policy, the largest step it may take.
    pub fn set_dt(&mut self, dt: f64) -> DemResult<()> {
        self.dt = check_positive("dt", dt)?;
        Ok(())
    }

    /// The time-step policy and the record of its checks.
    pub fn time_step(&self) -> &TimeStep {
        &self.time_step
    }

    /// Mutable access to the time-step policy and record (`set_policy`, `take_notices`).
    pub fn time_step_mut(&mut self) -> &mut TimeStep {
        &mut self.time_step
    }

    pub fn add_material(&mut self, m: Material) -> usize {
        self.forces_valid = false;
        self.materials.add(m)
    }

    /// Set the restitution and friction of a material pair. Setting the spec the pair already
    /// has changes nothing: the forces stay valid. (A scene resumed from a checkpoint sets its
    /// pairs again; had that forced a re-evaluation of the restored forces, with the end-of-step
    /// velocities in place of the half-step ones they were made with, the resumed run would
    /// leave the uninterrupted one at the first step.)
    pub fn set_pair(&mut self, a: usize, b: usize, spec: PairSpec) -> DemResult<()> {
        let n = self.materials.len();
        let unchanged = a < n && b < n && self.materials.pair_spec(a, b) == spec;
        self.materials.set_pair(a, b, spec)?;
        if !unchanged {
            self.forces_valid = false;
        }
        Ok(())
    }

    pub fn add_shape(&mut self, shape: Shape) -> usize {
        let entry = ShapeEntry {
            volume: shape.volume(),
            inertia: shape.principal_inertia(),
            bounding_radius: shape.bounding_radius(),
            equivalent_radius: shape.equivalent_radius(),
            shape,
        };
        self.shapes.push(entry);
        self.shapes.len() - 1
    }

    fn check_material(&self, name: &str, m: usize) -> DemResult<()> {
        if m >= self.materials.len() {
            return Err(DemError::invalid(
                name,
                m,
                &format!(
                    "must be an existing material id in [0, {})",
                    self.materials.len()
                ),
            ));
        }
        Ok(())
    }

    /// Add one particle; returns its id.
    pub fn add_particle(
        &mut self,
        shape: usize,
        material: usize,
        pos: Vec3,
        quat: Quat,
        vel: Vec3,
        omega: Vec3,
    ) -> DemResult<usize> {
        if shape >= self.shapes.len() {
            return Err(DemError::invalid(
                "shape",
                shape,
                &format!("must be an existing shape id in [0, {})", self.shapes.len()),
            ));
        }
        self.check_material("material", material)?;
        check_finite_vec("position", pos.as_slice())?;
        check_finite_vec("velocity", vel.as_slice())?;
        check_finite_vec("angular_velocity", omega.as_slice())?;
        check_finite_vec("orientation", quat.coords.as_slice())?;
        let se = &self.shapes[shape];
        let rho = self.materials.materials[material].density;
        let p = &mut self.particles;
        p.pos.push(pos);
        p.quat.push(quat);
        p.vel.push(vel);
        p.omega.push(omega);
        p.force.push(Vec3::zeros());
        p.torque.push(Vec3::zeros());
        p.shape.push(shape as u32);
        p.material.push(material as u32);
        p.mass.push(rho * se.volume);
        p.inertia.push(se.inertia * rho);
        p.locks.push(DofLocks::default());
        let mut image = [0; 3];
        self.periodic
            .wrap(p.pos.last_mut().expect("pushed"), &mut image);
        p.image.push(image);
        p.id.push(self.next_id);
        self.next_id += 1;
        self.forces_valid = false;
        Ok(p.pos.len() - 1)
    }

    pub fn add_wall(&mut self, wall: Wall) -> DemResult<usize> {
        self.check_material("material", wall.material as usize)?;
        self.walls.push(wall);
        self.forces_valid = false;
        Ok(self.walls.len() - 1)
    }

    pub fn check_particle(&self, i: usize) -> DemResult<()> {
        if i >= self.particles.len() {
            return Err(DemError::invalid(
                "index",
                i,
                &format!(
                    "must be an existing particle id in [0, {})",
                    self.particles.len()
                ),
            ));
        }
        Ok(())
    }

    pub fn set_locks(&mut self, i: usize, locks: DofLocks) -> DemResult<()> {
        self.check_particle(i)?;
        self.particles.locks[i] = locks;
        Ok(())
    }

    /// Mark state as changed from outside (positions, velocities): forces are recomputed.
    pub fn invalidate(&mut self) {
        self.forces_valid = false;
        self.neighbours.invalidate();
    }

    /// The smallest Rayleigh time over the particles: π R sqrt(ρ/G) / (0.1631 ν + 0.8766), R the
    /// shape's [`Shape::rayleigh_radius`]. (It was the volume-equivalent radius, twice the
    /// sub-sphere radius of the study's clusters: 0.9 × 0.2 of that Rayleigh time, 1e-5 s,
    /// let a loaded MS(8) packing creep and rattle — mean |ω| 30 rad/s in a sheared cell
    /// against 4.6 at 2e-6 s, and a consolidated one kept sinking; at 5e-6 s it came to rest.)
    pub fn rayleigh_time(&self) -> f64 {
        // Once per shape (a cluster's is a scan of its spheres), not once per particle.
        let radii: Vec<f64> = self
            .shapes
            .iter()
            .map(|s| s.shape.rayleigh_radius())
            .collect();
        let mut t = f64::INFINITY;
        for i in 0..self.particles.len() {
            let m = &self.materials.materials[self.particles.material[i] as usize];
            let r = radii[self.particles.shape[i] as usize];
            let tr = std::f64::consts::PI * r * (m.density / m.shear_modulus()).sqrt()
                / (0.1631 * m.poisson + 0.8766);
            t = t.min(tr);
        }
        t
    }

    /// Total kinetic energy (translational + rotational).
    pub fn kinetic_energy(&self) -> f64 {
        let p = &self.particles;
        (0..p.len())
            .map(|i| {
                let wb = p.quat[i].inverse_transform_vector(&p.omega[i]);
                0.5 * p.mass[i] * p.vel[i].norm_squared()
                    + 0.5 * wb.component_mul(&p.inertia[i]).dot(&wb)
            })
            .sum()
    }
}
