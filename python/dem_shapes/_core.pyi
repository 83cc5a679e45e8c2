"""Type stubs of the Rust extension module ``dem_shapes._core``."""

import os
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

__version__: str

F64 = NDArray[np.float64]

class Sphere:
    def __init__(self, radius: float) -> None: ...
    @property
    def radius(self) -> float: ...
    @property
    def volume(self) -> float: ...
    @property
    def principal_inertia(self) -> list[float]: ...
    @property
    def bounding_radius(self) -> float: ...
    @property
    def label(self) -> str: ...

class Superquadric:
    def __init__(
        self,
        half_lengths: tuple[float, float, float] | list[float],
        blockiness: tuple[float, float] | list[float],
    ) -> None: ...
    @staticmethod
    def cube(r: float, n: float) -> Superquadric: ...
    @property
    def half_lengths(self) -> list[float]: ...
    @property
    def blockiness(self) -> list[float]: ...
    @property
    def volume(self) -> float: ...
    @property
    def principal_inertia(self) -> list[float]: ...
    @property
    def bounding_radius(self) -> float: ...
    @property
    def label(self) -> str: ...
    @property
    def obb_half_extents(self) -> list[float]: ...
    def shape_function(self, points: F64) -> F64: ...
    def normal(self, points: F64) -> F64: ...
    def principal_curvatures(self, points: F64) -> F64: ...
    def radial_point(self, directions: F64) -> F64: ...
    def support_point(self, direction: tuple[float, float, float] | list[float]) -> list[float]: ...

class MultiSphere:
    def __init__(self, centres: F64, radii: F64) -> None: ...
    @staticmethod
    def cube(k: int, edge: float, hollow: bool = False) -> MultiSphere: ...
    @property
    def centres(self) -> F64: ...
    @property
    def radii(self) -> F64: ...
    @property
    def n_spheres(self) -> int: ...
    @property
    def volume(self) -> float: ...
    @property
    def volume_with_void(self) -> float: ...
    @property
    def void_volume(self) -> float: ...
    @property
    def mass_rel_error(self) -> float: ...
    @property
    def principal_inertia(self) -> list[float]: ...
    @property
    def bounding_radius(self) -> float: ...
    @property
    def obb_half_extents(self) -> list[float]: ...
    @property
    def label(self) -> str: ...

