"""The study's materials (Soltanbeigi et al. 2018, Table 1) and a helper that sets them up."""

from __future__ import annotations

from dataclasses import asdict, dataclass

from .world import World


@dataclass(frozen=True)
class StudyMaterials:
    density: float = 4100.0
    friction_pp: float = 0.56
    friction_pw: float = 0.45
    restitution_pp: float = 0.15
    restitution_pw: float = 0.5
    poisson: float = 0.25
    shear_modulus_particle: float = 1e7
    shear_modulus_wall: float = 1e10
    dt: float = 2e-6

    def as_dict(self) -> dict[str, float]:
        return asdict(self)


TABLE1 = StudyMaterials()


def setup(
    world: World, m: StudyMaterials = TABLE1, density: float | None = None
) -> tuple[int, int]:
    """Add the particle and wall materials and their pair parameters; returns their ids."""
    rho = m.density if density is None else density
    mp = world.add_material(density=rho, poisson=m.poisson, shear_modulus=m.shear_modulus_particle)
    mw = world.add_material(density=rho, poisson=m.poisson, shear_modulus=m.shear_modulus_wall)
    world.set_pair(mp, mp, m.restitution_pp, m.friction_pp)
    world.set_pair(mp, mw, m.restitution_pw, m.friction_pw)
    world.set_pair(mw, mw, m.restitution_pw, m.friction_pw)
    return mp, mw
