# One multi-sphere clump hits a plane face first (the study's scene 1, MS variant), as Yade
# runs it: `yade -n -j1 -x ms_impact.py PARAMS.json` in the folder the results go to.
#
# PARAMS.json (the driver, dem_shapes.bench.peers_yade, writes it): the members' centres in the
# clump's frame ("centres", m) and radii ("radii", m), the clump's mass and principal inertia
# ("mass", "inertia"; null keeps Yade's own), "discretization" (Yade's mass integration, 0: the
# members' sum), the particle and wall materials, "restitution" and "speed", "gap", "dt",
# "max_steps". Writes impact.json: the series from the first step in contact to the first step
# out, the clump's mass and inertia as Yade computed them and as used, and the timing.
import json
import math
import sys
import time

p = json.load(open(sys.argv[1]))
nu = p["poisson"]

# Materials: Yade's FrictMat takes Young's modulus; Y = 2 G (1 + nu) as the engine's.
mat_p = O.materials.append(
    FrictMat(young=2 * p["shear_modulus_particle"] * (1 + nu), poisson=nu, density=p["density"],
             frictionAngle=0.0)
)
mat_w = O.materials.append(
    FrictMat(young=2 * p["shear_modulus_wall"] * (1 + nu), poisson=nu, density=p["density"],
             frictionAngle=0.0)
)

# The plane z = 0 and the clump, its lowest point `gap` above the plane, moving down.
O.bodies.append(utils.wall(0.0, axis=2, sense=1, material=mat_w))
r_low = -min(c[2] - r for c, r in zip(p["centres"], p["radii"]))  # lowest point below the centre
z0 = r_low + p["gap"]
members = [
    sphere((c[0], c[1], c[2] + z0), r, material=mat_p) for c, r in zip(p["centres"], p["radii"])
]
cid, mids = O.bodies.appendClumped(members, discretization=p["discretization"])
clump = O.bodies[cid]
yade_mass = clump.state.mass
yade_inertia = list(clump.state.inertia)
if p.get("mass") is not None:  # the engine's exact union mass and inertia, for the same body
    clump.state.mass = p["mass"]
    clump.state.inertia = Vector3(*p["inertia"])
clump.state.vel = Vector3(0, 0, -p["speed"])

# Hertz-Mindlin with viscous damping from the restitution, Yade's rule: c_n = 2 beta_n
# sqrt(m S_n), beta_n the ratio that gives e for a normal force clamped at zero (Thornton et al.
# 2013), m the member sphere's mass (a plane contact) or the members' reduced mass, not the
# clump's; frictionless, as the scene; NewtonIntegrator's numerical damping (default 0.2) off.
O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()]),
    InteractionLoop(
        [Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()],
        [Ip2_FrictMat_FrictMat_MindlinPhys(
            en=MatchMaker(matches=((mat_p, mat_w, p["restitution"]),
                                   (mat_p, mat_p, p["restitution"]))),
            frictAngle=MatchMaker(matches=((mat_p, mat_w, 0.0), (mat_p, mat_p, 0.0))),
        )],
        [Law2_ScGeom_MindlinPhys_Mindlin()],
    ),
    NewtonIntegrator(damping=0.0, gravity=(0, 0, 0)),
]
O.dt = p["dt"]


def touching():
    return sum(1 for i in O.interactions if i.isReal)


t, vz, w, n_c = [], [], [], []
t_first = None
loop = 0.0
radius_used = None
for _ in range(p["max_steps"]):
    s0 = time.perf_counter()
    O.step()
    loop += time.perf_counter() - s0
    n = touching()
    if n and t_first is None:
        t_first = O.time - O.dt
        i0 = [i for i in O.interactions if i.isReal][0]
        radius_used = [i0.geom.refR1, i0.geom.refR2]  # the radii Yade's stiffness takes
    if t_first is not None:
        t.append(O.time - t_first)
        vz.append(clump.state.vel[2])
        w.append(list(clump.state.angVel))
        n_c.append(n)
        if n == 0:
            break

json.dump(
    {
        "time": t,
        "vz": vz,
        "angular_velocity": w,
        "contacts": n_c,
        "ended": bool(n_c and n_c[-1] == 0),
        "yade_mass": yade_mass,
        "yade_inertia": yade_inertia,
        "mass": clump.state.mass,
        "inertia": list(clump.state.inertia),
        "member_mass": O.bodies[mids[0]].state.mass,
        "contact_radii": radius_used,
        "steps": O.iter,
        "loop_seconds": loop,
    },
    open("impact.json", "w"),
)
