"""The analysis scripts on small HDF5 files made by fake_runs: outputs exist and say the right
things; bad input (a run still being written, another schema_version, an index naming missing
run files) is one line and exit code 2."""
import csv
import io
import json
import math
import os
import subprocess
import sys

import h5py
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
ANALYSIS = os.path.join(HERE, "..", "..", "analysis")
sys.path.insert(0, HERE)
sys.path.insert(0, ANALYSIS)

import fake_runs  # noqa: E402
import runfiles  # noqa: E402


def script(name, *args, cwd=None):
    return subprocess.run([sys.executable, os.path.join(ANALYSIS, name), *map(str, args)], capture_output=True,
                          text=True, cwd=cwd, timeout=120)


def refused(r, expect):
    assert r.returncode == 2, r.stdout + r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    assert "error:" in lines[0] and expect in lines[0], r.stderr


def test_the_reference_line_says_what_each_reference_is():
    # The demo's in_motion run reads z against z_est, an estimate it may beat: its legend once
    # called it "the best pixel halftone found", density's z_ht.
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import convergence
    for label, meaning in [("z_LB", "the best any binary render reaches"), ("z_ht", "the best pixel halftone found"),
                           ("z_est", "an estimate of the best the moving pattern can do, not a bound"),
                           ("z_new", None)]:
        fig, ax = plt.subplots()
        convergence.draw_lower_bound(ax, 0.02, label)
        text = ax.get_lines()[0].get_label()
        plt.close(fig)
        assert text == (f"{label} = 0.0200 ({meaning})" if meaning else f"{label} = 0.0200"), text


@pytest.mark.parametrize("images", [False, True])
def test_convergence_plot(tmp_path, images):
    run = tmp_path / "run.h5"
    fake_runs.make_run(run, images=images)
    r = script("convergence.py", run, "-o", tmp_path / "fig.png", "--references", 3)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "fig.png").stat().st_size > 10000


def test_convergence_refuses_a_running_file_unless_live(tmp_path):
    run = tmp_path / "run.h5"
    fake_runs.make_run(run, status="running")
    refused(script("convergence.py", run, "-o", tmp_path / "fig.png"), "still being written")
    assert not (tmp_path / "fig.png").exists()
    assert script("convergence.py", run, "-o", tmp_path / "fig.png", "--live").returncode == 0


def test_refuses_another_schema_version(tmp_path):
    run = tmp_path / "run.h5"
    fake_runs.make_run(run, schema_version=5)
    refused(script("convergence.py", run), "schema_version 5")


def test_refuses_a_missing_file(tmp_path):
    refused(script("convergence.py", tmp_path / "nope.h5"), "no such file")


def test_lambda_table_names_the_best_settings(tmp_path):
    fake_runs.lambda_sweep(tmp_path)
    r = script("lambda_table.py", tmp_path / "index.h5", "-o", tmp_path / "out")
    assert r.returncode == 0, r.stderr
    md = (tmp_path / "out" / "lambda_table.md").read_text()
    # Lowest z in the fake data: lambda_cre 0.1, lambda_del -0.3.
    assert "**Best final z:** lambda_cre=0.1 lambda_del=-0.3" in md
    assert "Fewest evaluations" in md and "Skipped 1 invalid points" in md
    csv = (tmp_path / "out" / "lambda_table.csv").read_text().splitlines()
    assert len(csv) == 1 + 4
    assert (tmp_path / "out" / "lambda_heatmaps.png").stat().st_size > 10000


def test_index_naming_missing_run_files_is_refused(tmp_path):
    fake_runs.lambda_sweep(tmp_path, missing="run-0002-abcdef02")
    refused(script("lambda_table.py", tmp_path / "index.h5"), "run-0002-abcdef02 names runs/run-0002-abcdef02.h5")


