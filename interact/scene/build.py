"""Scene specs into placed objects: built-in types, user meshes (with their parts, placement and
discovered affordances), declared affordances and the floor."""

from __future__ import annotations

import re
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
import trimesh

from interact.errors import InteractError
from interact.scene.affordance import CONTACT_KINDS, POSTURES, Affordance, Contact
from interact.scene.meshes import (UP_AXES, check_mesh_path, clean, gltf_nodes, join, load_mesh, node_mesh, to_solids,
                                   up_rotation, walk_in)
from interact.scene.sdf import DEFAULT_VOXEL, Solid
from interact.scene.spec import LDict, line_of, where

NAME_RE = re.compile(r"^[A-Za-z_][A-Za-z0-9_\-]*$")
OBJECT_KEYS = {"name", "type", "mesh", "position", "yaw", "params", "scale", "up", "front", "parts",
               "affordances", "sdf_voxel", "on_floor", "inside", "discover", "floor"}


def rot_z(yaw_deg: float) -> np.ndarray:
    a = np.radians(yaw_deg)
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


@dataclass
class SceneObject:
    """One placed object. Geometry in `parts` is in the world frame; `solids` in the object frame."""

    name: str
    type: str                                   # a library type, or "mesh" for a user mesh
    position: np.ndarray                        # (3,) world metres: the object frame's origin
    yaw: float                                  # degrees about +Z
    params: dict
    front: np.ndarray                           # (3,) unit world vector in the XY plane
    facing: np.ndarray                          # (3,) a user's chest direction in the main affordance
    parts: dict[str, trimesh.Trimesh]           # full part name "obj.part" -> world-frame mesh
    normals: dict[str, np.ndarray | None]       # full part name -> preferred contact normal (world)
    affordances: list[Affordance]               # qualified (contacts name full parts)
    source: str | None = None                   # mesh file for user meshes
    analytic: str | None = None                 # "plane" (floor), "box" (wall) or None (grid)
    solids: dict[str, list[Solid]] = field(default_factory=dict, repr=False)
    sdf_voxel: float = DEFAULT_VOXEL
    body: list[Solid] = field(default_factory=list, repr=False)   # the object's SDF solids (default: its parts')
    inside: str = "closed"                      # how the SDF's inside is decided (interact.scene.sdf.INSIDE_METHODS)
    classes: dict[str, str] = field(default_factory=dict)   # discovered part -> surface class (seat, counter, ...)
    fronts: dict[str, tuple] = field(default_factory=dict)  # part -> (front, facing), world, where a part has its own
    notes: list[str] = field(default_factory=list)          # what loading decided (units, up axis, floor, parts)
    floor: float | None = None                  # world z of a standing floor found in the mesh (rooms)
    ground: float | None = None                 # world z a mesh stands on (its floor, else its grounded pieces)
    walk_in: bool = False                       # a room or shelter: people go inside it

    def sdf_solids(self, keys=None) -> list[Solid]:
        """The solids of the object's SDF (`keys` None), or of some of its parts."""
        if keys is None and self.body:
            return list(self.body)
        return [s for k in (keys or list(self.solids)) for s in self.solids[k]]

    def seen_from(self, part: str) -> "SceneObject":
        """This object with the front and facing of `part` where the part has its own (a room's counter)."""
        if part not in self.fronts:
            return self
        front, facing = self.fronts[part]
        return replace(self, front=front, facing=facing)

    @property
    def rotation(self) -> np.ndarray:
        """Object-to-world rotation (3,3)."""
        return rot_z(self.yaw)

    @property
    def transform(self) -> np.ndarray:
        """Object-to-world transform (4,4)."""
        T = np.eye(4)
        T[:3, :3], T[:3, 3] = self.rotation, self.position
        return T

    def part_names(self) -> list[str]:
        return list(self.parts)

    def mesh(self) -> trimesh.Trimesh:
        """The object's parts as one mesh (geometry only)."""
        return join(self.parts.values())

    def all_solids(self) -> list[Solid]:
        return [s for ss in self.solids.values() for s in ss]

    def local(self, points: np.ndarray) -> np.ndarray:
        """World points (N,3) in this object's frame."""
        return (np.asarray(points, float) - self.position) @ self.rotation



# ---------------------------------------------------------------------- spec -> objects
def _vec(value, n, path, obj, key, default):
    if value is None:
        return np.asarray(default, float)
    try:
        v = np.asarray(value, float).reshape(-1)
    except (TypeError, ValueError):
        v = np.zeros(0)
    if key == "position" and v.size == 2:
        v = np.append(v, 0.0)
    if v.size != n or not np.all(np.isfinite(v)):
        raise InteractError(f"{where(path, obj, key)}: `{key}` must be {n} numbers, got {value!r}")
    return v


