"""Physics benchmark: a 2 s stability check of one body in built-in scenes, by stage, against two
references measured in the same run: real time (2 s), and the bare MuJoCo stepping of a classic
capsule humanoid (21 hinges, on a plane; no Python in the loop) over the same simulated time.

    .venv/bin/python benchmarks/physics.py [--repeat 3] [--cache-dir DIR]

A fresh cache (default) shows the one-off costs: the body's mass integration and the convex
decomposition of non-convex solids (the bike's wheels); the warm figures are the best of
--repeat runs after that.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

# A classic capsule humanoid (after MuJoCo's humanoid.xml): 13 bodies, 21 hinges, a free root.
REFERENCE = """
<mujoco model="reference humanoid">
  <option timestep="0.002" integrator="implicitfast"/>
  <default><joint damping="1" armature="0.01" limited="true" range="-1.5 1.5"/><geom type="capsule" size="0.046"/>
    <motor ctrlrange="-1 1" gear="100"/></default>
  <worldbody>
    <geom name="floor" type="plane" size="0 0 1"/>
    <body name="torso" pos="0 0 1.4"><freejoint/>
      <geom fromto="0 -.07 0 0 .07 0" size="0.07"/><geom fromto="-.01 -.06 .12 -.01 .06 .12" size="0.06"/>
      <geom type="sphere" pos="0 0 .19" size="0.09"/>
      <body name="lwaist" pos="-.01 0 -0.26">
        <geom fromto="0 -.06 0 0 .06 0" size="0.06"/>
        <joint name="abdomen_z" axis="0 0 1"/><joint name="abdomen_y" axis="0 1 0"/>
        <body name="pelvis" pos="0 0 -0.165">
          <joint name="abdomen_x" axis="1 0 0"/><geom fromto="-.02 -.07 0 -.02 .07 0" size="0.09"/>
          <body name="right_thigh" pos="0 -0.1 -0.04">
            <joint name="right_hip_x" axis="1 0 0"/><joint name="right_hip_z" axis="0 0 1"/>
            <joint name="right_hip_y" axis="0 1 0"/><geom fromto="0 0 0 0 0.01 -.34" size="0.06"/>
            <body name="right_shin" pos="0 0.01 -0.403"><joint name="right_knee" axis="0 -1 0" range="-2.7 0"/>
              <geom fromto="0 0 0 0 0 -.3" size="0.049"/>
              <body name="right_foot" pos="0 0 -0.45"><geom type="sphere" size="0.075" pos="0 0 0.1"/></body>
            </body>
          </body>
          <body name="left_thigh" pos="0 0.1 -0.04">
            <joint name="left_hip_x" axis="-1 0 0"/><joint name="left_hip_z" axis="0 0 -1"/>
            <joint name="left_hip_y" axis="0 1 0"/><geom fromto="0 0 0 0 -0.01 -.34" size="0.06"/>
            <body name="left_shin" pos="0 -0.01 -0.403"><joint name="left_knee" axis="0 -1 0" range="-2.7 0"/>
              <geom fromto="0 0 0 0 0 -.3" size="0.049"/>
              <body name="left_foot" pos="0 0 -0.45"><geom type="sphere" size="0.075" pos="0 0 0.1"/></body>
            </body>
          </body>
        </body>
      </body>
      <body name="right_upper_arm" pos="0 -0.17 0.06">
        <joint name="right_shoulder1" axis="2 1 1"/><joint name="right_shoulder2" axis="0 -1 1"/>
        <geom fromto="0 0 0 .16 -.16 -.16" size="0.04"/>
        <body name="right_lower_arm" pos=".18 -.18 -.18"><joint name="right_elbow" axis="0 -1 1"/>
          <geom fromto="0.01 0.01 0.01 .17 .17 .17" size="0.031"/></body>
      </body>
      <body name="left_upper_arm" pos="0 0.17 0.06">
        <joint name="left_shoulder1" axis="2 -1 1"/><joint name="left_shoulder2" axis="0 1 1"/>
        <geom fromto="0 0 0 .16 .16 -.16" size="0.04"/>
        <body name="left_lower_arm" pos=".18 .18 -.18"><joint name="left_elbow" axis="0 -1 -1"/>
          <geom fromto="0.01 -0.01 0.01 .17 -.17 .17" size="0.031"/></body>
      </body>
    </body>
  </worldbody>
