"""The studio page as a person uses it, in Debian's headless Chromium (issue 29 items 21-23,
issue 27 item 6). Steps, each a function below:

- text stays text: a guide and run files named like HTML show their names and errors as text and
  run nothing;
- the animation preview draws the whole frame of a landscape, a square and a portrait run: the
  canvas against the frame's PNG (size and pixels);
- a reload during a run reattaches: the page says which job it shows, running and paused, with
  the job's curve rows, its reference and buttons, follows it live after resume (a zoom holds
  as rows arrive), and stops it; a paused render is shown again on its tab;
- the curve chart (uPlot): x as iteration or wall time, linear or log, y as z or z / reference, the
  cursor's readout and a drag zoom; the runs overlay holds each run's rows.

Nothing waits on the optimizer's speed: the page's run has no time or convergence limit and is
compared while paused or stopped; the preview's runs are made by the CLI before the page opens.

    /usr/bin/python3 tests/studio/page_test.py OUT [LIGHTPLAN]
"""
import io
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
import urllib.parse
import urllib.request

import matplotlib.image
from selenium.webdriver.common.action_chains import ActionChains
from selenium.webdriver.common.by import By
from selenium.webdriver.support.ui import Select

sys.path.insert(0, os.path.dirname(__file__))
from headless_browser import browser, script_errors  # noqa: E402
from studio_process import Studio, make_workspace, wait_until  # noqa: E402

SOURCE = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
HOSTILE = "<img src=x onerror=window.lp_ran=1>"
BROKEN = "<img src=y onerror=window.lp_ran=2>"
# The same width each time: the player once resized its canvas only when the width changed.
SHAPES = [("landscape", 96, 54), ("square", 96, 96), ("portrait", 96, 144)]


def get_json(url):
    with urllib.request.urlopen(url, timeout=10) as r:
        return json.load(r)


def get_bytes(url):
    with urllib.request.urlopen(url, timeout=10) as r:
        return r.read()


def start_runs(binary, ws):
    """A tiny run per shape, by the CLI (while the browser starts); a guide named like HTML."""
    shutil.copy(os.path.join(ws, "guides/strokes.png"), os.path.join(ws, f"guides/{HOSTILE}.png"))
    return [subprocess.Popen([binary, "optimize", "--guide", "guides/strokes.png", "--size", f"{w}x{h}",
                              "--set", "guide.aspect=stretch", "--max-iterations", "20", "--threads", "1", "--quiet",
                              "-o", f"runs/{name}.h5"], cwd=ws, stdout=subprocess.DEVNULL)
            for name, w, h in SHAPES]


def finish_runs(procs, ws):
    """The runs done; a copy of one named like HTML, and a damaged one."""
    for p in procs:
        assert p.wait(timeout=120) == 0, f"lightplan optimize exited {p.returncode}"
    shutil.copy(os.path.join(ws, "runs/landscape.h5"), os.path.join(ws, f"runs/{HOSTILE}.h5"))
    with open(os.path.join(ws, "runs/landscape.h5"), "rb") as f, open(os.path.join(ws, f"runs/{BROKEN}.h5"), "wb") as g:
        g.write(f.read(3000))


class Page:
    """The page in the browser, with the few moves a person makes."""

    def __init__(self, d, url):
        self.d, self.url = d, url

    def text(self, id_):
        return self.d.find_element(By.ID, id_).text

    def tab(self, name):
        self.d.find_element(By.CSS_SELECTOR, f'.tab[data-tab="{name}"]').click()

    def pick(self, id_, value):
        css = f'#{id_} option[value="{value}"]'
        wait_until(lambda: self.d.find_elements(By.CSS_SELECTOR, css), 20, f"{value} in #{id_}")
        Select(self.d.find_element(By.ID, id_)).select_by_value(value)

    def set_value(self, el, value):
        el.clear()
        el.send_keys(value)
        self.d.execute_script("arguments[0].dispatchEvent(new Event('change'))", el)

    def option(self, pointer):
        return self.d.find_element(By.CSS_SELECTOR, f'[data-pointer="{pointer}"]')

    def chart(self, id_):
        """What the uPlot chart in #id_ holds: its columns and x scale."""
        return self.d.execute_script(
            "const u = document.getElementById(arguments[0]).chart;"
            "return u ? {data: u.data, distr: u.scales.x.distr, min: u.scales.x.min, max: u.scales.x.max,"
            " labels: u.series.map((s) => s.label)} : null", id_)

    def injected(self):
        return self.d.execute_script("return [window.lp_ran === undefined ? null : window.lp_ran,"
                                     " document.querySelectorAll('img[src=x], img[src=y]').length]")


