import io

import numpy as np
import trimesh

from robarch.geometry import CollisionChecker, attach_tool
from robarch.geometry.render import encode_png, render_png, scene_glb
from robarch.io import write_tree


def _png_size(data: bytes):
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    return int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")


def test_png_of_scene_with_robot(small_cell, tmp_path):
    cell = small_cell
    scene = cell.scene(assembled=["a", "b"], on_robot=["g3"])
    ch = CollisionChecker(cell.model, scene, attached=[attach_tool("g3", cell.tool_model("g3"))])
    q = np.array([3000, 2000, 4000, 0, 0.3, 0.2, 0, 0.6, 0])
    data = render_png(scene, checker=ch, q=q, width=160, height=120)
    assert _png_size(data) == (160, 120)
    empty = render_png(scene.without(*scene.ids), width=160, height=120)
    assert data != empty  # something was drawn
    write_tree(tmp_path / "out", {"s.png": data})
    assert (tmp_path / "out" / "s.png").read_bytes() == data
    assert [p.name for p in (tmp_path / "out").iterdir()] == ["s.png"]


def test_encode_png_round_trip():
    import zlib

    img = np.zeros((4, 5, 3), dtype=np.uint8)
    img[1, 2] = (255, 10, 20)
    data = encode_png(img)
    assert _png_size(data) == (5, 4)
    # walk the chunks, inflate IDAT, drop the filter bytes
    i, idat = 8, b""
    while i < len(data):
        n = int.from_bytes(data[i : i + 4], "big")
        tag = data[i + 4 : i + 8]
        if tag == b"IDAT":
            idat += data[i + 8 : i + 8 + n]
        assert zlib.crc32(data[i + 4 : i + 8 + n]) & 0xFFFFFFFF == int.from_bytes(data[i + 8 + n : i + 12 + n], "big")
        i += 12 + n
    raw = np.frombuffer(zlib.decompress(idat), dtype=np.uint8).reshape(4, 1 + 15)
    assert not raw[:, 0].any()
    np.testing.assert_array_equal(raw[:, 1:].reshape(4, 5, 3), img)


def test_glb_opens_with_trimesh(small_cell):
    cell = small_cell
    scene = cell.scene(assembled=["a", "b", "c"])
    ch = CollisionChecker(cell.model, scene)
    data = scene_glb(scene, checker=ch, q=np.array([3000, 2000, 4000, 0, 0.3, 0.2, 0, 0.6, 0]))
    loaded = trimesh.load(io.BytesIO(data), file_type="glb")
    # one node per object and per robot link, named after it (viz, issue 16)
    names = set(scene.ids) | {f"robot/{s.link}" for s in cell.model.shapes}
    assert set(loaded.geometry) == names
    lo, hi = loaded.bounds
    assert hi[2] > 9.0  # the ram reaches above 9 m: metres, z up
