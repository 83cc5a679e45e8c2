"""The Rayleigh time computed by hand, independently of the engine, and a loaded cluster whose
stability limit lies below it, for the time-step tests."""

import math
import warnings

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


def loaded_cluster(dt: float) -> ds.World:
    """MS(64) face down on a floor under 1000 g (its sub-sphere contacts as loaded as in a
    consolidated cell), e_pw = 0.15, settled at a small step and then set to ``dt``: 16 damped
    contacts in parallel, whose stability limit lies below the Rayleigh-based step."""
    w = ds.World(dt=2e-7, gravity=(0.0, 0.0, -9810.0))
    mp, mw = ds.materials.setup(w)
    w.set_pair(mp, mw, 0.15, 0.5)
    w.add_particles(w.add_shape(ds.MultiSphere.cube(4, 2e-3)), mp, [[0, 0, 1e-3]])
    w.add_plane((0, 0, 0), (0, 0, 1), mw)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        w.step(20_000)
    w.dt = dt
    return w