def build_object(raw, path, base, TYPES, taken, pending=None) -> SceneObject:
    if not isinstance(raw, dict):
        raise InteractError(f"{where(path, raw)}: each object is a mapping with `type:` or `mesh:`")
    pending = [] if pending is None else pending
    unknown = set(raw) - OBJECT_KEYS
    if unknown:
        k = sorted(unknown)[0]
        raise InteractError(f"{where(path, raw, k)}: unknown object key {k!r} "
                            f"(known: {', '.join(sorted(OBJECT_KEYS))})")
    has_type, has_mesh = "type" in raw, "mesh" in raw or "parts" in raw
    if has_type == has_mesh:
        what = "`parts:` are for mesh objects; " if has_type and "parts" in raw and "mesh" not in raw else ""
        raise InteractError(f"{where(path, raw)}: {what}an object needs exactly one of `type:` (built-in) "
                            "or `mesh:`/`parts:` (files)")
    position = _vec(raw.get("position"), 3, path, raw, "position", (0, 0, 0))
    try:
        yaw = float(raw.get("yaw", 0.0))
    except (TypeError, ValueError):
        raise InteractError(f"{where(path, raw, 'yaw')}: `yaw` is a number of degrees, "
                            f"got {raw.get('yaw')!r}") from None
    R = rot_z(yaw)
    voxel = float(raw.get("sdf_voxel", DEFAULT_VOXEL))

    if has_type:
        tname = str(raw["type"])
        if tname not in TYPES:
            raise InteractError(f"{where(path, raw, 'type')}: unknown object type {tname!r} "
                                f"(known: {', '.join(sorted(TYPES))}; or use `mesh:` for a file)")
        otype = TYPES[tname]
        name = _object_name(raw, tname, path, taken)
        params = raw.get("params") or {}
        if not isinstance(params, dict):
            raise InteractError(f"{where(path, raw, 'params')}: `params` must be a mapping")
        try:
            parts, params = otype.make(params)
        except KeyError as exc:
            raise InteractError(f"{where(path, raw, 'params')}: {tname} has no parameter {exc.args[0]!r} "
                                f"(parameters: {', '.join(otype.defaults)})") from None
        except (TypeError, ValueError) as exc:
            raise InteractError(f"{where(path, raw, 'params')}: bad {tname} parameters ({exc})") from None
        solids = {f"{name}.{k}": list(Solid(s, True) for s in p.solids) for k, p in parts.items()}
        local_normals = {f"{name}.{k}": p.normal for k, p in parts.items()}
        affs = [a.qualified(name) for a in otype.affordances_for(parts)]
        front_local, facing_local = np.array([0.0, 1.0, 0.0]), np.asarray(otype.facing, float)
        analytic, source = otype.analytic, None
        extra = dict(inside=analytic or "closed")
    else:
        tname = "mesh"
        name = _object_name(raw, Path(str(raw.get("mesh", "mesh"))).stem, path, taken)
        params = {}
        m = _mesh_parts(raw, name, path, base)
        solids, local_normals, affs = m["solids"], m["normals"], m["affordances"]
        if raw.get("front") is not None or m["facing"] is None:
            f = _vec(raw.get("front"), 2, path, raw, "front", (0, 1))
            if np.linalg.norm(f) < 1e-9:
                raise InteractError(f"{where(path, raw, 'front')}: `front` must be a non-zero [x, y] vector")
            front_local = np.array([f[0], f[1], 0.0]) / np.linalg.norm(f)
            facing_local = front_local.copy() if not m["walk_in"] else np.zeros(3)
        else:
            front_local = facing_local = m["facing"]
        analytic, source = None, str(raw.get("mesh")) if raw.get("mesh") else None
        extra = dict(body=m["body"], inside=m["inside"], classes=m["classes"], notes=m["notes"], walk_in=m["walk_in"],
                     fronts={k: (np.round(R @ a, 12) + 0.0, np.round(R @ b, 12) + 0.0)
                             for k, (a, b) in m["fronts"].items()},
                     floor=None if m["floor"] is None else float(m["floor"] + position[2]),
                     ground=None if m["ground"] is None else float(m["ground"] + position[2]))
    affs += _user_affordances(raw, name, path, solids, pending)

    parts_world, display = {}, (m.get("display") or {}) if tname == "mesh" else {}
    for k, ss in solids.items():
        pm = (display[k].copy() if k in display else
              trimesh.util.concatenate([s.mesh for s in ss]) if len(ss) > 1 else ss[0].mesh.copy())
        pm.apply_transform(_T(R, position))
        parts_world[k] = pm
    normals = {k: (None if n is None else R @ (np.asarray(n, float) / np.linalg.norm(n)))
               for k, n in local_normals.items()}
    return SceneObject(name=name, type=tname, position=position, yaw=yaw, params=params,
                       front=np.round(R @ front_local, 12) + 0.0, facing=np.round(R @ facing_local, 12) + 0.0,
                       parts=parts_world, normals=normals,
                       affordances=affs, source=source, analytic=analytic, solids=solids, sdf_voxel=voxel, **extra)