def check_text_stays_text(p):
    guide = f"guides/{HOSTILE}.png"
    p.pick("guide-select", guide)
    wait_until(lambda: "z_LB" in p.text("guide-info"), 20, "the HTML-named guide loaded")
    assert guide in p.text("guide-info"), p.text("guide-info")
    p.tab("runs")
    for name in (HOSTILE, BROKEN):
        css = f'#runs-table input[value="runs/{name}.h5"]'
        wait_until(lambda: p.d.find_elements(By.CSS_SELECTOR, css), 10, f"runs/{name}.h5 listed")
        p.d.find_element(By.CSS_SELECTOR, css).click()
    p.d.find_element(By.ID, "overlay").click()
    wait_until(lambda: p.d.execute_script("return document.getElementById('overlay-legend').childNodes.length"), 10,
               "the damaged run's error")
    assert p.injected() == [None, 0], f"a file name ran as HTML: {p.injected()}"
    assert f"runs/{BROKEN}.h5: cannot be opened as HDF5" in p.text("overlay-legend"), p.text("overlay-legend")
    assert f"runs/{HOSTILE}.h5" in p.text("overlay-chart"), p.text("overlay-chart")
    for box in p.d.find_elements(By.CSS_SELECTOR, "#runs-table input:checked"):
        box.click()
    p.tab("setup")  # the HTML-named guide stays picked: the runs below name it in their configs
    print("HTML in file names shows as text: guide, runs table, overlay legend and error; nothing ran")


def newest_job(url, kind):
    jobs = [j for j in get_json(url + "api/jobs")["jobs"] if j["kind"] == kind]
    return max(jobs, key=lambda j: int(j["id"]))["id"] if jobs else None


def canvas_pixels(p, points):
    return p.d.execute_script(
        "const c = document.getElementById('player'), g = c.getContext('2d');"
        "return [c.width, c.height, arguments[0].map(([x, y]) => Array.from(g.getImageData(x, y, 1, 1).data.slice(0, 3)))]",
        points)


