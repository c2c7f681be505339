"""`cmake --install` puts the module where Debian's /usr/bin/python3 imports it from (into a
DESTDIR here, so the machine is untouched), and the installed copy imports and works."""
import os
import subprocess
import sys

from lightplan_support import module


def test_cmake_install_puts_an_importable_module(tmp_path):
    lp = module()
    build = os.path.dirname(os.path.dirname(os.path.abspath(lp.__file__)))
    r = subprocess.run(["cmake", "--install", build, "--component", "python"], capture_output=True, text=True,
                       env=dict(os.environ, DESTDIR=str(tmp_path)))
    assert r.returncode == 0, r.stderr
    installed = [os.path.join(d, f) for d, _, fs in os.walk(tmp_path) for f in fs if f.startswith("lightplan.")]
    assert len(installed) == 1, installed
    site = os.path.dirname(installed[0])
    # The folder, less DESTDIR, is one the interpreter searches.
    assert site[len(str(tmp_path)):] in sys.path, (site, sys.path)
    code = "import lightplan; p = lightplan.Pattern(8, 8); print(lightplan.__file__, len(lightplan.render(p)))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=dict(os.environ, PYTHONPATH=site),
                         cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    assert out.stdout.startswith(site), out.stdout
