# Multi-sphere clumps settling under gravity in an open box of five planes, as Yade runs it:
# `yade -n -j1 -x ms_packing.py PARAMS.json` in the folder the results go to.
#
# PARAMS.json (the driver, dem_shapes.bench.peers_yade, writes it): "clumps", each clump's
# member centres in the world frame (m) at the start, "radius" of every member (m), the clumps'
# "mass" and principal "inertia" (null keeps Yade's own, from "discretization"), the particle
# and wall materials, the pairs' restitution and friction, "side" of the box (m), "dt",
# "steps" and "every" (the sampling period in steps). Writes packing.json: the series
# (time, kinetic energy, contacts), and at the end the members' centres, the clumps' centres,
# the clump pairs in contact, the walls' vertical load and the timing.
import json
import math
import sys
import time

p = json.load(open(sys.argv[1]))
nu = p["poisson"]
mat_p = O.materials.append(
    FrictMat(young=2 * p["shear_modulus_particle"] * (1 + nu), poisson=nu, density=p["density"],
             frictionAngle=math.atan(p["friction_pp"]))
)
mat_w = O.materials.append(
    FrictMat(young=2 * p["shear_modulus_wall"] * (1 + nu), poisson=nu, density=p["density"],
             frictionAngle=math.atan(p["friction_pw"]))
)

# Floor z = 0 and four sides x, y = 0 and = side; planes without ends, like the engine's.
L = p["side"]
walls = [
    O.bodies.append(utils.wall(0.0, axis=2, sense=1, material=mat_w)),
    O.bodies.append(utils.wall(0.0, axis=0, sense=1, material=mat_w)),
    O.bodies.append(utils.wall(0.0, axis=1, sense=1, material=mat_w)),
    O.bodies.append(utils.wall(L, axis=0, sense=-1, material=mat_w)),
    O.bodies.append(utils.wall(L, axis=1, sense=-1, material=mat_w)),
]

clumps, yade_mass, yade_inertia = [], [], []
for k, centres in enumerate(p["clumps"]):
    cid, _ = O.bodies.appendClumped(
        [sphere(tuple(c), p["radius"], material=mat_p) for c in centres],
        discretization=p["discretization"],
    )
    st = O.bodies[cid].state
    yade_mass.append(st.mass)
    yade_inertia.append(list(st.inertia))
    if p.get("mass") is not None:  # the engine's exact union mass and inertia
        st.mass = p["mass"]
        st.inertia = Vector3(*p["inertia"])
    clumps.append(cid)
clump_of = {}
for cid in clumps:
    for m in O.bodies[cid].shape.members.keys():
        clump_of[m] = cid

# Hertz-Mindlin, damping from the restitution (Yade's own rule, member masses), friction per
# pair; NewtonIntegrator's numerical damping off (its default is 0.2).
pairs = lambda v_pp, v_pw: MatchMaker(matches=((mat_p, mat_p, v_pp), (mat_p, mat_w, v_pw)))
O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()]),
    InteractionLoop(
        [Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()],
        [Ip2_FrictMat_FrictMat_MindlinPhys(
            en=pairs(p["restitution_pp"], p["restitution_pw"]),
            frictAngle=pairs(math.atan(p["friction_pp"]), math.atan(p["friction_pw"])),
        )],
        [Law2_ScGeom_MindlinPhys_Mindlin()],
    ),
    NewtonIntegrator(damping=0.0, gravity=tuple(p["gravity"])),
]
O.dt = p["dt"]


def kinetic_energy():
    e = 0.0
    for cid in clumps:
        st = O.bodies[cid].state
        wb = st.ori.conjugate() * st.angVel  # in the principal frame
        e += 0.5 * st.mass * st.vel.squaredNorm()
        e += 0.5 * sum(st.inertia[i] * wb[i] ** 2 for i in range(3))
    return e


def clump_pairs():
    out = set()
    for i in O.interactions:
        if not i.isReal:
            continue
        a, b = clump_of.get(i.id1), clump_of.get(i.id2)
        if a is not None and b is not None and a != b:
            out.add((min(a, b), max(a, b)))
    return out


index = {cid: k for k, cid in enumerate(clumps)}
t, ke, n_pairs = [O.time], [kinetic_energy()], [0]
loop = 0.0
for _ in range(p["steps"] // p["every"]):
    s0 = time.perf_counter()
    O.run(p["every"], True)
    loop += time.perf_counter() - s0
    t.append(O.time)
    ke.append(kinetic_energy())
    n_pairs.append(len(clump_pairs()))

json.dump(
    {
        "time": t,
        "kinetic_energy": ke,
        "clump_pairs_in_contact": n_pairs,
        "members": [
            [list(O.bodies[m].state.pos) for m in O.bodies[cid].shape.members.keys()]
            for cid in clumps
        ],
        "centres": [list(O.bodies[cid].state.pos) for cid in clumps],
        "pairs": sorted([index[a], index[b]] for a, b in clump_pairs()),
        "wall_load_z": [O.forces.f(w)[2] for w in walls],
        "yade_mass": yade_mass,
        "yade_inertia": yade_inertia,
        "mass": [O.bodies[cid].state.mass for cid in clumps],
        "steps": O.iter,
        "loop_seconds": loop,
    },
    open("packing.json", "w"),
)