def check_preview_frames(p):
    Select(p.d.find_element(By.ID, "guide-aspect")).select_by_visible_text("stretch")  # the guide fits each run's shape
    p.tab("animate")
    p.set_value(p.d.find_element(By.ID, "anim-frames"), "3")
    for name, w, h in SHAPES:
        before = newest_job(p.url, "preview")
        p.pick("anim-run", f"runs/{name}.h5")
        p.d.find_element(By.ID, "preview-start").click()
        job = wait_until(lambda: newest_job(p.url, "preview") != before and newest_job(p.url, "preview"), 20,
                         f"the preview job (the page says {p.text('anim-error')!r})")
        shown = lambda: p.d.execute_script("return document.getElementById('player').dataset.shown")  # noqa: E731
        try:
            wait_until(lambda: shown() == f"{job}:0", 60, f"{name}: job {job}'s first frame drawn")
        except AssertionError as e:
            raise AssertionError(f"{e}; the page shows {p.text('frame-info')!r}, error {p.text('anim-error')!r}") from None
        png = (matplotlib.image.imread(io.BytesIO(get_bytes(f"{p.url}api/jobs/{job}/frames/0.png")), format="png") * 255).round()
        assert png.shape[:2] == (h, w), f"{name}: the frame is {png.shape[1]}x{png.shape[0]}, the run {w}x{h}"
        grey = png[:, :, :3].sum(axis=2)
        points = [(0, 0), (w - 1, h - 1), (w // 2, h // 2)]
        for y0, x0 in ((3 * h // 4, 0), (0, 3 * w // 4)):  # the brightest pixel of the bottom and the right quarter
            part = grey[y0:, x0:]
            y, x = divmod(int(part.argmax()), part.shape[1])
            points.append((x0 + x, y0 + y))
        cw, ch, got = canvas_pixels(p, points)
        assert (cw, ch) == (w, h), f"{name}: the player's canvas is {cw}x{ch}, the frame {w}x{h}"
        for (x, y), rgb in zip(points, got):
            want = [int(v) for v in png[y, x, :3]]
            assert max(abs(a - b) for a, b in zip(rgb, want)) <= 2, f"{name}: pixel ({x}, {y}) drawn {rgb}, the frame's {want}"
        print(f"preview {name} {w}x{h}: canvas {cw}x{ch}, {len(points)} pixels as the frame's PNG")
    p.d.save_screenshot(os.path.join(OUT, "preview-portrait.png"))


def start_paused_render(p):
    """A render paused at once (far more frames than it gets through), for the reload to find."""
    p.pick("anim-run", "runs/square.h5")
    p.set_value(p.d.find_element(By.ID, "anim-frames"), "100000")
    p.d.find_element(By.ID, "render-start").click()
    wait_until(lambda: p.d.find_element(By.ID, "render-pause").is_enabled(), 20, f"the render ({p.text('render-status')!r})")
    p.d.find_element(By.ID, "render-pause").click()
    wait_until(lambda: "running (paused)" in p.text("render-status"), 10, "the render paused")
    return newest_job(p.url, "animate")


def check_render_shown(p, job):
    """After the reload: the render on the Animate tab, paused, with its buttons; then stopped."""
    p.tab("animate")
    wait_until(lambda: "running (paused)" in p.text("render-status"), 20, "the reloaded page showing the render")
    assert p.text("render-status").startswith(f"job {job}, renders/frames: running (paused)"), p.text("render-status")
    buttons = {b: p.d.find_element(By.ID, "render-" + b).is_enabled() for b in ("pause", "resume", "stop")}
    assert buttons == {"pause": False, "resume": True, "stop": True}, buttons
    p.d.find_element(By.ID, "render-stop").click()
    wait_until(lambda: "stopped" in p.text("render-status"), 30, f"the render stopped ({p.text('render-status')!r})")
    p.tab("optimize")
    print(f"and the render, job {job}, shown paused, then stopped")


def check_reload_reattaches(p):
    render = start_paused_render(p)
    p.tab("setup")
    p.set_value(p.option("/stop/max_seconds"), "0")
    p.option("/stop/converge").click()  # off: the run goes on until it is stopped
    p.set_value(p.option("/threads"), "1")
    extra = p.d.find_element(By.ID, "extra-config")
    extra.clear()
    extra.send_keys('{"size": [96, 72], "track": {"preview": false}}')
    wait_until(lambda: "config ok" in p.text("config-status"), 20, f"the config checked ({p.text('config-status')!r})")
    p.tab("optimize")
    p.d.find_element(By.ID, "start").click()
    job = wait_until(lambda: p.d.find_element(By.ID, "job-select").get_attribute("value"), 20, "the job on the page")
    wait_until(lambda: p.text("iteration") not in ("", "-"), 30, "iterations")
    p.d.find_element(By.ID, "pause").click()
    wait_until(lambda: "paused" in p.text("state"), 10, "paused")
    rows = settled_rows(p.url, job)

    p.d.refresh()
    wait_until(lambda: p.text("state") == "running (paused)", 20, f"the reloaded page showing the run ({p.text('state')!r})")
    assert p.d.find_element(By.ID, "tab-optimize").is_displayed(), "the reloaded page is not on the Optimize tab"
    label = Select(p.d.find_element(By.ID, "job-select")).first_selected_option.text
    assert label.startswith(f"job {job}: runs/studio.h5 (running"), label
    buttons = {b: p.d.find_element(By.ID, b).is_enabled() for b in ("start", "pause", "resume", "stop")}
    assert buttons == {"start": False, "pause": False, "resume": True, "stop": True}, buttons
    want = [r for r in rows if r[0] >= 0]
    wait_until(lambda: p.chart("curve") and len(p.chart("curve")["data"][0]) == len(want), 10, f"{len(want)} rows on the chart")
    c = p.chart("curve")["data"]
    assert c[0] == [r[0] for r in want] and c[1] == [r[2] for r in want], "the chart's rows are not the job's"
    wait_until(lambda: p.d.execute_script("return document.getElementById('reference').naturalWidth") > 0, 20, "the reference")
    p.d.save_screenshot(os.path.join(OUT, "reloaded.png"))
    print(f"reloaded: job {job} shown running (paused) at iteration {p.text('iteration')}, {len(want)} rows charted")
    check_render_shown(p, render)

    frozen = p.text("iteration")
    zoomed = drag_zoom(p, "curve")
    p.d.find_element(By.ID, "resume").click()
    wait_until(lambda: p.text("iteration") != frozen, 20, "iterations after resume")
    wait_until(lambda: p.chart("curve")["data"][0][-1] > int(frozen) + 1, 20, "new rows on the chart")
    held = p.chart("curve")
    assert (held["min"], held["max"]) == zoomed, f"the zoom {zoomed} moved to {(held['min'], held['max'])} as rows arrived"
    p.d.find_element(By.ID, "stop").click()
    wait_until(lambda: p.text("state").startswith("stopped"), 30, f"stopped ({p.text('state')!r})")
    final = [r for r in settled_rows(p.url, job) if r[0] >= 0]
    c = p.chart("curve")["data"]
    assert [c[0][-1], c[1][-1]] == [final[-1][0], final[-1][2]], f"the chart ends at {c[0][-1]}, the job at {final[-1][0]}"
    # The job's answer is thinned to 2,000 rows; the run file has them all.
    every = get_json(f"{p.url}api/runs/curve?path=runs/studio.h5&max_points=100000")
    assert every["rows"] < 100000, every["rows"]
    by_iteration = {x: (z, w) for x, z, w in zip(every["iteration"], every["z_reference"], every["wall_s"])}
    assert all(by_iteration[x][0] == z for x, z in zip(c[0], c[1])), "a charted row is not the run's"
    print(f"resumed live to iteration {final[-1][0]}, stopped; the chart's {len(c[0])} rows are the run's")
    return job, by_iteration


def settled_rows(url, job):
    """The job's rows once the iteration in flight when it was paused or stopped has been recorded."""
    last = None
    for _ in range(50):
        rows = get_json(f"{url}api/jobs/{job}?since=-2")["points"]
        if rows == last:
            return rows
        last = rows
        time.sleep(0.2)
    raise AssertionError(f"job {job}'s rows kept changing")


def check_chart_views(p, job, rows):
    state = get_json(f"{p.url}api/jobs/{job}")
    lb = state["z_lb"][0]
    iterations = p.chart("curve")["data"][0]
    p.pick("curve-x", "wall_s")
    # The live chart's wall time against the run file's, which stores it to 2^-20 s (schema 4).
    wait_until(lambda: approx(p.chart("curve")["data"][0], [rows[i][1] for i in iterations], 2.0 ** -20), 10,
               "x as the rows' wall time")
    p.pick("curve-y", "ratio")
    wait_until(lambda: approx(p.chart("curve")["data"][1], [rows[i][0] / lb for i in iterations]), 10, "y as z / reference")
    p.pick("curve-xscale", "log")
    wait_until(lambda: p.chart("curve")["distr"] == 3, 10, "a log x axis")
    assert all(x > 0 for x in p.chart("curve")["data"][0])
    p.pick("curve-x", "iteration")
    p.pick("curve-xscale", "linear")
    over = p.d.find_element(By.CSS_SELECTOR, "#curve .u-over")
    width = over.size["width"]
    ActionChains(p.d).move_to_element_with_offset(over, width // 8, 0).perform()
    value = lambda: p.d.find_element(By.CSS_SELECTOR, "#curve .u-legend .u-series:nth-child(2) .u-value").text  # noqa: E731
    wait_until(lambda: value() not in ("", "-", "--"), 10, "the cursor's readout")
    idx = p.d.execute_script("return document.getElementById('curve').chart.cursor.idx")
    x = p.chart("curve")["data"][0][idx]
    assert abs(float(value()) - rows[x][0] / lb) <= 1e-5 * rows[x][0] / lb, f"readout {value()} at iteration {x}"
    whole = p.chart("curve")
    drag_zoom(p, "curve")
    assert p.chart("curve")["max"] - p.chart("curve")["min"] < 0.6 * (whole["max"] - whole["min"]), "not zoomed in"
    ActionChains(p.d).double_click(over).perform()
    wait_until(lambda: p.chart("curve")["max"] - p.chart("curve")["min"] >= 0.99 * (whole["max"] - whole["min"]), 10, "zoomed out")
    print(f"chart: wall time, z / {state['z_lb_label'][0]}, log x, readout {value()} at iteration {x}, zoom in and out")


def drag_zoom(p, chart_id):
    """Drags across the middle quarter of the chart, as a person zooms in; returns the x range."""
    over = p.d.find_element(By.CSS_SELECTOR, f"#{chart_id} .u-over")
    before = p.chart(chart_id)
    width = over.size["width"]
    ActionChains(p.d).move_to_element_with_offset(over, -width // 4, 0).click_and_hold() \
        .move_by_offset(width // 4, 0).release().perform()
    narrower = lambda: p.chart(chart_id)["max"] - p.chart(chart_id)["min"] < 0.6 * (before["max"] - before["min"])  # noqa: E731
    wait_until(narrower, 10, "zoomed in")
    after = p.chart(chart_id)
    return after["min"], after["max"]


def approx(a, b, tolerance=1e-12):
    return len(a) == len(b) and all(abs(x - y) <= tolerance * max(1.0, abs(y)) for x, y in zip(a, b))


def check_overlay(p):
    p.tab("runs")
    paths = ["runs/studio.h5", "runs/square.h5"]
    for path in paths:
        css = f'#runs-table input[value="{path}"]'
        wait_until(lambda: p.d.find_elements(By.CSS_SELECTOR, css), 10, f"{path} listed")
        p.d.find_element(By.CSS_SELECTOR, css).click()
    p.d.find_element(By.ID, "overlay").click()
    labels = lambda: p.chart("overlay-chart") and p.chart("overlay-chart")["labels"]  # noqa: E731
    wait_until(lambda: labels() and sorted(labels()[1:3]) == sorted(paths), 10, f"both runs overlaid ({labels()})")
    chart = p.chart("overlay-chart")
    for path in paths:
        k = chart["labels"].index(path)
        curve = get_json(f"{p.url}api/runs/curve?" + urllib.parse.urlencode({"path": path, "max_points": 2000}))
        drawn = {x: z for x, z in zip(chart["data"][0], chart["data"][k]) if z is not None}
        assert drawn == dict(zip(curve["iteration"], curve["z_reference"])), f"{path}: the overlay is not the run's curve"
    p.d.save_screenshot(os.path.join(OUT, "overlay.png"))
    print(f"overlay: {', '.join(paths)}, each with its run file's rows")


def timed(what, since):
    now = time.time()
    print(f"  ({what}: {now - since:.1f} s)")
    return now


def main():
    global OUT
    OUT = os.path.abspath(sys.argv[1])
    binary = os.path.abspath(sys.argv[2] if len(sys.argv) > 2 else os.path.join(SOURCE, "build/release/lightplan"))
    os.makedirs(OUT, exist_ok=True)
    started = time.time()
    ws = make_workspace(SOURCE, os.path.join(OUT, "workspace"))
    runs = start_runs(binary, ws)
    studio = Studio(binary, ws, os.path.join(OUT, "studio.log"))
    profile = tempfile.mkdtemp(prefix="lightplan-chromium-")
    d = browser(profile)
    try:
        p = Page(d, studio.url)
        d.get(studio.url)
        wait_until(lambda: "guides/strokes.png" in p.text("guide-info"), 20, "the page loaded with the bundled guide")
        finish_runs(runs, ws)
        timed("runs made, page loaded", started)
        t = time.time()
        check_text_stays_text(p)
        t = timed("text", t)
        check_preview_frames(p)
        t = timed("preview", t)
        job, rows = check_reload_reattaches(p)
        t = timed("reload", t)
        check_chart_views(p, job, rows)
        t = timed("chart", t)
        check_overlay(p)
        timed("overlay", t)
        assert p.injected() == [None, 0], f"a file name ran as HTML: {p.injected()}"
        errors = script_errors(d)
        assert not errors, "the page's script failed:\n" + "\n".join(errors)
    except Exception:
        d.save_screenshot(os.path.join(OUT, "failed.png"))
        raise
    finally:
        d.quit()
        shutil.rmtree(profile, ignore_errors=True)
        code = studio.stop()
    assert code == 0, f"the studio exited {code} after Ctrl-C"
    print(f"page test passed in {time.time() - started:.1f} s; screenshots in {OUT}")


OUT = None
if __name__ == "__main__":
    main()
