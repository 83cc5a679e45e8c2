"""The Rayleigh time computed by hand, independently of the engine, for the time-step tests."""

import math

import dem_shapes as ds


def rayleigh_time(r: float) -> float:
    """π r sqrt(ρ/G) / (0.1631 ν + 0.8766) for a sphere of radius r of the study's particle
    material (Table 1)."""
    m = ds.materials.TABLE1
    return (
        math.pi
        * r
        * math.sqrt(m.density / m.shear_modulus_particle)
        / (0.1631 * m.poisson + 0.8766)
    )
