"""glTF as the web delivers it: meshopt-compressed buffers (`EXT_meshopt_compression`) decoded
into a plain GLB that trimesh reads, quantized attributes (`KHR_mesh_quantization`) read as their
normalized values, and a one-line error naming any required extension that is not read."""

from __future__ import annotations

import base64
import io
import json
import os
import struct
from pathlib import Path

import numpy as np

from interact.errors import InteractError

# extensions whose data trimesh reads, or that only change the look (materials, textures, lights)
READ = {"EXT_meshopt_compression", "KHR_mesh_quantization", "KHR_materials_unlit", "KHR_texture_transform",
        "KHR_materials_pbrSpecularGlossiness", "KHR_materials_emissive_strength", "KHR_materials_transmission",
        "KHR_materials_clearcoat", "KHR_materials_ior", "KHR_materials_specular", "KHR_materials_sheen",
        "KHR_materials_volume", "KHR_materials_variants", "KHR_lights_punctual", "KHR_texture_basisu",
        "EXT_texture_webp", "KHR_materials_iridescence", "KHR_materials_anisotropy"}
_GLB, _JSON, _BIN = 0x46546C67, 0x4E4F534A, 0x004E4942
_SIZES = {5120: 1, 5121: 1, 5122: 2, 5123: 2, 5125: 4, 5126: 4}
_WIDTH = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT2": 4, "MAT3": 9, "MAT4": 16}


def _read(path: Path, context: str) -> tuple[bytes, dict, list]:
    """(the file's bytes, its glTF JSON, its buffers): each buffer's bytes, or the path of the
    buffer file beside it, there but not read yet (`_fetch` reads it)."""
    data = path.read_bytes()
    if path.suffix.lower() == ".glb" or data[:4] == b"glTF":
        magic, _, length = struct.unpack_from("<III", data, 0)
        if magic != _GLB:
            raise InteractError(f"{context}: {path.name} is not a binary glTF (bad header); re-export it as .glb")
        doc, chunk, pos = None, None, 12
        while pos + 8 <= min(length, len(data)):
            size, kind = struct.unpack_from("<II", data, pos)
            body = data[pos + 8:pos + 8 + size]
            if kind == _JSON:
                doc = json.loads(body.decode("utf-8"))
            elif kind == _BIN and chunk is None:
                chunk = bytes(body)
            pos += 8 + size + (-size % 4)
        if doc is None:
            raise InteractError(f"{context}: {path.name} has no JSON chunk; re-export it as .glb")
    else:
        doc, chunk = json.loads(data.decode("utf-8")), None
    buffers = []
    for i, b in enumerate(doc.get("buffers", [])):
        uri = b.get("uri")
        if uri is None:
            buffers.append(chunk or b"")
        elif uri.startswith("data:"):
            buffers.append(base64.b64decode(uri.split(",", 1)[1]))
        elif (path.parent / uri).is_file():
            buffers.append(path.parent / uri)
        elif b.get("extensions", {}).get("EXT_meshopt_compression", {}).get("fallback"):
            buffers.append(b"")          # a fallback buffer: the compressed views stand for it
        else:
            raise InteractError(f"{context}: {path.name} needs its buffer file {uri!r} next to it; copy it there")
    return data, doc, buffers


def _fetch(path: Path, buffers: list) -> list[bytes]:
    """`buffers` of `_read` with the buffer files read."""
    return [b.read_bytes() if isinstance(b, Path) else b for b in buffers]


def check_extensions(doc: dict, path: Path, context: str) -> None:
    """A one-line error for a required extension whose data this loader does not read."""
    unread = [e for e in doc.get("extensionsRequired", []) if e not in READ]
    if unread:
        raise InteractError(f"{context}: {path.name} needs the glTF extension {unread[0]}, which is not read here; "
                            "re-export the file without it (e.g. gltf-transform copy, or gltfpack -noq)")


def needs_decoding(doc: dict) -> bool:
    return any("EXT_meshopt_compression" in v.get("extensions", {}) for v in doc.get("bufferViews", []))


