"""One gnuplot plot per swept figure: the figure against one swept parameter, a line for each setting of
the others. gnuplot starts as the program's plots start it (scenes/render/process.hpp): without a shell,
`gnuplot -c SCRIPT PNG TABLE BLOCKS XLABEL YLABEL`, every path and title an argument or a data cell,
never gnuplot syntax."""
import os
import re
import shutil
import subprocess
import sys

from graspsim.sweep_grid import is_number

# The script plots ARG2's data blocks 0 .. ARG3-1, each titled by its header line's second cell.
SCRIPT = """# graspsim sweep: gnuplot -c figure.gp OUTPUT.png figure.dat BLOCKS XLABEL YLABEL
set terminal pngcairo size 900,600
set output ARG1
set grid
set key top left noenhanced box opaque
set xlabel ARG4 noenhanced
set ylabel ARG5 noenhanced
set title ARG5 . ' against ' . ARG4 noenhanced
set datafile missing 'nan'
n = int(ARG3)
plot for [i=0:n-1] ARG2 index i using 1:2 with linespoints title columnheader(2)
"""

# columns of a result that are not figures of the run
_NOT_FIGURES = {"task", "wall_s", "passed", "state_hash", "error"}


def figure_columns(df, pointers):
    """The result columns that are numbers and differ between rows: the swept figures."""
    out = []
    for c in df.columns:
        if c in _NOT_FIGURES or c in pointers or c.endswith(".passed"):
            continue
        col = df[c]
        if col.dtype.kind not in "fiu" or col.dtype == bool:
            continue
        if col.dropna().nunique() > 1:
            out.append(c)
    return out


def _safe_name(column):
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", column).strip("._") or "figure"


def _cell_text(value):
    # a title in a data file's header: quoted, so no quote or line break of its own
    return '"' + re.sub(r'["\n\r\\]', "_", str(value)) + '"'


def plot_table(df, x, figure, others):
    """The data file: a block per setting of the other pointers (two blank lines between), the rows by x."""
    blocks = []
    by = others[0] if len(others) == 1 else others  # one pointer: its value is the key (not a 1-tuple)
    groups = df.groupby(by, sort=True, dropna=False) if others else [((), df)]
    for key, part in groups:
        key = key if isinstance(key, tuple) else (key,)
        title = ", ".join(f"{p} = {v}" for p, v in zip(others, key)) or figure
        lines = [f"{_cell_text(x)} {_cell_text(title)}"]
        for xv, yv in sorted(zip(part[x], part[figure]), key=lambda r: r[0]):
            lines.append(f"{float(xv)!r} {float(yv)!r}" if is_number(yv) else f"{float(xv)!r} nan")
        blocks.append("\n".join(lines))
    return "\n\n\n".join(blocks) + "\n", len(blocks)


def make_plots(df, pointers, out_dir, x=None, figures=None, log=sys.stderr):
    """DIR/plots/<figure>.png (with .dat and .gp beside it) for each swept figure; the PNG paths made.
    Without gnuplot the tables are written and it says so; a figure that is no column is a ValueError."""
    numeric = [p for p in pointers if df[p].map(is_number).all()]
    if x is None:
        if not numeric:
            print("graspsim sweep: no swept parameter is a number: no plots", file=log)
            return []
        x = numeric[0]
    figures = figure_columns(df, pointers) if figures is None else figures
    for f in figures:
        if f not in df.columns:
            raise ValueError(f"plot.figures: {f!r} is not a column of the results: give one of results.csv's columns")
    folder = os.path.join(out_dir, "plots")
    os.makedirs(folder, exist_ok=True)
    gnuplot = shutil.which("gnuplot")
    if gnuplot is None:
        print(f"graspsim sweep: gnuplot not found: wrote the tables in {folder} only (install gnuplot-nox for the plots)",
              file=log)
    others = [p for p in pointers if p != x]
    made = []
    for f in figures:
        name = _safe_name(f)
        dat, gp, png = (os.path.join(folder, name + ext) for ext in (".dat", ".gp", ".png"))
        table, blocks = plot_table(df, x, f, others)
        with open(dat, "w", encoding="utf-8") as out:
            out.write(f"# {f} against {x}\n" + table)
        with open(gp, "w", encoding="utf-8") as out:
            out.write(SCRIPT)
        if gnuplot is None:
            continue
        # the data file's first line is a comment: gnuplot skips it, the block's header titles the line
        run = subprocess.run([gnuplot, "-c", gp, png, dat, str(blocks), x, f], stdin=subprocess.DEVNULL,
                             capture_output=True, text=True, check=False)
        if run.returncode != 0:
            raise RuntimeError(f"gnuplot failed on {gp} ({run.stderr.strip().splitlines()[-1:] or ['no message']})")
        made.append(png)
    return made