</mujoco>
"""


def reference_seconds(duration: float, repeat: int) -> tuple[float, int]:
    """Best wall time of `duration` simulated seconds of the reference humanoid (C stepping only)."""
    import mujoco

    m = mujoco.MjModel.from_xml_string(REFERENCE)
    steps = int(round(duration / m.opt.timestep))
    best = float("inf")
    for _ in range(repeat):
        d = mujoco.MjData(m)
        t = time.perf_counter()
        mujoco.mj_step(m, d, nstep=steps)
        best = min(best, time.perf_counter() - t)
    return best, m.nv


def cases(body):
    """(name, scene, params, relations): bodies placed directly, as the tests do."""
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
    from scipy.spatial.transform import Rotation

    from tests.physics.conftest import lying, place, seated, standing

    by_bike = place(body, "standing", "soles", 0.001, (0.75, 0.0), Rotation.from_euler("z", 90, degrees=True),
                    lowest_of_body=True)   # beside the wheels, which are not convex
    seat = dict(body_part="buttocks", object_part="bench.seat", kind="on")
    soles = dict(body_part="soles", object_part="floor.surface", kind="on")
    return [("seated on the bench", "bench", seated(body), [seat, soles]),
            ("lying on the bed", "bedroom", lying(body), [dict(body_part="back", object_part="bed.mattress")]),
            ("standing", "empty_room", standing(body), [soles]),
            ("standing by the bike", "bike", by_bike, [soles])]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--cache-dir", default=None, help="use this cache (default: a fresh temporary one)")
    args = ap.parse_args(argv)
    tmp = None
    if args.cache_dir:
        os.environ["INTERACT_CACHE_DIR"] = args.cache_dir
    else:
        tmp = tempfile.TemporaryDirectory(prefix="interact_physics_bench_")
        os.environ["INTERACT_CACHE_DIR"] = tmp.name

    import mujoco
    import torch

    from interact.body import BodyModel
    from interact.physics.simulate import Settings, simulate
    from interact.scene import Scene

    body = BodyModel.default()
    settings = Settings()
    ref, ref_nv = reference_seconds(settings.duration, args.repeat)
    print(f"mujoco {mujoco.__version__}, torch threads {torch.get_num_threads()}, cache {os.environ['INTERACT_CACHE_DIR']}")
    print(f"references: real time {settings.duration:.1f} s; reference humanoid ({ref_nv} dofs, bare C stepping) "
          f"{ref:.3f} s for the same {settings.duration:.1f} s")
    print(f"{'case':<22}{'first s':>9}{'warm s':>8}{'body':>7}{'scene':>7}{'compile':>8}{'step':>7}{'measure':>8}"
          f"{'x real':>8}{'step/ref':>9}")
    for name, scene_name, params, rels in cases(body):
        scene = Scene.load(scene_name)
        scene.sdf(params["transl"])          # the SDF grids (used for penetration) built outside the timing
        t = time.perf_counter()
        simulate(body, params, scene, rels, settings)
        first = time.perf_counter() - t     # one-off: mass integration (first case), decompositions
        best, tim = float("inf"), None
        for _ in range(args.repeat):
            t = time.perf_counter()
            sim = simulate(body, params, scene, rels, settings)
            wall = time.perf_counter() - t
            if wall < best:
                best, tim = wall, sim.report["timings"]
        print(f"{name:<22}{first:>9.2f}{best:>8.2f}{tim['body']:>7.2f}{tim['scene']:>7.2f}{tim['compile']:>8.3f}"
              f"{tim['simulate']:>7.2f}{tim['measure']:>8.2f}{best / settings.duration:>8.2f}"
              f"{tim['simulate'] / ref:>9.1f}")
    print("first: the first check in a fresh cache (mass integration, convex decomposition); warm: best of "
          f"{args.repeat}; x real: warm / {settings.duration:.0f} s; step/ref: our stepping (with per-step force "
          "and torque bookkeeping in Python) / the reference humanoid's")
    if tmp is not None:
        tmp.cleanup()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