def test_fidelity_mean_and_worst(tmp_path):
    fake_runs.fidelity_sweep(tmp_path)
    r = script("fidelity.py", tmp_path / "index.h5", "-o", tmp_path / "out")
    assert r.returncode == 0, r.stderr
    md = (tmp_path / "out" / "fidelity.md").read_text().splitlines()
    assert len(md) == 4 + 3
    assert (tmp_path / "out" / "fidelity.png").stat().st_size > 10000
    with h5py.File(tmp_path / "runs/run-0002-00000002/animation.h5") as f:
        worst = f["animation/z_frame"][:].max()
    assert f"{worst:.4f}" in md[-1]
    assert md[-2].endswith("| 0.0125 |") and md[-1].endswith("| - |")  # schema 2's visible motion; schema 1 has none


def test_regenerate_all_redoes_every_figure_quickly(tmp_path):
    sweeps = tmp_path / "sweeps"
    for name in ("lambda_ablation", "animation_fidelity", "convergence"):
        (sweeps / name / "runs").mkdir(parents=True)
    fake_runs.lambda_sweep(sweeps / "lambda_ablation")
    fake_runs.fidelity_sweep(sweeps / "animation_fidelity")
    conv = sweeps / "convergence"
    fake_runs.make_run(conv / "runs/run-0000-00000000.h5", n=400, images=True)
    fake_runs.make_index(conv, [{"id": "run-0000-00000000", "point": {"strategy.candidates": 12}, "seed": 1,
                                 "status": "done", "file": "runs/run-0000-00000000.h5"}], name="convergence")
    r = script("regenerate_all.py", sweeps, "-o", tmp_path / "figures")
    assert r.returncode == 0, r.stderr
    for out in ("lambda_ablation/lambda_heatmaps.png", "animation_fidelity/fidelity.png", "convergence/convergence.png"):
        assert (tmp_path / "figures" / out).is_file(), out
    seconds = float(r.stdout.strip().splitlines()[-1].split(" in ")[1].split(" s")[0])
    assert seconds < 30


def lower_bound_lines(ax):
    return [l for l in ax.lines if str(l.get_label()).startswith("z_LB")]


def test_convergence_draws_z_lb_as_a_labelled_line(tmp_path):
    import convergence
    fake_runs.make_run(tmp_path / "run.h5", z_lower_bound=0.0625)
    with runfiles.open_run(str(tmp_path / "run.h5")) as f:
        fig = convergence.figure(f, references=2)
    ax = fig.axes[0]
    (line,) = lower_bound_lines(ax)
    assert list(line.get_ydata()) == [0.0625, 0.0625] and line.get_label().startswith("z_LB = 0.0625")
    assert "z_LB" in [t.get_text() for t in ax.texts]
    assert ax.get_ylim()[0] <= 0.0625
    assert any(l.get_text().startswith("z_LB = 0.0625") for l in ax.get_legend().get_texts())
    # Final z of the fake run: 0.5 exp(-59/20) + 0.06, over 0.0625.
    assert f"final z = {(0.5 * math.exp(-59 / 20) + 0.06) / 0.0625:.3f} z_LB" in ax.get_title()
    assert any(a.get_ylabel() == "z / z_LB" for a in ax.child_axes)
    convergence.plt.close(fig)


def test_convergence_of_a_file_without_z_lb_has_no_line(tmp_path):
    import convergence
    fake_runs.make_run(tmp_path / "old.h5", z_lower_bound=None)
    with runfiles.open_run(str(tmp_path / "old.h5")) as f:
        fig = convergence.figure(f, references=2)
    assert lower_bound_lines(fig.axes[0]) == [] and fig.axes[0].child_axes == []
    assert "z_LB" not in fig.axes[0].get_title()
    convergence.plt.close(fig)
    r = script("convergence.py", tmp_path / "old.h5", "-o", tmp_path / "old.png")
    assert r.returncode == 0 and (tmp_path / "old.png").stat().st_size > 10000, r.stderr