def floor_z(o: SceneObject) -> float:
    return float(o.params["height"]) + float(o.position[2])


def _T(R, t) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, t
    return T


def _object_name(raw, default, path, taken) -> str:
    name = str(raw.get("name") or default)
    if "name" not in raw:
        base, i = name, 2
        while name in taken:
            name, i = f"{base}_{i}", i + 1
    if not NAME_RE.match(name):
        raise InteractError(f"{where(path, raw, 'name')}: object name {name!r} must be letters, digits, _ or - "
                            "(no dots: part names are object.part)")
    if name in taken:
        raise InteractError(f"{where(path, raw, 'name')}: two objects are named {name!r}; names must be unique")
    return name


def _mesh_parts(raw, name, path, base) -> dict:
    """A user mesh object in its own frame: `mesh:` (part `mesh`) and/or `parts:`, placed (up axis,
    units, on the floor) and, when it declares no parts, with parts and affordances discovered."""
    ctx = where(path, raw, "mesh")
    main = None
    if raw.get("mesh"):
        main = check_mesh_path((base / str(raw["mesh"])).resolve() if not Path(str(raw["mesh"])).is_absolute()
                               else Path(str(raw["mesh"])), ctx)
    meshes, normals, nodes, used = {}, {}, None, set()
    parts = raw.get("parts") or {}
    if not isinstance(parts, dict):
        raise InteractError(f"{where(path, raw, 'parts')}: `parts` maps part names to a mesh file or {{node: NAME}}")
    for pname, pspec in parts.items():
        pctx = where(path, parts, pname)
        if not NAME_RE.match(str(pname)):
            raise InteractError(f"{pctx}: part name {pname!r} must be letters, digits, _ or -")
        if isinstance(pspec, str):
            pspec = {"file": pspec}
        if not isinstance(pspec, dict) or not ({"file", "node"} & set(pspec)):
            raise InteractError(f"{pctx}: a part is a mesh file path or a mapping with `file:` or `node:`")
        if "node" in pspec:
            if main is None or main.suffix.lower() not in (".glb", ".gltf"):
                raise InteractError(f"{pctx}: `node:` parts need `mesh:` to be a .glb/.gltf file")
            nodes = nodes if nodes is not None else gltf_nodes(main, ctx)
            pm, u = node_mesh(nodes, str(pspec["node"]), pctx)
            used |= u
        else:
            f = Path(str(pspec["file"]))
            pm = load_mesh(check_mesh_path(f if f.is_absolute() else (base / f).resolve(), pctx), pctx)
        meshes[str(pname)] = pm
        normals[f"{name}.{pname}"] = (None if pspec.get("normal") is None
                                      else _vec(pspec.get("normal"), 3, path, pspec, "normal", (0, 0, 1)))
    if main is not None:
        if nodes is not None:   # the file's geometry not claimed by a node part is part `mesh`
            rest = [v for k, v in nodes.items() if k != "__parents__" and k not in used]
            if rest:
                meshes["mesh"] = trimesh.util.concatenate(rest)
        else:
            meshes["mesh"] = load_mesh(main, ctx)
        normals.setdefault(f"{name}.mesh", None)
    if not meshes:
        raise InteractError(f"{ctx}: mesh object {name!r} has no geometry (give `mesh:` or `parts:`)")
    whole = trimesh.util.concatenate(list(meshes.values())) if len(meshes) > 1 else next(iter(meshes.values()))
    T, notes = placement(raw, whole, main, name, path)
    for k in meshes:
        meshes[k] = meshes[k].copy()
        meshes[k].apply_transform(T)
    label = f"{where(path, raw)}: {name}"
    inside = str(raw.get("inside", "auto"))
    out = dict(normals=normals, affordances=[], facing=None, fronts={}, classes={}, floor=None, ground=None,
               notes=notes, walk_in=False)
    given = raw.get("floor")
    if given is not None and (isinstance(given, bool) or not isinstance(given, (int, float))):
        raise InteractError(f"{where(path, raw, 'floor')}: `floor` of a mesh object is the z (metres) of its floor, "
                            f"got {given!r}")
    discover_ok = raw.get("discover", not parts and not raw.get("affordances"))
    if discover_ok and list(meshes) == ["mesh"]:
        from interact.scene.discover import cached_discover

        whole = clean(meshes["mesh"])
        out["walk_in"] = walk_in(whole)
        body, out["inside"] = to_solids(whole, label, inside)
        found = cached_discover(whole, out["walk_in"], None if given is None else float(given))
        solids, rest = {}, np.ones(len(whole.faces), bool)
        for k, faces in found.parts.items():
            rest[faces] = False
            solids[f"{name}.{k}"] = [Solid(whole.submesh([faces], append=True), method="unsigned")]
            normals[f"{name}.{k}"] = found.normals.get(k)
        display = {k: ss[0].mesh for k, ss in solids.items()}
        if rest.any():   # the rest of the mesh is part `mesh`; its SDF is the whole object's
            solids[f"{name}.mesh"] = body
            display[f"{name}.mesh"] = whole.submesh([np.flatnonzero(rest)], append=True) if found.parts else whole
        else:
            normals.pop(f"{name}.mesh", None)
        out.update(solids=solids, body=body, display=display, facing=found.facing, floor=found.floor,
                   ground=found.ground,
                   affordances=[a.qualified(name) for a in found.affordances],
                   fronts={f"{name}.{k}": v for k, v in found.fronts.items()},
                   classes={f"{name}.{k}": v for k, v in found.classes.items()})
        notes.append(f"{name}: {found.summary()}; inside by {out['inside']}")
    else:
        solids, methods = {}, set()
        for pname, pm in meshes.items():
            solids[f"{name}.{pname}"], method = to_solids(pm, f"{label}.{pname}", inside)
            methods.add(method)
        out.update(solids=solids, body=[], inside="+".join(sorted(methods)))
        if given is not None:
            out["floor"] = out["ground"] = float(given)
    on_floor = raw.get("on_floor", False)
    if not isinstance(on_floor, bool):
        raise InteractError(f"{where(path, raw, 'on_floor')}: `on_floor` is true or false, got {on_floor!r}")
    if on_floor:   # the standing floor (or the lowest point) to z = 0
        every = {id(x.mesh): x.mesh for ss in out["solids"].values() for x in ss}
        every |= {id(x.mesh): x.mesh for x in out["body"]} | {id(v): v for v in out.get("display", {}).values()}
        z = out["ground"] if out["ground"] is not None else min(v.bounds[0, 2] for v in every.values())
        for v in every.values():
            v.apply_translation([0.0, 0.0, -z])
        out["floor"] = None if out["floor"] is None else 0.0
        out["ground"] = None if out["ground"] is None else 0.0
        notes.append(f"{name}: moved {-z:+.3f} m in z to stand on the floor")
    return out


