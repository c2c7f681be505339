"""Instance identities (issue 25, item 1) through the Python module: an optimizer's result has
distinct ids and stored motion groups, and both survive the pattern file, the run file (read
with h5py) and copies; additions get fresh ids, replacements keep theirs."""
import json

import h5py
import numpy as np
import pytest

from lightplan_support import SHAPES3, STROKES, module

SMALL = {"size": [64, 48], "stop": {"max_iterations": 40, "max_seconds": 0}, "track": {"preview": False},
         "strategy": {"type": "local_search"}, "animation": {"groups": 3}}


@pytest.fixture
def lp():
    return module()


def test_ids_and_groups_survive_the_pattern_file_the_run_file_and_copies(lp, tmp_path):
    r = lp.optimize(SMALL, guide=STROKES, shapes=SHAPES3, run_file=tmp_path / "run.h5", seed=4)
    p = r.pattern
    assert p.has_ids and len(p) > 0
    ids = p.ids.copy()
    assert ids.dtype == np.uint64 and len(np.unique(ids)) == len(ids)
    assert p.groups["centres"].shape == (3, 2) and p.groups["fuzzifier"] == 2.0
    q = lp.Pattern.load(tmp_path / "run.pattern.json")
    assert q == p
    np.testing.assert_array_equal(q.ids, ids)
    doc = json.loads(p.to_json())
    assert doc["version"] == 2 and [i["id"] for i in doc["instances"]] == ids.tolist()
    with h5py.File(tmp_path / "run.h5") as f:
        np.testing.assert_array_equal(f["pattern/final"]["id"], ids)
        stored = json.loads(f["pattern"].attrs["groups"])
    np.testing.assert_array_equal(np.array(stored["centres"]), p.groups["centres"])
    np.testing.assert_array_equal(p.copy().ids, ids)
    p.save(tmp_path / "again.json")
    np.testing.assert_array_equal(lp.Pattern.load(tmp_path / "again.json").ids, ids)


def test_changes_keep_replaced_ids_and_give_additions_fresh_ones(lp, tmp_path):
    p = lp.optimize(SMALL, guide=STROKES, shapes=SHAPES3, run_file=None, seed=4).pattern
    ids = p.ids.copy()
    rows = p.instances.copy()
    q = p.with_change(lp.Change(replace_index=[1], replace=rows[3:4], removed=[0], added=rows[:2]))
    assert q.has_ids
    expected = np.concatenate([ids[1:], [ids.max() + 1, ids.max() + 2]])
    np.testing.assert_array_equal(q.ids, expected)


def test_duplicate_ids_from_python_are_refused(lp, tmp_path):
    p = lp.optimize(SMALL, guide=STROKES, shapes=SHAPES3, run_file=None, seed=4).pattern
    if len(p) < 2:
        pytest.skip("needs two instances")
    p.ids[1] = p.ids[0]
    with pytest.raises(ValueError, match=r"instances\[1\]\.id = \d+: duplicate of .*instances\[0\]\.id"):
        lp.render(p, shapes=lp.load_shapes(SHAPES3))
    # Patterns without identities are as before: ids are 0 and nobody minds.
    plain = lp.Pattern(8, 8, instances=np.array([(1, 1, 5, (0, 0, 0), 0, (1, 1, 1))] * 2, lp.instance_dtype))
    assert not plain.has_ids and plain.ids.tolist() == [0, 0] and plain.groups is None


def test_assigning_instances_keeps_ids_by_row_and_numbers_new_rows(lp):
    p = lp.optimize(SMALL, guide=STROKES, shapes=SHAPES3, run_file=None, seed=4).pattern
    ids = p.ids.copy()
    rows = np.concatenate([p.instances.copy(), p.instances[:1].copy()])
    p.instances = rows
    np.testing.assert_array_equal(p.ids, np.concatenate([ids, [ids.max() + 1]]))