def plain_glb(doc: dict, buffers: list[bytes], context: str) -> bytes:
    """One GLB whose single buffer holds every buffer view decoded (meshopt) or copied."""
    try:
        import meshopt
    except ImportError:
        raise InteractError(f"{context}: the file is meshopt-compressed; install the decoder: pip install meshopt") \
            from None
    doc = json.loads(json.dumps(doc))
    out = bytearray()
    for view in doc.get("bufferViews", []):
        ext = view.pop("extensions", {}).pop("EXT_meshopt_compression", None)
        if ext is not None:
            src = buffers[ext["buffer"]]
            raw = src[ext.get("byteOffset", 0):ext.get("byteOffset", 0) + ext["byteLength"]]
            try:
                data = meshopt.decode_gltf_buffer(raw, ext["count"], ext["byteStride"], ext["mode"],
                                                  ext.get("filter", "NONE"))
            except Exception as exc:
                raise InteractError(f"{context}: a meshopt-compressed buffer does not decode ({exc}); "
                                    "re-export the file") from None
            data = np.ascontiguousarray(data).tobytes()
            view["byteLength"] = len(data)
            if ext["mode"] == "ATTRIBUTES":
                view["byteStride"] = ext["byteStride"]
        else:
            src = buffers[view.get("buffer", 0)]
            data = src[view.get("byteOffset", 0):view.get("byteOffset", 0) + view["byteLength"]]
        out += b"\0" * (-len(out) % 4)
        view["buffer"], view["byteOffset"] = 0, len(out)
        out += data
    out += b"\0" * (-len(out) % 4)
    doc["buffers"] = [{"byteLength": len(out)}]
    for key in ("extensionsUsed", "extensionsRequired"):
        if key in doc:
            doc[key] = [e for e in doc[key] if e != "EXT_meshopt_compression"]
    _dequantize(doc, out)
    for key in ("images", "textures", "samplers"):   # only the geometry is read
        doc.pop(key, None)
    for mat in doc.get("materials", []):
        pbr = mat.get("pbrMetallicRoughness", {})
        mat.clear()
        if "baseColorFactor" in pbr:
            mat["pbrMetallicRoughness"] = {"baseColorFactor": pbr["baseColorFactor"]}
    text = json.dumps(doc).encode("utf-8")
    text += b" " * (-len(text) % 4)
    glb = struct.pack("<III", _GLB, 2, 12 + 8 + len(text) + 8 + len(out))
    return glb + struct.pack("<II", len(text), _JSON) + text + struct.pack("<II", len(out), _BIN) + bytes(out)


def _dequantize(doc: dict, buf: bytearray) -> None:
    """Vertex positions stored as (normalized) integers become floats, appended to `buf`, so every
    reader gets the values the file means (trimesh reads the integers as they are)."""
    done: dict[int, int] = {}
    for mesh in doc.get("meshes", []):
        for prim in mesh.get("primitives", []):
            for attr in ("POSITION", "NORMAL"):
                a = prim.get("attributes", {}).get(attr)
                if a is None or a in done:
                    continue
                acc = doc["accessors"][a]
                if acc.get("componentType") == 5126 or "bufferView" not in acc:
                    continue
                values = _accessor(doc, buf, acc)
                if acc.get("normalized"):
                    ct = acc["componentType"]
                    bits = {5120: 127.0, 5121: 255.0, 5122: 32767.0, 5123: 65535.0}[ct]
                    values = np.maximum(values / bits, -1.0) if ct in (5120, 5122) else values / bits
                values = values.astype(np.float32)
                buf += b"\0" * (-len(buf) % 4)
                doc["bufferViews"].append({"buffer": 0, "byteOffset": len(buf), "byteLength": values.nbytes})
                buf += values.tobytes()
                acc.update(bufferView=len(doc["bufferViews"]) - 1, byteOffset=0, componentType=5126,
                           normalized=False)
                if "min" in acc:
                    acc["min"], acc["max"] = values.min(0).tolist(), values.max(0).tolist()
                done[a] = 1
    doc["buffers"][0]["byteLength"] = len(buf) + (-len(buf) % 4)
    buf += b"\0" * (-len(buf) % 4)


def _accessor(doc: dict, buf: bytearray, acc: dict) -> np.ndarray:
    view = doc["bufferViews"][acc["bufferView"]]
    dtype = {5120: np.int8, 5121: np.uint8, 5122: np.int16, 5123: np.uint16, 5125: np.uint32, 5126: np.float32}
    ct, width, count = acc["componentType"], _WIDTH[acc["type"]], acc["count"]
    stride = view.get("byteStride") or _SIZES[ct] * width
    start = view["byteOffset"] + acc.get("byteOffset", 0)
    rows = np.frombuffer(bytes(buf[start:start + stride * (count - 1) + _SIZES[ct] * width]) + b"\0" * stride,
                         np.uint8)[:stride * count].reshape(count, stride)
    return rows[:, :_SIZES[ct] * width].copy().view(dtype[ct]).reshape(count, width).astype(np.float64)


def open_gltf(path: Path, context: str) -> dict:
    """The arguments of `trimesh.load` for `path`, the file read once: its own bytes (with a
    resolver for the buffer and texture files beside it), or its decoded GLB."""
    data, doc, buffers = _read(path, context)
    check_extensions(doc, path, context)
    if not needs_decoding(doc) and not _quantized(doc):
        from trimesh.resolvers import FilePathResolver

        return dict(file_obj=io.BytesIO(data), file_type=path.suffix.lower()[1:],
                    resolver=FilePathResolver(os.path.abspath(os.path.expanduser(str(path)))))
    return dict(file_obj=io.BytesIO(plain_glb(doc, _fetch(path, buffers), context)), file_type="glb")


def _quantized(doc: dict) -> bool:
    return "KHR_mesh_quantization" in doc.get("extensionsUsed", [])
