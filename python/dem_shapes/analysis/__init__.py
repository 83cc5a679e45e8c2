"""Analysis of simulation output on plain numpy arrays (docs/scenes.md): heap angle, porosity,
cumulative rotation, shear strength, discharge and Beverloo fits, coarse-grained fields."""

from .coarse import CoarseFields, Grid, Snapshot, coarse_grain, particle_average
from .discharge import (
    BeverlooFit,
    FlowRate,
    beverloo_fit,
    beverloo_rate,
    bulk_density,
    cumulative_discharge,
    steady_flow_rate,
)
from .heap import HeapProfile, ReposeFit, angle_of_repose, heap_profile
from .kernels import Kernel, gaussian, lucy, make_kernel
from .porosity import porosity, porosity_from_lid, relative_change_percent, sample_volume
from .rotation import (
    Distribution,
    cumulative_rotation,
    cumulative_rotation_from_orientations,
    distribution,
    rotation_increments,
)
from .shear import (
    CELL_WALLS,
    CellForceBalance,
    ShearStrength,
    cell_force_balance,
    shear_strength,
    shear_stress,
)

__all__ = [
    "BeverlooFit",
    "CoarseFields",
    "Distribution",
    "FlowRate",
    "Grid",
    "HeapProfile",
    "Kernel",
    "ReposeFit",
    "ShearStrength",
    "Snapshot",
    "angle_of_repose",
    "beverloo_fit",
    "beverloo_rate",
    "coarse_grain",
    "bulk_density",
    "cumulative_discharge",
    "cumulative_rotation",
    "cumulative_rotation_from_orientations",
    "distribution",
    "gaussian",
    "heap_profile",
    "lucy",
    "make_kernel",
    "rotation_increments",
    "particle_average",
    "porosity",
    "porosity_from_lid",
    "relative_change_percent",
    "sample_volume",
    "shear_strength",
    "CELL_WALLS",
    "CellForceBalance",
    "cell_force_balance",
    "shear_stress",
    "steady_flow_rate",
]
