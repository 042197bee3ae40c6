"""The interactive viewer: an optimisation result (body and candidates) in its scene.

`interact.result.read_result(path, scene=None, body=None)` reads an `interact optimise` folder
(or a result.npz with a scene); `Viewer(result).run()` opens an Open3D legacy
`VisualizerWithKeyCallback` window (fast on CPU-only OpenGL, unlike `gui.Application`).
Keys (`KEYS`, printed by `h`): n/p next/previous candidate (by rank), c contacts, x penetration
heat map, k skeleton, o object parts, s screenshot, r reset view, h help, q quit. On a motion
(`interact.motion.folder.read_motion`: frames where a result has candidates) space plays and
pauses, `,`/`.` (and n/p) step frames, `[`/`]` halve/double the speed; the title shows the frame.

What it draws lives in `overlays` (colours, heat map, skeleton, framing) and what it says in
`scores` (a candidate's measured scores, console line, title): plain numpy, testable without a window.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

from interact import measure
from interact.errors import InteractError
from interact.result import ResultFolder
from interact.viz.overlays import (BACKGROUND, BODY_RGB, BONE_RGB, CONTACT_RGB, FLOOR_PARTS_RGB, FLOOR_RGB, FOV_DEG,
                                   HEAT_SCALE, JOINT_RGB, PALETTE, PART_RGB, SCENE_RGB, SELF_CONTACT_RGB, colour_name,
                                   direction, flat_mesh, floor_patch, frame_points, heat_colours, joint_balls,
                                   skeleton, wireframe)
from interact.viz.cutaway import eye_of, occluding_faces
from interact.viz.scores import CONTACT_RADIUS, candidate_scores, format_scores, format_title, self_touching


KEYS = (
    ("n", "next candidate (in rank order; scores in the title and here)"),
    ("p", "previous candidate"),
    ("c", "contacts: body vertices within 2 cm of an object (green), requested object parts (blue),\n"
          "     the prompt's body-to-body contacts where they touch (purple)"),
    ("x", "penetration heat map: body vertices inside anything, yellow -> red by depth (red >= 3 cm);\n"
          "     the scene turns to wireframe so what is inside it shows"),
    ("k", "skeleton: joints and bones (the body turns to sparse points)"),
    ("o", "object parts in distinct colours"),
    ("s", "screenshot to <result folder>/screenshot_N.png (and the camera as screenshot_N.json)"),
    ("r", "reset the view (framed on the candidate shown)"),
    ("h", "this help"),
    ("q", "quit"),
)
MOTION_KEYS = (   # on a motion (`interact animate` folder); n/p step frames too
    (" ", "play / pause (space)"),
    (",", "previous frame"),
    (".", "next frame"),
    ("[", "slower (half speed)"),
    ("]", "faster (double speed)"),
)
def help_text() -> str:
    return ("keys:\n" + "\n".join(f"  {k}  {what}" for k, what in KEYS) + "\nmotions (n/p step frames too):\n"
            + "\n".join(f"  {k}  {what}" for k, what in MOTION_KEYS[1:]) + "\n  space  play / pause")


# ---------------------------------------------------------------------------------- the window
class Viewer:
    """An Open3D legacy window on a `ResultFolder`. `run()` blocks until `q` (or the window closes)."""

    def __init__(self, data: ResultFolder, width: int = 1024, height: int = 768, candidate: int | None = None,
                 out=sys.stdout):
        self.data = data
        self.width, self.height = int(width), int(height)
        self.current = data.best if candidate is None else candidate
        if not 0 <= self.current < data.count:
            raise InteractError(f"candidate {candidate} is out of range: this result has {data.count} "
                                f"candidates (0..{data.count - 1})", arg="candidate")
        self.out = out
        self.show_contacts = self.show_penetration = self.show_skeleton = self.show_parts = False
        self.vis = None
        self.scores: dict = {}
        self.frame_ms: float | None = None
        self._script: list[str] = []
        self._screenshot_at: float | None = None
        # a motion folder (interact.motion.folder.MotionFolder): frames stand where candidates do
        self.fps = getattr(data, "fps", None)
        self.playing, self.speed, self._clock = False, 1.0, None

    # -- set-up -----------------------------------------------------------------------------
    def open(self) -> None:
        from interact.viz.render import ensure_runtime_dir
        ensure_runtime_dir()
        import open3d as o3d

        from interact.viz.x11title import WindowTitle

        o3d.utility.set_verbosity_level(o3d.utility.VerbosityLevel.Error)
        self.vis = o3d.visualization.VisualizerWithKeyCallback()
        initial = f"interact view [{id(self):x}]"
        if not self.vis.create_window(window_name=initial, width=self.width, height=self.height):
            raise InteractError("could not open an OpenGL window: set DISPLAY to an X server (for no screen: "
                                "Xvfb :99 -screen 0 1280x1024x24 +extension GLX & export DISPLAY=:99)")
        self.title = WindowTitle(initial)
        from interact.viz.render import apply_lighting

        apply_lighting(self.vis, offscreen=False)
        opt = self.vis.get_render_option()
        opt.background_color = np.asarray(BACKGROUND)
        opt.mesh_show_back_face = True
        opt.point_size = 2.0
        opt.line_width = 2.0
        self._build_geometry()
        for g in self._scene_geoms.values():
            self.vis.add_geometry(g, reset_bounding_box=True)
        self.vis.add_geometry(self.body_mesh, reset_bounding_box=True)
        for ch, _ in KEYS + MOTION_KEYS:
            self.vis.register_key_callback(ord(ch.upper()), self._callback(ch))
        self.reset_view(quiet=True)
        self._show_candidate()

    def _build_geometry(self) -> None:
        import open3d as o3d

        data = self.data
        verts, joints = data.pose(self.current)
        best_v, _ = data.pose(data.best)
        if len(data.vertices) == len(best_v):
            gap = float(np.abs(best_v - data.vertices).max())
            if gap > 1e-4:
                self._say(f"warning: the re-posed best body differs from the saved vertices by {1000 * gap:.1f} mm; "
                          "was the result made with another body model?")
        self._hidden_walls = []
        self._view_dir = self._choose_view(verts, joints)
        lo = np.minimum(data.scene.bounds[0], best_v.min(0)) - 1.0
        hi = np.maximum(data.scene.bounds[1], best_v.max(0)) + 1.0
        self._scene_geoms, self._scene_wires, self._part_base, self._part_vf = {}, {}, {}, {}
        k = 0
        drop = self._cut_away(verts)
        for obj in data.scene.objects:
            for name, mesh in obj.parts.items():
                if obj.name in self._hidden_walls:
                    continue
                if name in drop:
                    if drop[name].all():
                        continue
                    mesh = mesh.submesh([np.nonzero(~drop[name])[0]], append=True)
                v, f = np.asarray(mesh.vertices, np.float64), np.asarray(mesh.faces)
                if obj.type == "floor":
                    v, f = floor_patch(mesh, lo, hi)
                    self._part_base[name] = (FLOOR_RGB, FLOOR_PARTS_RGB)
                else:
                    self._part_base[name] = (SCENE_RGB, PALETTE[k % len(PALETTE)])
                    k += 1
                self._scene_geoms[name] = flat_mesh(v, f)
                self._part_vf[name] = (v, f)
        self.body_mesh = o3d.geometry.TriangleMesh(o3d.utility.Vector3dVector(verts.astype(np.float64)),
                                                   o3d.utility.Vector3iVector(np.asarray(data.body.faces, np.int32)))
        self.body_points = o3d.geometry.PointCloud()
        self.bones = o3d.geometry.LineSet()
        self.balls = o3d.geometry.TriangleMesh()

    def _cut_away(self, verts: np.ndarray) -> dict[str, np.ndarray]:
        """Part name -> faces to leave out: in a walk-in room (a room mesh), every face between the
        first camera and the body, found by rays (`cutaway.occluding_faces`); the parts the
        prompt touches stay."""
        rooms = [o for o in self.data.scene.objects if getattr(o, "walk_in", False)]
        if not rooms:
            return {}
        keep = set(self.data.requested_parts)
        parts = [(name, mesh) for o in rooms for name, mesh in o.parts.items() if name not in keep]
        eye = eye_of(frame_points(verts, self._view_dir, self.width / self.height))
        points = verts[self.data.body.even_subset(300)]
        masks = occluding_faces([m for _, m in parts], eye, points)
        drop = {name: m for (name, _), m in zip(parts, masks) if m.any()}
        if drop:
            self._say(f"room: {sum(int(m.sum()) for m in drop.values())} faces between the camera and the body are "
                      "not drawn (cut for the first view; r returns to it)")
        return drop

    def _choose_view(self, verts: np.ndarray, joints: np.ndarray) -> tuple[float, float]:
        """A three-quarter view of the body's front whose line of sight no object blocks; walls in
        the way are hidden instead."""
        from interact.viz.preview import body_azimuth

        front = body_azimuth(joints)
        centre = verts.mean(0)
        scene = self.data.scene
        solid = [o for o in scene.objects if o.type not in ("wall", "floor") and not getattr(o, "walk_in", False)]
        walls = [o for o in scene.objects if o.type == "wall"]   # a walk-in room is cut away instead
        choice = None
        for da, el in ((35, 20), (-35, 20), (0, 15), (90, 15), (-90, 15), (145, 25), (-145, 25), (180, 15), (0, 70)):
            back = direction(front + da, el)
            pts = centre + back * np.linspace(0.35, 3.0, 24)[:, None]
            if not any((scene.part_sdf(o.name, pts) < 0).any() for o in solid):
                choice = (front + da, el)
                break
        choice = choice or (front + 35, 20)
        pts = centre + direction(*choice) * np.linspace(0.35, 6.0, 48)[:, None]
        self._hidden_walls = [o.name for o in walls if (scene.part_sdf(o.name, pts) < 0).any()]
        if self._hidden_walls:
            self._say(f"not drawn (between the camera and the body): {', '.join(self._hidden_walls)}")
        return choice

    def _initial_camera(self):
        import open3d as o3d

        verts, _ = self.data.pose(self.current)
        ctrl = self.vis.get_view_control()
        params = ctrl.convert_to_pinhole_camera_parameters()
        w, h = params.intrinsic.width, params.intrinsic.height   # the real framebuffer size
        fy = h / 2 / np.tan(np.radians(FOV_DEG) / 2)
        params.intrinsic = o3d.camera.PinholeCameraIntrinsic(w, h, fy, fy, w / 2 - 0.5, h / 2 - 0.5)
        params.extrinsic = frame_points(verts, self._view_dir, w / h)
        return params

    # -- actions ----------------------------------------------------------------------------
    def key(self, ch: str) -> None:
        """Do what key `ch` does (the window's callbacks and `--keys` both come here)."""
        action = {"n": lambda: self.step(+1), "p": lambda: self.step(-1), "c": self.toggle_contacts,
                  "x": self.toggle_penetration, "k": self.toggle_skeleton, "o": self.toggle_parts,
                  "s": self.screenshot, "r": self.reset_view, "h": self.help, "q": self.quit,
                  " ": self.toggle_play, ",": lambda: self.step(-1), ".": lambda: self.step(+1),
                  "[": lambda: self.set_speed(0.5 * self.speed), "]": lambda: self.set_speed(2.0 * self.speed)
                  }.get(ch.lower())
        if action is None:
            self._say(f"no key {ch!r}; press h for the keys")
            return
        action()

    def step(self, delta: int) -> None:
        order = self.data.order
        self.current = order[(order.index(self.current) + delta) % len(order)]
        self._show_candidate()

    def toggle_play(self) -> None:
        """Play or pause a motion at `speed` times its frame rate (from the frame shown)."""
        if self.fps is None:
            self._say("play: this is a single result, not a motion (interact animate writes motions)")
            return
        self.playing = not self.playing
        self._clock = (time.perf_counter(), self.current) if self.playing else None
        self.vis.register_animation_callback(self._play_tick if self.playing else None)
        self._say(f"{'playing' if self.playing else 'paused'} at x{self.speed:g}, frame {self.current}")
        self._set_title()

    def set_speed(self, speed: float) -> None:
        self.speed = float(min(max(speed, 1 / 16), 16.0))
        if self.playing:
            self._clock = (time.perf_counter(), self.current)
        self._say(f"speed x{self.speed:g}")
        self._set_title()

    def _play_tick(self, vis) -> bool:
        if self._clock is None:          # paused in this frame's key callback
            return False
        t0, f0 = self._clock
        frame = (f0 + int((time.perf_counter() - t0) * self.fps * self.speed)) % self.data.count
        if frame != self.current:
            self.current = frame
            self._show_candidate(quiet=True)
            return True
        time.sleep(0.005)
        return False

    def _set_title(self) -> None:
        if self.fps is None:
            self.title.set(format_title(self.scores, self.data.prompt))
            return
        s, n = self.scores, self.data.count
        step = self.data.step_at(self.current)
        self.title.set(f"interact view - {self.data.prompt} - frame {self.current + 1}/{n}  "
                       f"{self.current / self.fps:.2f}/{(n - 1) / self.fps:.2f} s  x{self.speed:g} "
                       f"{'playing' if self.playing else 'paused'}" + (f" | {step}" if step else "")
                       + f" | non-collision {s['non_collision']:.3f} | pen {100 * s['penetration_max']:.1f} cm")

    def toggle_contacts(self) -> None:
        self.show_contacts = not self.show_contacts
        self._recolour()
        if self.show_contacts:
            parts = ", ".join(self.data.requested_parts) or "none named"
            self._say(f"contacts on: {self.scores['contact_vertices']} body vertices within "
                      f"{100 * CONTACT_RADIUS:.0f} cm of an object; requested parts: {parts}"
                      + (f"; {int(self._self_touch.sum())} vertices touching the body itself (purple)"
                         if self.data.self_contacts else ""))
        else:
            self._say("contacts off")

    def toggle_penetration(self) -> None:
        """Heat map on the body; the scene turns to wireframe so what is inside it shows."""
        self.show_penetration = not self.show_penetration
        if not self._scene_wires:  # built on first use: large scene meshes take a moment
            self._scene_wires = {name: wireframe(*vf) for name, vf in self._part_vf.items()}
        solid, wire = self._scene_geoms.values(), self._scene_wires.values()
        for g in (solid if self.show_penetration else wire):
            self.vis.remove_geometry(g, reset_bounding_box=False)
        for g in (wire if self.show_penetration else solid):
            self.vis.add_geometry(g, reset_bounding_box=False)
        self._recolour()
        if self.show_penetration:
            n = int((self._depth > 0).sum())
            self._say(f"penetration on: {n} vertices inside the scene, max {100 * self._depth.max(initial=0):.1f} cm "
                      f"(yellow just inside, red {100 * HEAT_SCALE:.0f} cm or deeper; the scene is drawn as wireframe)")
        else:
            self._say("penetration off")

    def toggle_skeleton(self) -> None:
        self.show_skeleton = not self.show_skeleton
        if self.show_skeleton:
            self.vis.remove_geometry(self.body_mesh, reset_bounding_box=False)
            self._update_skeleton()
            for g in (self.body_points, self.bones, self.balls):
                self.vis.add_geometry(g, reset_bounding_box=False)
        else:
            for g in (self.body_points, self.bones, self.balls):
                self.vis.remove_geometry(g, reset_bounding_box=False)
            self.vis.add_geometry(self.body_mesh, reset_bounding_box=False)
        self._say(f"skeleton {'on' if self.show_skeleton else 'off'}")

    def toggle_parts(self) -> None:
        self.show_parts = not self.show_parts
        self._recolour()
        if self.show_parts:
            legend = ", ".join(f"{n} {colour_name(self._part_base[n][1])}" for n in self._scene_geoms)
            self._say(f"object parts on: {legend}")
        else:
            self._say("object parts off")

    def screenshot(self) -> Path | None:
        folder = self.data.folder
        taken = [int(p.stem.split("_")[-1]) for p in folder.glob("screenshot_*.png") if p.stem.split("_")[-1].isdigit()]
        path = folder / f"screenshot_{max(taken, default=0) + 1}.png"
        try:
            self.vis.capture_screen_image(str(path), do_render=True)
        except Exception as exc:
            self._say(f"could not save a screenshot to {path}: {exc}")
            return None
        if not path.exists():
            self._say(f"could not save a screenshot to {path}: check the folder is writable")
            return None
        import open3d as o3d

        camera = self.vis.get_view_control().convert_to_pinhole_camera_parameters()
        o3d.io.write_pinhole_camera_parameters(str(path.with_suffix(".json")), camera)
        self._say(f"screenshot {path}")
        return path

    def reset_view(self, quiet: bool = False) -> None:
        """Back to the starting direction, framed on the current candidate."""
        self._camera = self._initial_camera()
        ctrl = self.vis.get_view_control()
        if not ctrl.convert_from_pinhole_camera_parameters(self._camera, allow_arbitrary=True):
            self._say("warning: could not set the camera; use the mouse to find the body")
        ctrl.set_constant_z_near(0.01)
        ctrl.set_constant_z_far(1000.0)
        if not quiet:
            self._say("view reset")

    def help(self) -> None:
        self._say(help_text())

    def quit(self) -> None:
        self._say("bye")
        self.vis.close()

    # -- drawing ----------------------------------------------------------------------------
    def _show_candidate(self, quiet: bool = False) -> None:
        import open3d as o3d

        verts, _ = self.data.pose(self.current)
        self.body_mesh.vertices = o3d.utility.Vector3dVector(verts.astype(np.float64))
        self.body_mesh.compute_vertex_normals()
        sdf = self.data.scene.sdf(verts)
        self.scores = candidate_scores(self.data, self.current, verts, sdf)
        self._contact = sdf <= CONTACT_RADIUS
        self._self_touch = self_touching(self.data, verts)
        self._depth = measure.penetration_depth(sdf)
        self._recolour()
        if self.show_skeleton:
            self._update_skeleton()
        if not quiet:
            self._say(format_scores(self.scores).replace("candidate", "frame", 1) if self.fps else format_scores(self.scores))
        self._set_title()

    def _body_colours(self) -> np.ndarray:
        n = len(self._contact)
        if self.show_penetration:
            colours = heat_colours(self._depth)
            if self.show_contacts:
                colours[self._contact & (self._depth <= 0)] = CONTACT_RGB
            return colours
        colours = np.tile(np.asarray(BODY_RGB, np.float64), (n, 1))
        if self.show_contacts:
            colours[self._contact] = CONTACT_RGB
            colours[self._self_touch] = SELF_CONTACT_RGB
        return colours

    def _recolour(self) -> None:
        import open3d as o3d

        colours = self._body_colours()
        self.body_mesh.vertex_colors = o3d.utility.Vector3dVector(colours)
        self.vis.update_geometry(self.body_mesh)
        if self.show_skeleton:
            self._update_skeleton()
        for name, g in self._scene_geoms.items():
            plain, distinct = self._part_base[name]
            rgb = distinct if self.show_parts else plain
            if self.show_contacts and name in self.data.requested_parts:
                rgb = PART_RGB
            g.paint_uniform_color(rgb)
            if self.show_penetration:
                wire = self._scene_wires[name]
                wire.paint_uniform_color(tuple(0.6 * c for c in rgb))
                self.vis.update_geometry(wire)
            else:
                self.vis.update_geometry(g)

    def _update_skeleton(self) -> None:
        import open3d as o3d

        verts, joints = self.data.pose(self.current)
        pts, bones = skeleton(joints.astype(np.float64), self.data.body.parents)
        self.bones.points = o3d.utility.Vector3dVector(pts)
        self.bones.lines = o3d.utility.Vector2iVector(bones.astype(np.int32))
        self.bones.paint_uniform_color(BONE_RGB)
        bv, bf = joint_balls(joints.astype(np.float64))
        self.balls.vertices = o3d.utility.Vector3dVector(bv)
        self.balls.triangles = o3d.utility.Vector3iVector(bf.astype(np.int32))
        self.balls.compute_vertex_normals()
        self.balls.paint_uniform_color(JOINT_RGB)
        step = slice(None, None, 3)
        self.body_points.points = o3d.utility.Vector3dVector(verts[step].astype(np.float64))
        self.body_points.colors = o3d.utility.Vector3dVector(self._body_colours()[step])
        for g in (self.bones, self.balls, self.body_points):
            self.vis.update_geometry(g)

    # -- the loop ---------------------------------------------------------------------------
    def run(self, keys: str = "", screenshot_after: float | None = None) -> int:
        """Open the window and block until it closes. `keys`: key presses applied one per frame
        once the window is up (e.g. "cs" for contacts then a screenshot); `screenshot_after`:
        seconds after which a screenshot is saved and the window closes."""
        check_display(keys, screenshot_after)
        if self.vis is None:
            self.open()
        self._script = script_keys(keys)
        self._screenshot_at = screenshot_after
        t0 = time.perf_counter()
        self.vis.poll_events()
        self.vis.update_renderer()
        self.frame_ms = 1000 * (time.perf_counter() - t0)
        self._started = False
        self.vis.register_animation_callback(self._tick)
        self.vis.run()
        self.vis.destroy_window()
        self.title.close()
        return 0

    def _tick(self, vis) -> bool:
        """Animation callback: on the first frame of `run` set the title and say the window is up;
        then one scripted key per frame, then the timed screenshot; then unregister itself so the
        loop goes back to waiting for events (no busy loop)."""
        if not self._started:
            self._started = True
            self._set_title()  # Open3D resets it as run() starts
            self._say(f"window open ({self.width}x{self.height}, first frame {self.frame_ms:.0f} ms); "
                      "press h for the keys")
            if self._screenshot_at is not None:
                self._screenshot_at += time.perf_counter()
            return False
        if self._script:
            self.key(self._script.pop(0))
            return False
        if self._screenshot_at is not None:
            if time.perf_counter() < self._screenshot_at:
                time.sleep(0.02)
                return False
            self.screenshot()
            self._screenshot_at = None
            self.quit()
            return False
        vis.register_animation_callback(self._play_tick if self.playing else None)
        return False

    def _callback(self, ch: str):
        def callback(vis) -> bool:
            try:
                self.key(ch)
            except Exception as exc:  # a broken action must not take the window down
                self._say(f"error in key {ch!r}: {type(exc).__name__}: {exc}")
            return False
        return callback

    def _say(self, text: str) -> None:
        print(text, file=self.out, flush=True)


def script_keys(keys: str) -> list[str]:
    """`--keys` text -> the keys to press (spaces and commas separate nothing)."""
    script = [k.lower() for k in keys if not k.isspace() and k != ","]
    unknown = sorted(set(script) - {k for k, _ in KEYS + MOTION_KEYS})
    if unknown:
        raise InteractError(f"keys: unknown key(s) {', '.join(map(repr, unknown))}: use "
                            f"{''.join(k for k, _ in KEYS)}", arg="keys")
    return script


def check_display(keys: str = "", screenshot_after: float | None = None) -> None:
    """Without a display Open3D renders offscreen (EGL): fine for a scripted run that ends by itself
    (`screenshot_after`, or `q` in `keys`), a window nobody can see or close otherwise."""
    import os

    if os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"):
        return
    if screenshot_after is None and "q" not in keys.lower():
        raise InteractError("no display to open a window on: set DISPLAY (none? run `Xvfb :99 -screen 0 "
                            "1280x1024x24 +extension GLX &` and DISPLAY=:99), or give screenshot_after (seconds) "
                            "for a picture without a window", arg="screenshot_after")