def test_convergence_draws_each_layers_own_z_lb(tmp_path):
    import convergence
    fake_runs.make_layered_run(tmp_path / "run.h5", bounds=(0.03, 0.09, None))
    with runfiles.open_run(str(tmp_path / "run.h5")) as f:
        figs = convergence.figures(f, references=2)
        assert [n for n, _ in figs] == ["layer0", "layer1", "layer2"]
        assert [[l.get_ydata()[0] for l in lower_bound_lines(fig.axes[0])] for _, fig in figs] == [[0.03], [0.09], []]
        for _, fig in figs:
            convergence.plt.close(fig)
    r = script("convergence.py", tmp_path / "run.h5", "-o", tmp_path / "c.png")
    assert r.returncode == 0, r.stderr
    assert all((tmp_path / f"c.layer{k}.png").is_file() for k in range(3))


def test_convergence_descent_is_early_hand_checked():
    import convergence
    import numpy as np
    assert convergence.descent_is_early(np.r_[1.0, np.full(99, 0.1)])  # all of it at iteration 1 of 100
    assert not convergence.descent_is_early(np.linspace(1.0, 0.0, 100))  # 90% at iteration 90
    assert not convergence.descent_is_early(np.full(500, 0.3))  # no descent
    assert not convergence.descent_is_early(np.r_[1.0, np.full(98, 0.1)])  # under 100 iterations
    # 90% of the drop from 1 to 0 is reached at iteration 9 of 100: early; at 10: not.
    assert convergence.descent_is_early(np.r_[np.linspace(1.0, 0.1, 10), np.full(90, 0.0)])
    assert not convergence.descent_is_early(np.r_[np.linspace(1.0, 0.1, 11), np.full(89, 0.0)])


def test_convergence_picks_log_spaced_references_on_a_log_axis():
    import convergence
    # 1, 10, 100 and 1000 iterations done: iterations 0, 9, 99 and 999.
    assert convergence.pick_log(list(range(1000)), 4, 1000) == [0, 9, 99, 999]
    assert convergence.pick_log([0, 10, 5000], 6, 5000) == [0, 1, 2]  # never more than there are
    assert convergence.pick_log([], 6, 100) == [] and convergence.pick_log([3], 0, 100) == []


def test_convergence_axis_is_logarithmic_where_the_descent_is_squeezed(tmp_path):
    import convergence
    # The fake z falls as exp(-i / 20): 90% of it by iteration 46, a tenth of 5000 but not of 200.
    fake_runs.make_run(tmp_path / "long.h5", n=5000)
    fake_runs.make_run(tmp_path / "short.h5", n=200)
    scales = {}
    for name, axis in (("long", "auto"), ("short", "auto"), ("long", "linear"), ("short", "log")):
        with runfiles.open_run(str(tmp_path / f"{name}.h5")) as f:
            fig = convergence.figure(f, references=2, x_axis=axis)
        scales[name, axis] = (fig.axes[0].get_xscale(), fig.axes[0].get_xlabel())
        convergence.plt.close(fig)
    assert scales["long", "auto"] == ("log", "iterations done (log scale)")
    assert scales["short", "auto"] == ("linear", "iteration")
    assert scales["long", "linear"][0] == "linear" and scales["short", "log"][0] == "log"
    r = script("convergence.py", tmp_path / "long.h5", "-o", tmp_path / "long.png", "--x-axis", "log")
    assert r.returncode == 0 and (tmp_path / "long.png").stat().st_size > 10000, r.stderr


def test_convergence_refuses_a_run_missing_a_dataset_and_an_unknown_image_format(tmp_path):
    fake_runs.make_run(tmp_path / "run.h5")
    refused(script("convergence.py", tmp_path / "run.h5", "-o", tmp_path / "c.xyz"), "unknown image format '.xyz'")
    with h5py.File(tmp_path / "run.h5", "r+") as f:
        del f["iterations/z_max"]
    refused(script("convergence.py", tmp_path / "run.h5", "-o", tmp_path / "c.png"), "/iterations/z_max: missing")
    assert not (tmp_path / "c.png").exists()


