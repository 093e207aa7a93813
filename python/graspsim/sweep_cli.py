"""`graspsim sweep SWEEP.json [--scheduler ADDRESS] [--out DIR] [--jobs N]`: the program execs
`python3 -m graspsim.sweep_cli` with these arguments (scenes/program/cli_sweep.cpp).

Writes DIR/results.parquet where pyarrow is installed, else DIR/results.csv; DIR/expectations.csv
(each expectation's index and label); DIR/plots/<figure>.png per swept figure. Exit status 0 when
every run completed and passed its expectations, 1 when one did not (its row says why), 2 for a
mistake in the command line or SWEEP.json (one line naming the field and the fix)."""
import argparse
import csv
import os
import sys


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line and exit 2, as the program's other commands
        print(f"graspsim sweep: error: {message} (see graspsim sweep --help)", file=sys.stderr)
        sys.exit(2)


def _parser():
    p = _Parser(prog="graspsim sweep", description="run a scene over a grid of settings on Dask distributed")
    p.add_argument("sweep_file", metavar="SWEEP.json", help="the sweep: the scene, the grid, the plots")
    p.add_argument("--scheduler", metavar="ADDRESS", help="a running Dask scheduler (tcp://host:8786); default: a "
                   "local cluster of --jobs workers")
    p.add_argument("--out", metavar="DIR", default="sweep_out", help="output folder (default sweep_out)")
    p.add_argument("--jobs", metavar="N", type=int, help="local workers (default one per core; 0: every run in this "
                   "process, no Dask)")
    return p


def _fail(message, code=2):
    print(f"graspsim sweep: error: {message}", file=sys.stderr)
    sys.exit(code)


def _write_results(df, out_dir):
    try:
        import pyarrow  # noqa: F401  (Parquet only where it is installed)
        path = os.path.join(out_dir, "results.parquet")
        df.to_parquet(path, index=False)
    except ImportError:
        path = os.path.join(out_dir, "results.csv")
        df.to_csv(path, index=False)
    with open(os.path.join(out_dir, "expectations.csv"), "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(["k", "label"])
        for k, label in enumerate(df.attrs.get("expectations", [])):
            w.writerow([k, label])
    return path


def main(argv=None):
    args = _parser().parse_args(argv)
    if args.out == "":
        _fail("--out: an empty value: give a folder, or leave the option out")
    if args.jobs is not None and args.scheduler:
        _fail("--jobs and --scheduler: the scheduler's workers run the sweep: give one of the two")
    if args.jobs is not None and not 0 <= args.jobs <= 256:
        _fail(f"--jobs {args.jobs} is out of range: give 0 (no Dask) to 256")
    from graspsim.sweep_file import SweepFileError, read_sweep_file
    try:
        spec = read_sweep_file(args.sweep_file)
    except SweepFileError as e:
        _fail(str(e))
    import graspsim
    from graspsim.sweep import sweep
    from graspsim.sweep_grid import pointer_columns
    from graspsim.sweep_plot import make_plots
    try:
        scene = graspsim.load_scene(spec["scene"])
    except graspsim.SceneError as e:
        _fail(str(e))
    try:
        os.makedirs(args.out, exist_ok=True)
    except OSError as e:
        _fail(f"--out {args.out}: cannot make the folder: {e.strerror}")
    if not os.access(args.out, os.W_OK):
        _fail(f"--out {args.out}: the folder cannot be written: give another")
    client = None
    if args.scheduler:
        from distributed import Client
        try:
            client = Client(args.scheduler, timeout=10)
        except (OSError, TimeoutError) as e:
            _fail(f"--scheduler {args.scheduler}: cannot connect ({e}): start dask-scheduler there or give its address")
    info = {}
    try:
        df = sweep(scene, spec["settings"], client=client, workers=args.jobs, duration_s=spec["duration_s"],
                   folder=os.path.dirname(spec["scene"]), info=info)
    finally:
        if client is not None:
            client.close()
    path = _write_results(df, args.out)
    pointers = pointer_columns(spec["settings"])
    try:
        pngs = make_plots(df, pointers, args.out, spec["plot"].get("x"), spec["plot"].get("figures"))
    except ValueError as e:
        _fail(f"{args.sweep_file}: {e}")
    except (RuntimeError, OSError) as e:
        _fail(str(e), 1)
    failed = df[(df["error"] != "") | (~df["passed"].fillna(False).astype(bool))]
    print(f"graspsim sweep: {len(df)} runs on {info.get('workers', 0)} workers (batches of {info.get('batch_size', 1)}) "
          f"in {info.get('wall_s', 0.0):.2f} s: {len(df) - len(failed)} passed, {len(failed)} not; wrote {path} and "
          f"{len(pngs)} plots")
    for _, row in failed.iterrows():
        print(f"  task {row['task']}: {row['error'] or 'an expectation failed'}")
    return 1 if len(failed) else 0


if __name__ == "__main__":
    sys.exit(main())
