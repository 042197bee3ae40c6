"""glTF as the web delivers it: meshopt-compressed, quantized buffers read; an extension that is not
read is named in a one-line error."""

import json
import struct

import meshopt
import numpy as np
import pytest
import trimesh

from interact.errors import InteractError
from interact.scene.meshes import load_mesh


def _glb(doc: dict, binary: bytes) -> bytes:
    text = json.dumps(doc).encode()
    text += b" " * (-len(text) % 4)
    binary += b"\0" * (-len(binary) % 4)
    return (struct.pack("<III", 0x46546C67, 2, 28 + len(text) + len(binary))
            + struct.pack("<II", len(text), 0x4E4F534A) + text + struct.pack("<II", len(binary), 0x004E4942) + binary)


def _compressed_box(scale: float = 0.5) -> tuple[bytes, trimesh.Trimesh]:
    """A 1 x 0.6 x 0.4 box as gltfpack writes it: positions as normalized int16 with the scale on the
    node, index and vertex buffers meshopt-compressed, an uncompressed fallback buffer."""
    box = trimesh.creation.box(extents=[1.0, 0.6, 0.4])
    q = np.zeros((len(box.vertices), 4), np.int16)       # 8-byte stride, as gltfpack pads VEC3 int16
    q[:, :3] = np.round(box.vertices / scale * 32767).astype(np.int16)
    idx = box.faces.astype(np.uint16).reshape(-1)
    enc_v = meshopt.encode_gltf_buffer(q.view(np.uint8).reshape(len(q), 8), "ATTRIBUTES")
    enc_i = meshopt.encode_gltf_buffer(idx, "TRIANGLES")
    comp = enc_i + b"\0" * (-len(enc_i) % 4)
    off_v = len(comp)
    comp += enc_v
    comp += b"\0" * (-len(comp) % 4)
    ext = "EXT_meshopt_compression"
    doc = {"asset": {"version": "2.0"}, "extensionsUsed": [ext, "KHR_mesh_quantization"],
           "extensionsRequired": [ext, "KHR_mesh_quantization"],
           "buffers": [{"byteLength": len(comp)},
                       {"byteLength": idx.nbytes + 4 + q.nbytes, "extensions": {ext: {"fallback": True}}}],
           "bufferViews": [
               {"buffer": 1, "byteOffset": 0, "byteLength": idx.nbytes,
                "extensions": {ext: {"buffer": 0, "byteOffset": 0, "byteLength": len(enc_i), "mode": "TRIANGLES",
                                     "byteStride": 2, "count": len(idx)}}},
               {"buffer": 1, "byteOffset": idx.nbytes + (-idx.nbytes % 4), "byteLength": q.nbytes, "byteStride": 8,
                "extensions": {ext: {"buffer": 0, "byteOffset": off_v, "byteLength": len(enc_v),
                                     "mode": "ATTRIBUTES", "byteStride": 8, "count": len(q)}}}],
           "accessors": [{"bufferView": 0, "componentType": 5123, "count": len(idx), "type": "SCALAR"},
                         {"bufferView": 1, "componentType": 5122, "normalized": True, "count": len(q), "type": "VEC3",
                          "min": [-32767] * 3, "max": [32767] * 3}],
           "meshes": [{"primitives": [{"attributes": {"POSITION": 1}, "indices": 0}]}],
           "nodes": [{"mesh": 0, "scale": [scale] * 3}], "scenes": [{"nodes": [0]}], "scene": 0}
    return _glb(doc, comp), box


def test_meshopt_compressed_quantized_glb_reads_as_its_geometry(tmp_path):
    data, box = _compressed_box()
    p = tmp_path / "box.glb"
    p.write_bytes(data)
    m = load_mesh(p, "scene")
    assert len(m.faces) == len(box.faces)
    np.testing.assert_allclose(m.extents, box.extents, atol=1e-3)
    assert m.is_watertight and abs(m.volume - box.volume) < 1e-3


def test_unread_required_extension_is_named(tmp_path):
    data, _ = _compressed_box()
    n = struct.unpack_from("<I", data, 12)[0]
    doc = json.loads(data[20:20 + n])
    doc["extensionsRequired"].append("KHR_draco_mesh_compression")
    p = tmp_path / "draco.glb"
    p.write_bytes(_glb(doc, data[28 + n:]))
    with pytest.raises(InteractError) as e:
        load_mesh(p, "scene")
    msg = str(e.value)
    assert "KHR_draco_mesh_compression" in msg and "\n" not in msg


def test_joined_meshes_keep_the_geometry_and_leave_the_textures():
    """`join` (a scene's or an object's one mesh) stacks vertices and faces as trimesh's
    concatenate does, without the textured materials that concatenate would hash and pack."""
    import numpy as np
    import trimesh
    from PIL import Image

    from interact.scene.meshes import join

    a = trimesh.creation.box((1.0, 1.0, 1.0))
    b = trimesh.creation.icosphere(subdivisions=2)
    b.apply_translation((2.0, 0, 0))
    for m in (a, b):
        m.visual = trimesh.visual.TextureVisuals(uv=np.random.default_rng(0).uniform(size=(len(m.vertices), 2)),
                                                 image=Image.new("RGB", (64, 64), (200, 30, 30)))
    joined, reference = join([a, b]), trimesh.util.concatenate([a, b])
    assert np.array_equal(joined.vertices, reference.vertices) and np.array_equal(joined.faces, reference.faces)
    assert joined.visual.kind is None and reference.visual.kind == "texture"
    assert len(join([]).faces) == 0


def test_a_textured_glb_is_read_as_its_geometry_without_the_texture(tmp_path):
    """Textures are dropped at load (nothing draws them; trimesh would repack them whenever the
    mesh is split into parts): the same triangles, no texture visual."""
    import numpy as np
    from PIL import Image

    box = trimesh.creation.box((1.0, 0.5, 0.25))
    box.visual = trimesh.visual.TextureVisuals(uv=np.random.default_rng(0).uniform(size=(len(box.vertices), 2)),
                                               image=Image.new("RGB", (32, 32), (10, 120, 200)))
    path = tmp_path / "textured.glb"
    box.export(path)
    m = load_mesh(path, "scene")
    assert m.visual.kind != "texture"
    np.testing.assert_allclose(np.sort(m.triangles.reshape(-1, 9), 0), np.sort(box.triangles.reshape(-1, 9), 0),
                               atol=1e-6)
