"""The lightplan module's inputs, rendering and scoring against the CLI on the same files:
evaluate equals `lightplan score --json`, render equals `lightplan render`, change sets equal the
whole evaluation of the changed pattern, batches equal one-by-one calls at any thread count."""
import json
import os

import matplotlib.image as mpimg
import numpy as np
import pytest

from lightplan_support import ASSETS, SHAPES3, STROKES, cli, cli_error, module, random_pattern, random_rows


@pytest.fixture
def lp():
    return module()


def test_evaluate_equals_cli_score(lp, tmp_path):
    p = random_pattern(lp, n=60, width=128, height=96, seed=1)
    p.save(tmp_path / "p.json")
    cli_z = json.loads(cli("score", tmp_path / "p.json", "--guide", STROKES, "--json").stdout)["z"]
    guide = lp.load_guide(STROKES, size=(128, 96))
    assert guide.shape == (96, 128) and guide.dtype == np.float32
    objective = lp.objective("mean_abs", guide, lp.load_shapes(p.shapes))
    assert objective.evaluate(p) == cli_z
    # The pattern read back from the file scores the same (the file format loses nothing).
    assert objective.evaluate(lp.Pattern.load(tmp_path / "p.json")) == cli_z
    # A glTF shape beside a built-in one.
    leaf = os.path.join(ASSETS, "maple_leaf.gltf")
    q = random_pattern(lp, n=30, width=128, height=96, seed=12, shapes=["builtin:circle", leaf])
    q.save(tmp_path / "q.json")
    cli_z = json.loads(cli("score", tmp_path / "q.json", "--guide", STROKES, "--json").stdout)["z"]
    shapes = lp.load_shapes(["builtin:circle", os.path.relpath(leaf)])
    assert shapes.specs == ["builtin:circle", leaf] and len(shapes) == 2
    assert lp.objective("mean_abs", guide, shapes).evaluate(q) == cli_z


def test_cli_score_reports_what_optimize_reported(lp, tmp_path):
    """A default run's pattern, scored by `lightplan score`, gets the run's own z and reference
    (the run file's z_final and quality_reference) under the default objective, and the module's
    density objective gives the same z."""
    import h5py
    ramp = os.path.join(ASSETS, "ramp.png")
    cli("optimize", "--guide", ramp, "--size", "128x48", "--max-iterations", "300", "-o", tmp_path / "r.h5", "--quiet")
    scored = json.loads(cli("score", tmp_path / "r.pattern.json", "--guide", ramp, "--json").stdout)
    with h5py.File(tmp_path / "r.h5", "r") as f:
        assert f.attrs["objective"] == "density"
        assert scored["objective"]["type"] == "density"
        assert scored["objective"]["z"] == f.attrs["z_final"]
        assert scored["objective"]["reference"]["value"] == f.attrs["quality_reference"]
        assert scored["objective"]["reference"]["label"] == f.attrs["quality_reference_label"]
    p = lp.Pattern.load(tmp_path / "r.pattern.json")
    guide = lp.load_guide(ramp, size=(128, 48))
    assert lp.objective("density", guide, lp.load_shapes(p.shapes)).evaluate(p) == scored["objective"]["z"]
    # The paper's z of a dithered grey is far from it: what score alone used to print.
    assert scored["z"] > 5 * scored["objective"]["z"]


def test_render_binary_equals_cli_render(lp, tmp_path):
    p = random_pattern(lp, n=30, width=80, height=60, seed=2)
    p.save(tmp_path / "p.json")
    cli("render", tmp_path / "p.json", "-o", tmp_path / "mask.png", "--binary")
    png = mpimg.imread(tmp_path / "mask.png")
    png = png if png.ndim == 2 else png[..., 0]
    mask = lp.render(p)
    assert mask.shape == (60, 80) and mask.dtype == np.uint8
    assert mask.sum() > 100
    np.testing.assert_array_equal(mask, (png > 0.5).astype(np.uint8))


def test_render_colour_equals_cli_render(lp, tmp_path):
    p = random_pattern(lp, n=30, width=80, height=60, seed=3)
    p.save(tmp_path / "p.json")
    cli("render", tmp_path / "p.json", "-o", tmp_path / "c.png", "--background", "0.2,0.1,0")
    png = mpimg.imread(tmp_path / "c.png")[..., :3]
    img = lp.render(p, binary=False, background=(0.2, 0.1, 0.0))
    assert img.shape == (60, 80, 3) and img.dtype == np.float32
    # The PNG holds the same sRGB values quantized to 8 bits.
    assert np.abs(np.round(img * 255) - np.round(png * 255)).max() <= 1