def placement(raw, mesh: trimesh.Trimesh, main: Path | None, name: str, path) -> tuple[np.ndarray, list[str]]:
    """The 4x4 transform that puts a user mesh in metres, +Z up, and one line for each guess made."""
    from interact.scene.placement import guess_scale, guess_up

    notes = []
    up = raw.get("up")
    if up is None or str(up) == "auto":
        up, why = guess_up(mesh, main, name, up_rotation)
        if up != "z":
            notes.append(f"{name}: read as {up.upper()}-up ({why}); turned to +Z up (give `up: z` if it "
                         "now lies on its side)")
        elif main is not None and main.suffix.lower() in (".glb", ".gltf", ".obj"):
            notes.append(f"{name}: read as Z-up ({why}); give `up: y` if it now lies on its side")
    if str(up).lower() not in UP_AXES:
        raise InteractError(f"{where(path, raw, 'up')}: up axis {up!r} is not one of {', '.join(UP_AXES)} or auto "
                            "(`up:`)", arg="up")
    R = up_rotation(str(up))
    m = mesh.copy()
    m.apply_transform(R)
    scale = raw.get("scale")
    if scale is None or str(scale) == "auto":
        scale, why = guess_scale(m, name)
        if why != "metres":
            notes.append(f"{name}: {why}" + (" (give `scale: 1` to keep its units)" if scale != 1 else ""))
    try:
        scale = float(scale)
    except (TypeError, ValueError):
        raise InteractError(f"{where(path, raw, 'scale')}: `scale` is a number or auto, got {scale!r}") from None
    if not np.isfinite(scale) or scale <= 0:
        raise InteractError(f"{where(path, raw, 'scale')}: `scale` must be a positive number, got {scale!r}")
    return np.diag([scale, scale, scale, 1.0]) @ R, notes


