"""What every analysis script shares besides reading: its errors (BadInput: exit 2, OutputError:
exit 1, each one line on stderr, by run_main), the command line of the index readers, and outputs
written atomically (a temporary, then a rename; nothing half-written is left). runfiles.py
re-exports each of these names.
"""
import argparse
import csv
import io
import os
import sys

import hdf5_guard


class BadInput(hdf5_guard.Refused):
    pass


class OutputError(Exception):
    pass


def index_command_line(doc):
    """The command line of the scripts that read a sweep's index: INDEX.h5 [-o OUTDIR], with
    `doc` (the script's docstring) as its help. Returns (index, outdir); OUTDIR defaults to the
    index's folder."""
    ap = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("index")
    ap.add_argument("-o", "--outdir")
    a = ap.parse_args()
    return a.index, a.outdir or os.path.dirname(os.path.abspath(a.index))


def run_main(fn):
    try:
        fn()
    except BadInput as e:
        print(f"{os.path.basename(sys.argv[0])}: error: {e}", file=sys.stderr)
        sys.exit(2)
    except OutputError as e:
        print(f"{os.path.basename(sys.argv[0])}: error: {e}", file=sys.stderr)
        sys.exit(1)


def _write_atomic(path, write):
    """write(tmp) then rename onto path; any failure is an OutputError naming path, and no
    temporary is left behind."""
    tmp = path + ".tmp" + os.path.splitext(path)[1]
    try:
        os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
        write(tmp)
        os.replace(tmp, path)
    except OSError as e:
        if os.path.isfile(tmp):
            os.remove(tmp)
        raise OutputError(f"{path}: cannot write ({e.strerror or e})") from None


def save_figure(fig, path):
    ext = os.path.splitext(path)[1][1:].lower()
    if ext and ext not in fig.canvas.get_supported_filetypes():
        raise BadInput(f"{path}: unknown image format '.{ext}' (png, pdf, svg, ...)")
    _write_atomic(path, lambda tmp: fig.savefig(tmp, dpi=110, format=ext or "png"))


def write_text_atomic(path, body):
    def write(tmp):
        with open(tmp, "w") as out:
            out.write(body)
    _write_atomic(path, write)


def write_csv_atomic(path, header, rows):
    """A CSV file by the csv module: the header, then one line per row (None as an empty cell)."""
    buf = io.StringIO()
    w = csv.writer(buf)
    w.writerow(header)
    w.writerows([["" if v is None else v for v in row] for row in rows])
    write_text_atomic(path, buf.getvalue())