def test_guide_from_array_equals_guide_from_file(lp):
    rgba = mpimg.imread(STROKES)  # float32 (384, 512, 4)
    from_file = lp.load_guide(STROKES, size=(128, 96))
    from_array = lp.load_guide((rgba * 255).round().astype(np.uint8), size=(128, 96))
    np.testing.assert_allclose(from_array, from_file, atol=1e-6)  # 8-bit values scaled as OIIO does, to float rounding
    alpha = lp.load_guide(rgba, channel="alpha", invert=True)
    np.testing.assert_allclose(alpha, 1 - rgba[..., 3], atol=1e-6)
    grey = lp.load_guide(np.full((6, 8), 0.25))
    assert grey.shape == (6, 8) and np.all(grey == np.float32(0.25))


def test_change_sets_equal_whole_evaluation(lp):
    for name in lp.objective_names():
        p = random_pattern(lp, n=50, seed=4)
        obj = lp.objective(name, lp.load_guide(STROKES, size=(128, 96)), SHAPES3)
        ref = obj.reference(p)
        assert ref.z == obj.evaluate(p)
        rows = random_rows(3, 128, 96, seed=5)
        changes = [
            lp.Change(replace_index=[3], replace=rows[0]),
            lp.Change(removed=[0, 7, 49]),
            lp.Change(added=rows[1:3]),
            lp.Change(replace_index=[1, 2], replace=rows[:2], removed=[5], added=rows[2]),
            lp.Change(),
        ]
        expected = [obj.evaluate(p.with_change(c)) for c in changes]
        assert [ref.evaluate(c) for c in changes] == expected, name
        for threads in (1, 2):
            assert list(ref.evaluate_many(changes, threads=threads)) == expected, name
        assert list(obj.evaluate_many([p.with_change(c) for c in changes], threads=2)) == expected
        # Moving the reference keeps it equal to a fresh one.
        assert ref.apply(changes[3]) == expected[3]
        assert ref.pattern == p.with_change(changes[3])
        assert ref.evaluate(changes[0]) == obj.evaluate(ref.pattern.with_change(changes[0]))


def test_change_batch_equals_changes(lp):
    p = random_pattern(lp, n=40, seed=6)
    obj = lp.objective("mean_abs", lp.load_guide(STROKES, size=(128, 96)), SHAPES3)
    ref = obj.reference(p)
    rows = random_rows(300, 128, 96, seed=7)
    rng = np.random.default_rng(8)
    op = rng.integers(0, 3, 300)
    index = rng.integers(0, 40, 300)
    batch = lp.ChangeBatch(index, rows, op)
    assert len(batch) == 300
    singles = [lp.Change(replace_index=[i], replace=r) if o == 0 else lp.Change(removed=[i]) if o == 1 else lp.Change(added=r)
               for i, r, o in zip(index, rows, op)]
    z1 = ref.evaluate_many(batch, threads=1)
    np.testing.assert_array_equal(z1, ref.evaluate_many(batch, threads=2))
    np.testing.assert_array_equal(z1, [obj.evaluate(p.with_change(c)) for c in singles])


def test_density_objective_options(lp):
    guide = lp.load_guide(STROKES, size=(64, 48))
    p = random_pattern(lp, n=20, width=64, height=48, seed=9)
    a = lp.objective("density", guide, SHAPES3, sigma=1.0).evaluate(p)
    b = lp.objective({"type": "density", "sigma": 3.0}, guide, SHAPES3).evaluate(p)
    assert 0 <= a <= 1 and 0 <= b <= 1 and a != b
    assert lp.objective("mean_abs", guide, SHAPES3).lower_bound == pytest.approx(np.minimum(guide, 1 - guide).mean(), abs=1e-6)