class World:
    def __init__(
        self,
        dt: float,
        gravity: tuple[float, float, float] | list[float] = (0.0, 0.0, 0.0),
        time_step: Literal["fixed", "warn", "refuse", "adaptive"] = "warn",
    ) -> None: ...
    dt: float
    time_step: Literal["fixed", "warn", "refuse", "adaptive"]
    def time_step_record(self) -> dict[str, Any]:
        """``last_check`` ((step, dt, limit) or None), ``ratio_max`` (largest dt / limit since
        world step ``ratio_since``; NaN: none), ``changes`` ((time, new dt) rows, (k, 2))."""
    def reset_time_step_record(self, since: int) -> None: ...
    def take_time_step_notices(self) -> list[str]: ...
    def check_stability_limit(self) -> float:
        """The contacts' stability limit now, recorded and acted on by the policy."""
    @property
    def time(self) -> float: ...
    @property
    def steps(self) -> int: ...
    @property
    def n_particles(self) -> int: ...
    @property
    def gravity(self) -> list[float]: ...
    def add_material(
        self,
        density: float,
        poisson: float,
        young: float | None = None,
        shear_modulus: float | None = None,
    ) -> int: ...
    def set_pair(
        self,
        material_a: int,
        material_b: int,
        restitution: float,
        friction: float,
        rolling_friction: float = 0.0,
    ) -> None: ...
    def set_effects(
        self,
        tangential: Literal["history", "no_history", "none", "history_liggghts"] = "history",
        rolling: Literal["none", "cdt", "epsd", "cdt_liggghts"] = "none",
        rolling_damping: float = 0.3,
        rotation: bool = True,
    ) -> None: ...
    def effects(self) -> dict[str, Any]: ...
    def max_pair_friction(self) -> tuple[float, float]: ...
    def history_sizes(self) -> tuple[int, int]: ...
    def add_shape(self, shape: Sphere | Superquadric | MultiSphere) -> int:
        """Register a shape for particles to use; returns its shape id (0, 1, … in the order
        added), the ``shape`` of ``add_particles``."""
    def add_particles(
        self,
        shape: int,
        material: int,
        positions: F64,
        quaternions: F64 | None = None,
        velocities: F64 | None = None,
        angular_velocities: F64 | None = None,
    ) -> NDArray[np.int64]: ...
    def add_plane(
        self, point: tuple[float, float, float], normal: tuple[float, float, float], material: int
    ) -> int: ...
    def add_box(
        self,
        lo: tuple[float, float, float] | list[float],
        hi: tuple[float, float, float] | list[float],
        material: int,
        inside: bool = True,
    ) -> int: ...
    def add_cylinder(
        self,
        base_point: tuple[float, float, float] | list[float],
        axis: tuple[float, float, float] | list[float],
        radius: float,
        height: float,
        material: int,
        closed_bottom: bool = False,
        closed_top: bool = False,
    ) -> int: ...
    def add_cone(
        self,
        base_point: tuple[float, float, float] | list[float],
        axis: tuple[float, float, float] | list[float],
        r_bottom: float,
        r_top: float,
        height: float,
        material: int,
        closed_bottom: bool = False,
        closed_top: bool = False,
    ) -> int: ...
    def add_mesh(self, vertices: F64, triangles: NDArray[np.int64], material: int) -> int: ...
    def add_mesh_stl(
        self,
        path: str,
        material: int,
        scale: float = 1.0,
        offset: tuple[float, float, float] | list[float] = ...,
    ) -> int: ...
    @property
    def n_walls(self) -> int: ...
    def set_wall_motion(
        self,
        id: int,
        velocity: list[float] = ...,
        angular_velocity: list[float] = ...,
        axis_point: list[float] | None = None,
        table: F64 | None = None,
    ) -> None: ...
    def set_wall_servo(
        self,
        id: int,
        axis: tuple[float, float, float] | list[float],
        kp: float,
        v_max: float,
        ki: float = 0.0,
        kd: float = 0.0,
        target_force: float | None = None,
        target_stress: float | None = None,
        area: float | None = None,
    ) -> None: ...
    def remove_wall_servo(self, id: int) -> None:
        """Stop the servo of wall ``id`` (``set_wall_servo``): the wall no longer moves to hold
        a load."""
    def wall_servo_state(self, id: int) -> dict[str, Any] | None: ...
    def set_wall_active(self, id: int, active: bool, time: float | None = None) -> None: ...
    @property
    def wall_active(self) -> list[bool]: ...
    def set_wall_torque_point(
        self, id: int, point: tuple[float, float, float] | list[float]
    ) -> None: ...
    @property
    def wall_positions(self) -> F64: ...
    @property
    def wall_velocities(self) -> F64: ...
    @property
    def wall_quaternions(self) -> F64: ...
    def set_locks(
        self, ids: NDArray[np.int64], translation: list[bool] = ..., rotation: bool = False
    ) -> None: ...
    def step(self, n: int) -> None: ...
    @property
    def positions(self) -> F64: ...
    @property
    def velocities(self) -> F64: ...
    @property
    def angular_velocities(self) -> F64: ...
    @property
    def forces(self) -> F64: ...
    @property
    def torques(self) -> F64: ...
    @property
    def quaternions(self) -> F64: ...
    @property
    def masses(self) -> F64: ...
    @property
    def principal_inertias(self) -> F64: ...
    @property
    def shape_ids(self) -> NDArray[np.uint32]: ...
    def set_positions(self, ids: NDArray[np.int64], values: F64) -> None:
        """Set the centres (k, 3), m, of the particles ``ids`` (k,); contact history is kept."""
    def set_velocities(self, ids: NDArray[np.int64], values: F64) -> None:
        """Set the translational velocities (k, 3), m/s, of the particles ``ids`` (k,)."""
    def set_angular_velocities(self, ids: NDArray[np.int64], values: F64) -> None: ...
    def set_quaternions(self, ids: NDArray[np.int64], values: F64) -> None: ...
    ms_rule: Literal["standard", "advanced"]
    def set_curvature(self, mode: Literal["mean", "gaussian"], limit_factor: float) -> None: ...
    def set_newton(self, tolerance: float, max_iterations: int = 60) -> None: ...
    def set_contact_method(
        self, method: Literal["tracked", "midway"], tolerance: float = 1e-10
    ) -> None: ...
    def config(self) -> dict[str, Any]: ...
    def contacts(self) -> dict[str, NDArray[Any]]: ...
    @property
    def wall_forces(self) -> F64: ...
    @property
    def wall_torques(self) -> F64: ...
    def stats(self) -> dict[str, int]:
        """Counters of the last force evaluation: candidate_pairs, contacts, newton_solves,
        newton_iterations (Newton and chord steps of every solve), newton_max_iterations,
        newton_fallbacks, tracked_short_paths (solves the tracked correction settled alone; 0
        right after ``load_checkpoint``, which does not store it), separation_budget_skips,
        separation_support_tests."""
    def rayleigh_time(self) -> float: ...
    def kinetic_energy(self) -> float:
        """Total kinetic energy of the particles, translational + rotational (J)."""
    def stability_limit(self) -> dict[str, float]: ...
    def compute_forces(self) -> None: ...
    def save_checkpoint(self, path: str | os.PathLike[str]) -> None: ...
    def load_checkpoint(self, path: str | os.PathLike[str]) -> None: ...
    # Periodic boundaries, insertion, removal (src/python/scene_tools.rs).
    def set_periodic(self, axis: int, lo: float, hi: float) -> None: ...
    def clear_periodic(self, axis: int) -> None:
        """Make ``axis`` (0, 1, 2) non-periodic again (undo ``set_periodic``)."""
    def periodic(self) -> list[tuple[float, float] | None]: ...
    @property
    def unwrapped_positions(self) -> F64: ...
    @property
    def images(self) -> NDArray[np.int64]: ...
    @property
    def ids(self) -> NDArray[np.uint64]: ...
    def insert_random(
        self,
        shape: int,
        material: int,
        n: int,
        region: Region,
        seed: int = 0,
        max_attempts: int = 1000,
    ) -> NDArray[np.int64]: ...
    def initial_overlaps(self, first: int = 0, fraction: float = 0.05) -> dict[str, NDArray[Any]]:
        """Overlaps of the particles from ``first`` on (with each other, the particles before
        them and the active walls) above ``fraction`` × the smaller equivalent radius: arrays
        ``i``, ``j`` (−1 for a wall), ``wall`` (−1 for a pair), ``overlap`` (m), ``ratio``."""
    def candidate_overlaps(
        self,
        shape: int,
        material: int,
        positions: F64,
        quaternions: F64 | None = None,
        fraction: float = 0.05,
    ) -> dict[str, NDArray[Any]]:
        """``initial_overlaps`` of particles at these poses as if added now, without adding
        them (the world is left as it was)."""
    def remove_in_region(self, region: Region, inside: bool = True) -> int: ...
    def remove_particles(self, ids: NDArray[np.int64]) -> int: ...
    def add_removal_rule(self, region: Region, inside: bool = True, every: int = 1) -> int: ...
    def clear_removal_rules(self) -> None: ...
    def removed_log(self) -> dict[str, NDArray[Any]]: ...
    @property
    def removed_mass(self) -> float: ...
    @property
    def total_mass(self) -> float: ...

