"""The studio in a real browser: Debian's headless Chromium driven by Selenium.

Opens the page, picks the bundled guide, starts a run; z falls on the page; pause, and z and the
iteration stay frozen for 2 s; resume; stop, and the run file is valid and readable by analysis/;
a bad option shows its reader's message beside the field; the animation preview plays; the runs
list shows the run. A screenshot of each step goes to OUT (the first argument).

    /usr/bin/python3 tests/studio/browser_test.py OUT [LIGHTPLAN]
"""
import json
import os
import subprocess
import sys
import tempfile
import time
import urllib.request

from selenium.webdriver.common.by import By
from selenium.webdriver.support.ui import Select

sys.path.insert(0, os.path.dirname(__file__))
from headless_browser import browser  # noqa: E402
from studio_process import Studio, make_workspace, wait_until  # noqa: E402

SOURCE = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


def job_rows(url, job):
    """Every row of a job's curve, as the studio keeps it (api_jobs.cpp point_json)."""
    with urllib.request.urlopen(f"{url}api/jobs/{job}?since=-2", timeout=10) as r:
        return json.load(r)["points"]


def main():
    out = os.path.abspath(sys.argv[1])
    binary = os.path.abspath(sys.argv[2] if len(sys.argv) > 2 else os.path.join(SOURCE, "build/release/lightplan"))
    os.makedirs(out, exist_ok=True)
    ws = make_workspace(SOURCE, os.path.join(out, "workspace"))
    studio = Studio(binary, ws, os.path.join(out, "studio.log"))
    profile = tempfile.mkdtemp(prefix="lightplan-chromium-")
    d = browser(profile)
    step = [0]

    def shot(name):
        step[0] += 1
        d.save_screenshot(os.path.join(out, f"{step[0]:02d}-{name}.png"))

    def text(id_):
        return d.find_element(By.ID, id_).text

    def tab(name):
        d.find_element(By.CSS_SELECTOR, f'.tab[data-tab="{name}"]').click()

    def option(pointer):
        return d.find_element(By.CSS_SELECTOR, f'[data-pointer="{pointer}"]')

    def set_value(el, value):
        el.clear()
        el.send_keys(value)
        d.execute_script("arguments[0].dispatchEvent(new Event('change'))", el)

    try:
        d.get(studio.url)
        wait_until(lambda: d.find_elements(By.CSS_SELECTOR, '#guide-select option[value="guides/strokes.png"]'), 20,
                   "the bundled guide in the list")
        Select(d.find_element(By.ID, "guide-select")).select_by_value("guides/strokes.png")
        wait_until(lambda: "z_LB" in text("guide-info"), 20, "the guide and its z_LB")
        set_value(option("/stop/max_seconds"), "0")
        option("/stop/converge").click()  # off: the run must still be going when it is paused and stopped
        set_value(option("/threads"), "2")
        extra = d.find_element(By.ID, "extra-config")
        extra.clear()
        extra.send_keys('{"size": [192, 144], "track": {"preview": false}}')
        try:
            wait_until(lambda: "config ok" in text("config-status"), 20, "the config checked")
        except AssertionError as e:  # the page's own words say why
            raise AssertionError(f"{e}; the page says: {text('config-status')!r}") from None
        shot("setup")

        tab("optimize")
        d.find_element(By.ID, "start").click()
        # The baseline is the job's own first row, the starting pattern (iteration -1): the first z
        # the page shows can already be the plateau on a fast machine, or after a slow attach.
        job = wait_until(lambda: d.find_element(By.ID, "job-select").get_attribute("value"), 20, "the job's id on the page")
        start = job_rows(studio.url, job)[0]
        assert start[0] == -1, f"the job's first row is iteration {start[0]}, not the starting pattern"
        z0 = start[2]
        wait_until(lambda: text("iteration") not in ("", "-") and float(text("z-value")) < z0, 30,
                   f"z below the starting pattern's {z0}")
        wait_until(lambda: d.execute_script("return document.getElementById('reference').naturalWidth") > 0, 20,
                   "the reference drawn")
        shot("running")
        print(f"z fell from {z0} to {text('z-value')} by iteration {text('iteration')}")

        d.find_element(By.ID, "pause").click()
        wait_until(lambda: "paused" in text("state"), 10, "paused")
        time.sleep(0.3)  # the last event of the iteration in flight
        frozen = (text("iteration"), text("z-value"))
        time.sleep(2.0)
        assert (text("iteration"), text("z-value")) == frozen, f"moved while paused: {frozen} -> {text('iteration')}"
        shot("paused")
        print(f"paused at iteration {frozen[0]}, z {frozen[1]}: unchanged for 2 s")

        d.find_element(By.ID, "resume").click()
        wait_until(lambda: text("iteration") != frozen[0], 20, "iterations after resume")
        shot("resumed")
        d.find_element(By.ID, "stop").click()
        try:
            wait_until(lambda: text("state").startswith("stopped"), 30, "stopped")
        except AssertionError as e:
            raise AssertionError(f"{e}; the page's state: {text('state')!r}") from None
        shot("stopped")
        run = os.path.join(ws, "runs/studio.h5")
        subprocess.run(["/usr/bin/python3", os.path.join(SOURCE, "analysis/convergence.py"), run, "-o",
                        os.path.join(out, "convergence.png")], check=True)
        status = subprocess.run(["/usr/bin/python3", "-c",
                                 "import sys; sys.path.insert(0, sys.argv[1]); import runfiles\n"
                                 "with runfiles.open_run(sys.argv[2]) as f: print(runfiles.text(f.attrs['status']))",
                                 os.path.join(SOURCE, "analysis"), run], check=True, capture_output=True, text=True)
        assert status.stdout.strip() == "stopped", status.stdout
        print("run file: status stopped, convergence plot drawn by analysis/convergence.py")

        tab("setup")
        set_value(option("/stop/max_seconds"), "-1")
        err = '.error[data-for="/stop/max_seconds"]'
        wait_until(lambda: "max_seconds" in d.find_element(By.CSS_SELECTOR, err).text, 10, "the bad option's message")
        print("bad option:", d.find_element(By.CSS_SELECTOR, err).text)
        shot("bad-option")
        set_value(option("/stop/max_seconds"), "0")
        wait_until(lambda: "config ok" in text("config-status"), 10, "the config fixed")

        tab("animate")
        wait_until(lambda: d.find_elements(By.CSS_SELECTOR, '#anim-run option[value="runs/studio.h5"]'), 10, "the run")
        Select(d.find_element(By.ID, "anim-run")).select_by_value("runs/studio.h5")
        set_value(d.find_element(By.ID, "anim-frames"), "24")
        d.find_element(By.ID, "preview-start").click()
        # 24 frames take ~3 s idle; a loaded CI machine has taken over 60. Rendered means the page
        # knows all 24: it says "24 frames at ..." when the job ends, and "frame 1 / 24 at ..." once the
        # first frame's image has loaded, which on an idle machine can come after the end.
        try:
            wait_until(lambda: text("frame-info").startswith("24 frames") or " / 24 at " in text("frame-info"), 150,
                       "the preview rendered")
        except AssertionError as e:
            raise AssertionError(f"{e}; the page shows {text('frame-info')!r}, error {text('anim-error')!r}") from None
        d.find_element(By.ID, "play").click()
        seen = set()
        end = time.time() + 3
        while time.time() < end:
            seen.add(d.find_element(By.ID, "scrub").get_attribute("value"))
            time.sleep(0.05)
        assert len(seen) >= 5, f"the preview did not play: frames seen {sorted(seen)}"
        shot("preview")
        print(f"preview played through {len(seen)} frames in 3 s")

        tab("runs")
        wait_until(lambda: "runs/studio.h5" in text("runs-table"), 10, "the run in the list")
        row = d.find_element(By.XPATH, "//table[@id='runs-table']//td[text()='runs/studio.h5']")
        assert "stopped" in row.find_element(By.XPATH, "..").text
        row.click()
        d.find_element(By.CSS_SELECTOR, '#runs-table input[value="runs/studio.h5"]').click()
        d.find_element(By.ID, "overlay").click()
        wait_until(lambda: "runs/studio.h5" in text("overlay-chart"), 10, "the overlay")
        wait_until(lambda: d.execute_script("return document.getElementById('detail-pattern').naturalWidth") > 0, 20,
                   "the final pattern")
        shot("runs")
        print("runs list shows runs/studio.h5 (stopped); overlay and final pattern drawn")
    finally:
        d.quit()
        code = studio.stop()
    assert code == 0, f"the studio exited {code} after Ctrl-C"
    print(f"browser test passed; screenshots in {out}")


if __name__ == "__main__":
    main()