def _user_affordances(raw, name, path, own_parts, pending) -> list[Affordance]:
    """Affordances declared in the spec; bare part names must be this object's, qualified ones
    (`other.part`) are checked once all objects exist (appended to `pending`)."""
    specs = raw.get("affordances") or []
    if not isinstance(specs, list):
        raise InteractError(f"{where(path, raw, 'affordances')}: `affordances` must be a list")
    if specs:
        from interact.body.parts_vocab import PART_NAMES
    out = []
    for a in specs:
        if not isinstance(a, dict) or "action" not in a or "contacts" not in a:
            raise InteractError(f"{where(path, a if isinstance(a, dict) else raw)}: an affordance needs "
                                "`action:` and `contacts:`")
        action = str(a["action"])
        posture = a.get("posture")
        if posture is not None and posture not in POSTURES:
            raise InteractError(f"{where(path, a, 'posture')}: posture {posture!r} is not one of {', '.join(POSTURES)}")
        contacts = []
        for c in a["contacts"] or []:
            if not isinstance(c, dict) or "body" not in c or "part" not in c:
                raise InteractError(f"{where(path, c if isinstance(c, dict) else a)}: a contact is "
                                    "{body: BODY_PART, part: OBJECT_PART, kind: on}")
            kind, body, part = str(c.get("kind", "on")), str(c["body"]), str(c["part"])
            if kind not in CONTACT_KINDS:
                raise InteractError(f"{where(path, c, 'kind')}: contact kind {kind!r} is not one of "
                                    f"{', '.join(CONTACT_KINDS)}")
            if body not in PART_NAMES:
                raise InteractError(f"{where(path, c, 'body')}: unknown body part {body!r} in affordance "
                                    f"{action!r} of {name} (body parts: {', '.join(PART_NAMES)})")
            if "." in part:
                pending.append((part, f"{where(path, c, 'part')}: unknown part {part!r} in affordance {action!r} "
                                      f"of {name}"))
            elif f"{name}.{part}" not in own_parts:
                own = ", ".join(p.split(".", 1)[1] for p in own_parts)
                raise InteractError(f"{where(path, c, 'part')}: unknown part {part!r} in affordance {action!r} "
                                    f"of {name} (its parts: {own}; another object's part as object.part)")
            contacts.append(Contact(body, part, kind))
        if not contacts:
            raise InteractError(f"{where(path, a, 'contacts')}: affordance {action!r} has no contacts")
        phrases = tuple(str(p) for p in (a.get("phrases") or []))
        out.append(Affordance(name, action, tuple(contacts), posture, phrases).qualified(name))
    return out


def floor_object(floor, objects, path, spec, at_bottom: bool) -> SceneObject:
    from interact.scene.library import TYPES

    if isinstance(floor, (int, float)) and not isinstance(floor, bool):
        floor = {"height": float(floor)}
    cfg = floor if isinstance(floor, dict) else {}
    if floor is not True and not isinstance(floor, dict):
        raise InteractError(f"{where(path, spec, 'floor')}: `floor` is true, false, a height Z or "
                            "{height: H, size: [X, Y]}")
    unknown = set(cfg) - {"height", "size"}
    if unknown:
        raise InteractError(f"{where(path, spec, 'floor')}: unknown floor key {sorted(unknown)[0]!r} (height, size)")
    ms = [m for o in objects for m in o.parts.values()]
    if ms:
        b = np.array([m.bounds for m in ms])
        lo, hi = b[:, 0].min(0), b[:, 1].max(0)
    else:
        lo, hi = np.array([-2.0, -2.0, 0.0]), np.array([2.0, 2.0, 0.0])
    found = [o.floor for o in objects if o.floor is not None]   # a room's own floor, where people stand
    grounds = [o.ground for o in objects if o.ground is not None]   # where a lone mesh stands
    bottom = min(grounds) if grounds else lo[2]
    height = float(cfg.get("height", max(found) if found else (bottom if at_bottom else 0.0)))
    center = np.array([(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, 0.0])
    size = cfg.get("size") or [max(4.0, hi[0] - lo[0] + 3.0), max(4.0, hi[1] - lo[1] + 3.0)]
    raw = LDict(name="floor", type="floor", position=[float(center[0]), float(center[1]), 0.0],
                params={"height": height, "size": [float(s) for s in size]})
    raw.line = line_of(spec, "floor") or 0
    raw.key_lines = {}
    return build_object(raw, path, path.parent, TYPES, {o.name for o in objects})

