"""motion.glb: an animated glTF 2.0 binary with the body as a skinned mesh (rest vertices, four
strongest skinning weights per vertex), the model's skeleton as a node tree, and one animation
(each joint's rotation per frame, the root's translation).

glTF is +Y up; a top node turns our world (+Z up) into it, so viewers show the motion upright
and in place. Linear blend skinning only: the model's pose blend shapes are not in the file (a
few millimetres at bent joints).
"""

from __future__ import annotations

import json
import math
import struct
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from interact.motion.export_bvh import local_rotations, rest_joints

Z_UP_TO_Y_UP = Rotation.from_euler("x", -math.pi / 2)     # world (x, y, z) -> glTF (x, z, -y)
FLOAT, USHORT, UINT = 5126, 5123, 5125


class _Buffer:
    def __init__(self):
        self.data = bytearray()
        self.views, self.accessors = [], []

    def add(self, array: np.ndarray, ctype: int, kind: str, target: int | None = None, minmax: bool = False) -> int:
        while len(self.data) % 4:
            self.data.append(0)
        raw = np.ascontiguousarray(array).tobytes()
        view = {"buffer": 0, "byteOffset": len(self.data), "byteLength": len(raw)}
        if target is not None:
            view["target"] = target
        self.data += raw
        self.views.append(view)
        count = array.shape[0]
        acc = {"bufferView": len(self.views) - 1, "componentType": ctype, "count": int(count), "type": kind}
        if minmax:
            flat = array.reshape(count, -1)
            acc["min"] = [float(x) for x in flat.min(0)]
            acc["max"] = [float(x) for x in flat.max(0)]
        self.accessors.append(acc)
        return len(self.accessors) - 1


def write_glb(path, body, params: dict, fps: int) -> Path:
    rest = rest_joints(body)
    parents = np.asarray(body.parents)
    names = list(body.joint_names)
    J = len(names)
    rots = local_rotations(body, params)                       # (T, J, 3)
    T = rots.shape[0]
    buf = _Buffer()
    verts = body.v_template.cpu().numpy().astype(np.float32)
    faces = np.asarray(body.faces, np.uint32)
    import trimesh

    normals = trimesh.Trimesh(verts, faces, process=False).vertex_normals.astype(np.float32)
    w = body.weights.cpu().numpy()
    top = np.argsort(-w, axis=1)[:, :4]
    tw = np.take_along_axis(w, top, 1)
    tw = (tw / np.maximum(tw.sum(1, keepdims=True), 1e-9)).astype(np.float32)
    pos_acc = buf.add(verts, FLOAT, "VEC3", 34962, minmax=True)
    nrm_acc = buf.add(normals, FLOAT, "VEC3", 34962)
    jnt_acc = buf.add(top.astype(np.uint16), USHORT, "VEC4", 34962)
    wgt_acc = buf.add(tw, FLOAT, "VEC4", 34962)
    idx_acc = buf.add(faces.reshape(-1), UINT, "SCALAR", 34963, minmax=True)
    # bind pose: joints at their rest positions (model frame), no rotation, under the top node
    W = np.eye(4)
    W[:3, :3] = Z_UP_TO_Y_UP.as_matrix()
    ibm = np.zeros((J, 4, 4), np.float32)
    for j in range(J):
        M = np.eye(4)
        M[:3, 3] = rest[j]
        ibm[j] = np.linalg.inv(W @ M).astype(np.float32)
    # glTF stores matrices column-major
    ibm_acc = buf.add(np.ascontiguousarray(ibm.transpose(0, 2, 1)).reshape(J, 16), FLOAT, "MAT4")
    times = (np.arange(T) / fps).astype(np.float32)
    time_acc = buf.add(times, FLOAT, "SCALAR", minmax=True)
    quats = Rotation.from_rotvec(rots.reshape(-1, 3)).as_quat().reshape(T, J, 4).astype(np.float32)   # x, y, z, w
    root = int(np.where(parents < 0)[0][0])
    root_pos = (rest[root][None] + np.asarray(params["transl"], np.float64)).astype(np.float32)
    nodes = [{"name": "world_z_up", "rotation": [float(x) for x in Z_UP_TO_Y_UP.as_quat()], "children": [2 + root]},
             {"name": "body", "mesh": 0, "skin": 0}]
    channels, samplers = [], []
    for j in range(J):
        node = {"name": names[j], "rotation": [float(x) for x in quats[0, j]]}
        node["translation"] = [float(x) for x in (root_pos[0] if j == root else rest[j] - rest[parents[j]])]
        kids = [2 + c for c in range(J) if parents[c] == j]
        if kids:
            node["children"] = kids
        nodes.append(node)
        out = buf.add(np.ascontiguousarray(quats[:, j]), FLOAT, "VEC4")
        samplers.append({"input": time_acc, "output": out, "interpolation": "LINEAR"})
        channels.append({"sampler": len(samplers) - 1, "target": {"node": 2 + j, "path": "rotation"}})
    out = buf.add(root_pos, FLOAT, "VEC3")
    samplers.append({"input": time_acc, "output": out, "interpolation": "LINEAR"})
    channels.append({"sampler": len(samplers) - 1, "target": {"node": 2 + root, "path": "translation"}})
    gltf = {
        "asset": {"version": "2.0", "generator": "interact animate"},
        "scene": 0,
        "scenes": [{"nodes": [0, 1]}],
        "nodes": nodes,
        "meshes": [{"name": "body", "primitives": [{"attributes": {"POSITION": pos_acc, "NORMAL": nrm_acc,
                                                                  "JOINTS_0": jnt_acc, "WEIGHTS_0": wgt_acc},
                                                   "indices": idx_acc, "mode": 4}]}],
        "skins": [{"name": "skeleton", "joints": [2 + j for j in range(J)], "skeleton": 2 + root,
                   "inverseBindMatrices": ibm_acc}],
        "animations": [{"name": "motion", "channels": channels, "samplers": samplers}],
        "buffers": [{"byteLength": len(buf.data)}],
        "bufferViews": buf.views,
        "accessors": buf.accessors,
    }
    js = json.dumps(gltf, separators=(",", ":")).encode()
    js += b" " * ((4 - len(js) % 4) % 4)
    data = bytes(buf.data) + b"\0" * ((4 - len(buf.data) % 4) % 4)
    total = 12 + 8 + len(js) + 8 + len(data)
    with open(path, "wb") as f:
        f.write(struct.pack("<III", 0x46546C67, 2, total))
        f.write(struct.pack("<II", len(js), 0x4E4F534A))
        f.write(js)
        f.write(struct.pack("<II", len(data), 0x004E4942))
        f.write(data)
    return Path(path)