def lambda_rows(out):
    md = (out / "lambda_table.md").read_text().splitlines()
    rows = list(csv.DictReader(io.StringIO((out / "lambda_table.csv").read_text())))
    return md, {(r["strategy.lambda_cre"], r["strategy.lambda_del"]): r for r in rows}


def test_lambda_table_z_over_z_lb_hand_checked(tmp_path):
    import lambda_table
    fake_runs.lambda_sweep(tmp_path, z_lower_bound=0.05)
    r = script("lambda_table.py", tmp_path / "index.h5", "-o", tmp_path / "out")
    assert r.returncode == 0, r.stderr
    md, rows = lambda_rows(tmp_path / "out")
    # cre 0.1, del -0.3: z = 0.1 + 0.02 - 0.015 + 0.001 seed = 0.106, 0.107; / 0.05 = 2.12, 2.14.
    assert "| 0.1 | -0.3 | 2 | 0.1065 ± 0.0005 | 2.130 ± 0.010 |" in "\n".join(md)
    assert float(rows[("0.1", "-0.3")]["z_over_lb_mean"]) == pytest.approx(2.13, abs=1e-6)
    assert float(rows[("0.1", "-0.3")]["z_over_lb_std"]) == pytest.approx(0.01, abs=1e-6)
    # cre 0.3, del -0.1: z = 0.1 + 0.06 - 0.005 + 0.001 seed = 0.156, 0.157 -> 3.12, 3.14.
    assert float(rows[("0.3", "-0.1")]["z_over_lb_mean"]) == pytest.approx(3.13, abs=1e-6)
    assert "z_LB = 0.0500" in md[2] and "(z = 0.1065 ± 0.0005, 2.130 z_LB)" in md[4]
    _, index_rows = runfiles.open_index(str(tmp_path / "index.h5"))
    assert lambda_table.quality(lambda_table.table(index_rows))[0] == "z_over_lb_mean"


def test_lambda_table_over_guides_ranks_by_the_geometric_mean_ratio_hand_checked(tmp_path):
    # a.png (z_LB 0.05) prefers cre 0.1, b.png (z_LB 0.1) cre 0.3; seeds 1, 2 average to 1.5.
    guides = {"a.png": (0.05, lambda cre, dele, seed: 0.1 + 0.2 * cre + 0.05 * dele + 0.001 * seed),
              "b.png": (0.1, lambda cre, dele, seed: 0.3 - 0.5 * cre + 0.05 * dele + 0.001 * seed)}
    fake_runs.lambda_sweep(tmp_path, guides=guides)
    r = script("lambda_table.py", tmp_path / "index.h5", "-o", tmp_path / "out")
    assert r.returncode == 0, r.stderr
    md = (tmp_path / "out" / "lambda_table.md").read_text()
    # cre 0.3, del -0.3: a 0.1465 / 0.05 = 2.930, b 0.1365 / 0.1 = 1.365; geometric mean
    # sqrt(2.930 x 1.365) = 1.99986, worst 2.930. Second cre 0.3, del -0.1: sqrt(3.130 x 1.465) =
    # 2.1414. Third cre 0.1, del -0.3, the best on a alone: sqrt(2.130 x 2.365) = 2.2444.
    assert ("**Best over every guide (lowest geometric mean of z / z_LB):** lambda_cre=0.3 lambda_del=-0.3 "
            "(geometric mean 2.000, worst 2.930)") in md
    over = md.split("## Over every guide")[1].splitlines()
    assert over[6] == "| 0.3 | -0.3 | 2.930 | 1.365 | 2.000 | 2.930 |"
    assert over[7] == "| 0.3 | -0.1 | 3.130 | 1.465 | 2.141 | 3.130 |"
    assert over[8] == "| 0.1 | -0.3 | 2.130 | 2.365 | 2.244 | 2.365 |"
    assert "lambda_cre=0.3 lambda_del=-0.3" in r.stdout
    assert (tmp_path / "out" / "lambda_heatmaps.png").stat().st_size > 10000