class Region:
    """A region for insertion and removal; cylinders and frusta are vertical (z axis)."""

    @staticmethod
    def box(
        lo: tuple[float, float, float] | list[float], hi: tuple[float, float, float] | list[float]
    ) -> Region: ...
    @staticmethod
    def cylinder(
        centre: tuple[float, float] | list[float], radius: float, z0: float, z1: float
    ) -> Region: ...
    @staticmethod
    def frustum(
        centre: tuple[float, float] | list[float], z0: float, z1: float, r0: float, r1: float
    ) -> Region: ...
    @staticmethod
    def half_space(
        point: tuple[float, float, float] | list[float],
        normal: tuple[float, float, float] | list[float],
    ) -> Region: ...
    def contains(self, points: F64) -> NDArray[np.bool_]: ...

def sq_contact(
    shape_a: Superquadric,
    pos_a: list[float] | tuple[float, float, float],
    quat_a: list[float] | tuple[float, float, float, float],
    shape_b: Superquadric,
    pos_b: list[float] | tuple[float, float, float],
    quat_b: list[float] | tuple[float, float, float, float],
    tolerance: float = 1e-10,
    max_iterations: int = 60,
    repeat: int = 1,
    warm_point: list[float] | tuple[float, float, float] | None = None,
    warm_lambda: float = 1.0,
    method: Literal["tracked", "midway"] = "tracked",
    tracked_tolerance: float = 1e-10,
) -> dict[str, Any] | None:
    """The engine's SQ–SQ contact (normal A → B): point, normal, overlap, radius_a, radius_b,
    iterations (Newton and chord steps), converged, fallback, short_path (the tracked
    correction settled it alone), midway, lambda, seconds (mean per query over ``repeat``).
    ``method`` acts only with a warm start (see ``World.set_contact_method``)."""

def sq_plane_contact(
    shape: Superquadric,
    pos: list[float] | tuple[float, float, float],
    quat: list[float] | tuple[float, float, float, float],
    point: list[float] | tuple[float, float, float],
    normal: list[float] | tuple[float, float, float],
) -> dict[str, Any] | None:
    """The engine's SQ–plane contact (normal SQ → wall): point, normal, overlap, radius_a."""
