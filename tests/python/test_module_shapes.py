"""Issue 28: the module's load_shapes reads FBX, OBJ, COLLADA, PLY, STL and 3DS through the
CLI's loader: the same mesh, the same warnings, the same refusals."""
import os

import pytest

from lightplan_support import ROOT, module

MODELS = os.path.join(ROOT, "tests", "data", "shapes", "assimp")
BLENDER = os.path.join(ROOT, "tests", "data", "shapes", "blender")


@pytest.fixture(scope="module")
def lp():
    return module()


def test_every_assimp_format_loads(lp):
    files = ["FBX/box.fbx", "OBJ/box.obj", "Collada/cube_triangulate.dae", "PLY/cube_binary.ply",
             "STL/triangle.stl", "3DS/fels.3ds"]
    shapes = lp.load_shapes([os.path.join(MODELS, f) for f in files])
    assert len(shapes) == len(files)


def test_warnings_once_per_kind(lp):
    with pytest.warns(UserWarning):
        shapes = lp.load_shapes([os.path.join(MODELS, "Collada", "box_nested_animation.dae")])
    kinds = [w.split(": ")[-1].split(" ignored")[0] for w in shapes.warnings]
    assert "skins (meshes with bones)" in kinds
    assert len(kinds) == len(set(kinds))


def test_every_shape_warning_is_a_python_warning(lp):
    # They were only listed on the Shapes: the CLI says each, the module now warns each
    # (warnings filters, -W error included, reach them).
    with pytest.warns(UserWarning) as said:
        shapes = lp.load_shapes([os.path.join(MODELS, "Collada", "box_nested_animation.dae")])
    assert [str(w.message) for w in said] == shapes.warnings
    assert len(shapes.warnings) >= 2


def test_blender_fbx_and_glb_same_size(lp):
    a = lp.load_shapes([os.path.join(BLENDER, "monkey.glb")])
    b = lp.load_shapes([os.path.join(BLENDER, "monkey_zup.fbx")])
    assert len(a) == len(b) == 1


def test_bad_file_is_a_value_error_naming_it(lp, tmp_path):
    bad = tmp_path / "huge.ply"
    bad.write_text("ply\nformat ascii 1.0\nelement face 2000000000\nend_header\n")
    with pytest.raises(ValueError, match="huge.ply: PLY header: element face declares 2000000000"):
        lp.load_shapes([str(bad)])
    obj = tmp_path / "up.obj"
    obj.write_text("mtllib ../x.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    with pytest.raises(ValueError, match=r'up.obj: refers to "../x.mtl": a ".." segment'):
        lp.load_shapes([str(obj)])
