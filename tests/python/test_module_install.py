"""`cmake --install` puts the module where Debian's /usr/bin/python3 imports it from (into a
DESTDIR here, so the machine is untouched), and the installed copy imports and works: it finds
the lightplan-import installed with it, wherever the install was put."""
import os
import shutil
import subprocess
import sys

import pytest

from lightplan_support import ROOT, module

BOX = os.path.join(ROOT, "tests", "data", "shapes", "assimp", "OBJ", "box.obj")


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """(DESTDIR, the installed module's folder) of `DESTDIR=... cmake --install --component python`."""
    lp = module()
    build = os.path.dirname(os.path.dirname(os.path.abspath(lp.__file__)))
    destdir = tmp_path_factory.mktemp("destdir")
    r = subprocess.run(["cmake", "--install", build, "--component", "python"], capture_output=True, text=True,
                       env=dict(os.environ, DESTDIR=str(destdir)))
    assert r.returncode == 0, r.stderr
    found = [os.path.join(d, f) for d, _, fs in os.walk(destdir) for f in fs if f.startswith("lightplan.")]
    assert len(found) == 1, found
    return destdir, os.path.dirname(found[0])


def run_installed(site, code, cwd):
    env = dict(os.environ, PYTHONPATH=site)
    env.pop("LIGHTPLAN_IMPORT_HELPER", None)  # the rule under test, not the tests' override
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, cwd=cwd)


def test_cmake_install_puts_an_importable_module(installed):
    destdir, site = installed
    # The folder, less DESTDIR, is one the interpreter searches.
    assert site[len(str(destdir)):] in sys.path, (site, sys.path)
    code = "import lightplan; p = lightplan.Pattern(8, 8); print(lightplan.__file__, len(lightplan.render(p)))"
    out = run_installed(site, code, destdir)
    assert out.returncode == 0, out.stderr
    assert out.stdout.startswith(site), out.stdout


LOAD_BOX = f"import lightplan; print(len(lightplan.load_shapes([{BOX!r}])))"


def moved_install(installed, tmp_path):
    """(the copy's root, its module folder): the DESTDIR copied whole elsewhere."""
    destdir, site = installed
    moved = tmp_path / "moved"
    shutil.copytree(destdir, moved, symlinks=True)
    return moved, str(moved) + site[len(str(destdir)):]


def loads_box(site, cwd):
    out = run_installed(site, LOAD_BOX, cwd)
    assert out.returncode == 0, out.stderr
    assert out.stdout == "1\n"


def test_an_installed_module_reads_obj_through_its_own_importer(installed):
    # It looked in the bindir fixed at configure time (/usr/local/bin), never in the DESTDIR:
    # "cannot find lightplan-import".
    destdir, site = installed
    loads_box(site, destdir)


def test_a_moved_install_still_finds_its_importer(installed, tmp_path):
    loads_box(moved_install(installed, tmp_path)[1], tmp_path)


def test_an_absent_importer_is_one_line_naming_where_it_was_looked_for(installed, tmp_path):
    moved, site = moved_install(installed, tmp_path)
    helpers = [os.path.join(d, f) for d, _, fs in os.walk(moved) for f in fs if f == "lightplan-import"]
    assert len(helpers) == 1, helpers
    os.remove(helpers[0])
    code = f"import lightplan\ntry: lightplan.load_shapes([{BOX!r}])\nexcept Exception as e: print(type(e).__name__, e)"
    out = run_installed(site, code, tmp_path)
    assert out.returncode == 0, out.stderr
    assert out.stdout.count("\n") == 1, out.stdout
    assert "cannot find lightplan-import" in out.stdout, out.stdout
    assert os.path.dirname(helpers[0]) + " (" in out.stdout, out.stdout  # the folder it belongs in, last