def test_pattern_json_round_trip_and_view(lp, tmp_path):
    p = random_pattern(lp, n=5, seed=10)
    q = lp.Pattern.from_json(p.to_json())
    assert q == p
    assert lp.Pattern.from_json(json.loads(p.to_json())) == p
    p.save(tmp_path / "p.json")
    assert json.loads((tmp_path / "p.json").read_text()) == json.loads(p.to_json(base_dir=tmp_path))
    view = p.instances
    assert view.dtype == lp.instance_dtype and view.shape == (5,)
    view["x"][0] = 12.5
    assert p.instances["x"][0] == 12.5  # a view, not a copy
    before = lp.render(p).copy()
    view["scale"][:] = 1e-3
    assert lp.render(p).sum() < before.sum()
    p.instances = random_rows(8, 128, 96, seed=11)  # another count: old views stay readable
    assert len(p) == 8 and view.shape == (5,) and view["x"][0] == 12.5
    del p
    assert view["x"][0] == 12.5  # the view keeps its memory alive


def test_in_motion_scores_what_the_cli_optimized(lp, tmp_path):
    # The motion is the config's "animation" block: given as animation=, the module's in_motion
    # scores the run's final pattern exactly as the optimizer did, and changes incrementally.
    import h5py
    block = {"type": "in_motion", "base": {"type": "mean_abs"}, "frames": 3, "loop": 30}
    animation = {"seed": 9, "group": {"major": 6}}
    (tmp_path / "c.json").write_text(json.dumps({"size": [96, 72], "seed": 4, "objective": block, "animation": animation,
                                                 "stop": {"max_iterations": 100}}))
    cli("optimize", tmp_path / "c.json", "--guide", STROKES, "-o", tmp_path / "r.h5", "--quiet")
    with h5py.File(tmp_path / "r.h5", "r") as f:
        # in_motion's z is its frames' integer sum over T x the base's divisor, stored as that integer
        z_final = float(f["iterations/z_reference_sum"][-1]) / float(f.attrs["z_divisor"])
    p = lp.Pattern.load(tmp_path / "r.pattern.json")
    guide = lp.load_guide(STROKES, size=(96, 72))
    objective = lp.objective(block, guide, lp.load_shapes(p.shapes), animation=animation)
    assert objective.evaluate(p) == z_final
    # The default motion is another motion: another z.
    assert lp.objective(block, guide, lp.load_shapes(p.shapes)).evaluate(p) != z_final


def test_in_motion_refuses_a_bad_animation_argument(lp):
    # Each bad animation= is one error naming the field; a value that is no dict was once taken as
    # "no animation block" and scored the default motion silently.
    import numpy as np
    guide = np.zeros((40, 48), dtype=np.float32)
    guide[10:30, 10:30] = 1.0
    block = {"type": "in_motion", "base": {"type": "mean_abs"}, "frames": 3, "loop": 30}
    for animation, field in (("x", "animation"), (5, "animation"), ([1], "animation"), ({"loop": False}, "/animation/loop"),
                             ({"group": {"major": -1}}, "/animation/group/major"), ({"nosuch": 1}, "/animation/nosuch"),
                             ({"fps": float("nan")}, "/fps")):
        with pytest.raises((ValueError, TypeError)) as e:
            lp.objective(block, guide, ["builtin:circle"], animation=animation)
        assert field in str(e.value) and "\n" not in str(e.value), (animation, str(e.value))


def test_animate_refuses_a_damaged_recorded_motion(tmp_path):
    # An in_motion run animated without a config plays its recorded animation block: a damaged
    # one is one line naming the run file and the field, exit 2, nothing written.
    import h5py
    block = {"type": "in_motion", "base": {"type": "mean_abs"}, "frames": 2, "loop": 12}
    (tmp_path / "c.json").write_text(json.dumps({"size": [48, 36], "seed": 4, "objective": block,
                                                 "stop": {"max_iterations": 20}}))
    cli("optimize", tmp_path / "c.json", "--guide", STROKES, "-o", tmp_path / "r.h5", "--quiet")
    for name, animation, field in (("a", "x", "/animation"), ("b", {"group": {"major": -1}}, "/animation/group/major")):
        run = tmp_path / f"{name}.h5"
        run.write_bytes((tmp_path / "r.h5").read_bytes())
        with h5py.File(run, "r+") as f:
            config = json.loads(f.attrs["config"])
            config["animation"] = animation
            f.attrs["config"] = json.dumps(config)
        message = cli_error("animate", run, "--frames", 12, "-o", tmp_path / f"anim-{name}")
        assert str(run) in message and field in message and "attribute config" in message, message
        assert not (tmp_path / f"anim-{name}").exists()
