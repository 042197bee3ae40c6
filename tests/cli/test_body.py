"""`interact body`: a mesh and a picture from shape and pose numbers, a parameters file, bad joints."""

import numpy as np


def test_writes_mesh_and_picture(tmp_path):
    import trimesh

    from interact.cli import main

    ply, png = tmp_path / "body.ply", tmp_path / "body.png"
    rc = main(["body", "--betas", "1", "0", "-1", "--pose", "left_shoulder=0,0,1.0;right_knee=1.2,0,0",
               "--out", str(ply), "--picture", str(png), "--size", "160", "200"])
    assert rc == 0 and ply.exists() and png.exists()
    mesh = trimesh.load(ply, process=False)
    assert abs(mesh.vertices[:, 2].min()) < 1e-4 and mesh.vertices[:, 2].max() > 1.5
    import open3d as o3d

    img = np.asarray(o3d.io.read_image(str(png)))
    assert img.shape == (200, 320, 3) and (img < 240).any(axis=2).mean() > 0.05


def test_params_file_and_errors(tmp_path, capsys):
    from interact.cli import main

    params = tmp_path / "p.json"
    params.write_text('{"betas": [0.5], "body_pose": ' + str([0.0] * 63) + ', "note": "ignored"}')
    assert main(["body", "--params", str(params), "--save-params", str(tmp_path / "out.npz")]) == 0
    saved = np.load(tmp_path / "out.npz")
    assert saved["transl"].shape == (1, 3) and saved["global_orient"].shape == (1, 3)
    assert main(["body", "--pose", "left_elbw=0,1,0"]) == 2
    assert "unknown joint" in capsys.readouterr().err