def test_lambda_table_prefers_the_index_column_and_blanks_runs_without_z_lb(tmp_path):
    import lambda_table
    (tmp_path / "a").mkdir()
    fake_runs.lambda_sweep(tmp_path / "a", z_lower_bound=0.05, column=0.1)
    assert script("lambda_table.py", tmp_path / "a" / "index.h5").returncode == 0
    _, rows = lambda_rows(tmp_path / "a")
    assert float(rows[("0.1", "-0.3")]["z_over_lb_mean"]) == pytest.approx(1.065, abs=1e-6)  # 0.1065 / 0.1
    (tmp_path / "b").mkdir()
    fake_runs.lambda_sweep(tmp_path / "b", z_lower_bound=0.05, without=("run-0001-abcdef01",))
    assert script("lambda_table.py", tmp_path / "b" / "index.h5").returncode == 0
    md, rows = lambda_rows(tmp_path / "b")
    assert rows[("0.1", "-0.1")]["z_over_lb_mean"] == "" and rows[("0.1", "-0.1")]["z_over_lb_std"] == ""
    assert float(rows[("0.1", "-0.3")]["z_over_lb_mean"]) == pytest.approx(2.13, abs=1e-6)
    assert "| 0.1 | -0.1 | 2 | 0.1165 ± 0.0005 |  |" in "\n".join(md) and "z_LB =" not in md[2]
    _, index_rows = runfiles.open_index(str(tmp_path / "b" / "index.h5"))
    assert lambda_table.quality(lambda_table.table(index_rows))[0] == "z_mean"  # not every point has it
    (tmp_path / "c").mkdir()
    fake_runs.lambda_sweep(tmp_path / "c", z_lower_bound=None)  # files from before the attribute
    assert script("lambda_table.py", tmp_path / "c" / "index.h5").returncode == 0
    _, rows = lambda_rows(tmp_path / "c")
    assert all(r["z_over_lb_mean"] == "" for r in rows.values())


def test_fidelity_csv_is_real_csv(tmp_path):
    rows = fake_runs.fidelity_sweep(tmp_path)
    with h5py.File(tmp_path / "index.h5", "r+") as f:  # a grid value with a comma and a quote
        points = [json.dumps({"animation.group.range": [5, 6], "animation.group.beta": 'a,"b"'})] * len(rows)
        del f["summary/point"]
        f["summary"].create_dataset("point", data=points, dtype=h5py.string_dtype())
    assert script("fidelity.py", tmp_path / "index.h5", "-o", tmp_path / "out").returncode == 0
    table = list(csv.reader(io.StringIO((tmp_path / "out" / "fidelity.csv").read_text())))
    assert table[0] == ["animation.group.range", "animation.group.beta", "seed", "z_static", "z_mean", "z_worst",
                        "worst_frame", "motion"]
    assert len(table) == 4 and all(len(r) == 8 for r in table)
    assert [r[7] for r in table[1:]] == ["-", "0.012500", "-"]
    assert table[1][:3] == ["[5, 6]", 'a,"b"', "1"] and table[1][3] == "0.100000"


def test_an_output_that_cannot_be_written_is_one_line_and_exit_1(tmp_path):
    fake_runs.lambda_sweep(tmp_path)
    (tmp_path / "file").write_text("x")
    r = script("lambda_table.py", tmp_path / "index.h5", "-o", tmp_path / "file" / "out")
    assert r.returncode == 1, r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "file/out/lambda_table.csv: cannot write" in lines[0], r.stderr


def test_the_flicker_bound_is_read_where_animate_wrote_it(tmp_path):
    old, new = str(tmp_path / "a" / "animation.h5"), str(tmp_path / "b" / "animation.h5")
    fake_runs.make_animation(old, motion=0.01)  # schema 2: no flicker bound
    fake_runs.make_animation(new, motion=0.01)
    with h5py.File(new, "a") as f:
        f["animation"].attrs.update({"schema_version": 3, "z_flicker_bound": 0.0625})
    assert runfiles.flicker_bound(old) is None
    assert runfiles.flicker_bound(new) == 0.0625
