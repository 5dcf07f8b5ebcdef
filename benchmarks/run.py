"""`make bench`: the project's speed where users feel it, each as a ratio against a baseline (issue 8).

Usage: python benchmarks/run.py [--output PATH] [--skip-notebooks] [--notebook-repeats N]

Writes benchmarks/results.json and prints a table.  This machine is shared and noisy, so each
figure is a ratio against a baseline measured in the same run, alternating with it, and each
ratio comes with the spread over its repeats.

single run   ddmr.simulation.simulate() of the main scenario (Sec. V: DOP853, rtol 1e-10,
             atol 1e-12, 1 ms output grid, its signals included) against reference_rhs.py, a
             hand-written NumPy right-hand side of the corrected equations with the same
             solve_ivp method, tolerances and output grid; best of several alternating runs.
batch        ddmr.batch.simulate_batch() of 1000 runs against a loop of single
             ddmr.simulation.simulate() runs (a subset of the same runs, scaled to 1000).
compiled     the same batch with FixedStep(engine="compiled") (ddmr.kernel), its agreement with
             the NumPy path, and the kernel's compilation in fresh processes (cold: an empty
             NUMBA_CACHE_DIR; warm: the same, filled).
metrics      ddmr.study.batch_metrics of 1e4, 1e5 and 1e6 ten-second runs, each in a fresh
             process: runs/s and the process's peak RSS; then the same study of 8000 runs in
             this process against a Dask LocalCluster of 2 worker processes.
notebooks    every notebook of the project (the Makefile's list) executed with nbclient, each in
             a fresh kernel, in a temporary copy of the repository (so the repository is left
             untouched), against notebooks that only import what each of ours imports.
symbolic     the generated functions of simulate() in a fresh process: from the committed
             ddmr/generated.py, and built in memory from the symbolic model and law (what an
             edited ddmr costs: a copy of ddmr whose sources no longer match the module).
fresh setup  a clone of HEAD with empty caches: the venv (uv), a first make test, a second one.
"""
from __future__ import annotations

import argparse
import ast
import cProfile
import datetime
import gc
import json
import math
import os
import pathlib
import platform
import pstats
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np
import scipy

import reference_rhs
from ddmr import simulation as ddmr_simulation
from ddmr.layout import STATE_NAMES
from ddmr.scenario import Start

ROOT = pathlib.Path(__file__).resolve().parent.parent
RESULTS = ROOT / "benchmarks" / "results.json"
#: The notebook ratio's spread over passes, written by a run with --notebook-repeats N > 1.
NOTEBOOK_NOISE = ROOT / "benchmarks" / "notebook_noise.json"
NOTEBOOK_FOLDERS = ("derivations", "reproduce", "extensions")
#: What a notebook may need from the repository, copied into the temporary tree.
COPIED = ("ddmr", *NOTEBOOK_FOLDERS, "figures", "paper_errata.md")

#: The targets: key -> (comparison, bound).  make test and the fresh clone's first green make
#: test have had one budget, 120 s and 150 s on 2 cores, since 2026-12-24 (45 s and 60 s before).
TARGETS = {
    "single_run_ratio": ("<=", 1.0),
    "batch_speedup_vs_loop": (">=", 50.0),
    "compiled_batch_runs_per_second": (">=", 5000.0),
    "compile_seconds": ("<=", 20.0),
    "metrics_only_peak_rss_mib_1000000": ("<=", 1024.0),
    "symbolic_build_seconds": ("<=", 0.1),
    "fresh_setup_seconds": ("<=", 150.0),
    "make_test_seconds": ("<=", 120.0),
}
#: The reference and ddmr solve the same equations at rtol 1e-10, atol 1e-12; on states of
#: order 10 their trajectories agree to ~1e-11, so 1e-8 is a loose but meaningful bound.
SINGLE_RUN_TOLERANCE = 1e-8
SINGLE_RUN_REPEATS = 9
SYMBOLIC_REPEATS = 3


# --- helpers ---------------------------------------------------------------------------------

def timed(func):
    """(seconds, result) of func(), after a garbage collection so that one run's garbage is not
    charged to the next."""
    gc.collect()
    start = time.perf_counter()
    result = func()
    return time.perf_counter() - start, result


def alternate(first, second, repeats):
    """Time first() and second() `repeats` times each, alternating which goes first.

    Returns the two lists of seconds.  Alternating cancels a slow drift of the machine's speed.
    """
    a, b = [], []
    for i in range(repeats):
        order = ((first, a), (second, b)) if i % 2 == 0 else ((second, b), (first, a))
        for func, sink in order:
            sink.append(timed(func)[0])
    return a, b


def spread(values):
    """Repeated measurements of one figure: median, min, max, (max - min) / median (one slow
    repeat, e.g. another process waking up, sets it), and the interquartile range / median
    (robust to such a repeat)."""
    values = [float(v) for v in values]
    median = statistics.median(values)
    q1, _, q3 = statistics.quantiles(values, n=4, method="inclusive") if len(values) > 1 \
        else (values[0],) * 3
    return {"repeats": len(values), "median": median, "min": min(values), "max": max(values),
            "relative_spread": (max(values) - min(values)) / median if median else None,
            "relative_iqr": (q3 - q1) / median if median else None}


def significant(value, digits=4):
    """Round floats (recursively) to `digits` significant figures for the JSON file."""
    if isinstance(value, dict):
        return {k: significant(v, digits) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [significant(v, digits) for v in value]
    if isinstance(value, float) and math.isfinite(value) and value != 0.0:
        return float(f"{value:.{digits - 1}e}")
    return value


def machine():
    """Cores, CPU, Python, NumPy, SciPy, SymPy, the date, and the commit measured."""
    import sympy
    cpu = platform.processor() or None
    try:
        for line in pathlib.Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass

    def git(*args):
        try:
            return subprocess.run(("git", *args), cwd=ROOT, capture_output=True, text=True,
                                  check=True).stdout.strip()
        except (OSError, subprocess.CalledProcessError):
            return None

    status = git("status", "--porcelain", "--untracked-files=no")
    return {
        "cores": os.cpu_count(),
        "cores_available": len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else None,
        "cpu": cpu,
        "platform": platform.platform(),
        "python": platform.python_version(),
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "sympy": sympy.__version__,
        "load_average_at_start": list(os.getloadavg()) if hasattr(os, "getloadavg") else None,
        "date": datetime.datetime.now(datetime.timezone.utc).date().isoformat(),
        "datetime_utc": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
        "git_commit": git("rev-parse", "HEAD"),
        "git_tracked_files_modified": None if status is None else bool(status),
    }


def profile_summary(func, top=8):
    """cProfile of one call of func: total, the share inside scipy's solve_ivp, the top functions
    by own time (cProfile slows Python-level code, so read the shares, not the seconds).  The
    generated functions are named by ddmr/generated.py's names (stage_..._math, ...)."""
    profiler = cProfile.Profile()
    profiler.enable()
    func()
    profiler.disable()
    stats = pstats.Stats(profiler)
    entries = stats.stats  # (file, line, name) -> (cc, nc, tottime, cumtime, callers)
    total = sum(tt for _, _, tt, _, _ in entries.values())
    in_ivp = max((ct for (f, _, n), (_, _, _, ct, _) in entries.items()
                  if n == "solve_ivp" and f.endswith("ivp.py")), default=0.0)
    rows = sorted(entries.items(), key=lambda item: -item[1][2])[:top]

    def where(key):
        path, line, name = key
        return f"{pathlib.Path(path).name}:{line}({name})" if line else name

    return {"profiled_seconds": total, "share_in_solve_ivp": in_ivp / total,
            "top_by_own_time": [{"function": where(k), "calls": v[1], "share": v[2] / total}
                                for k, v in rows]}


# --- single run --------------------------------------------------------------------------------

def bench_single_run(repeats=SINGLE_RUN_REPEATS):
    """ddmr's main-scenario simulate() against the hand-written reference, alternating."""
    sim = ddmr_simulation.simulate()  # loads the generated functions once (not timed)
    grid = np.array(sim.t)
    reference = reference_rhs.simulate(grid)
    deviation = np.max(np.abs(reference - sim.state().T), axis=1)
    worst = float(deviation.max())
    assert worst < SINGLE_RUN_TOLERANCE, (
        f"the reference and ddmr disagree by {worst:.3g} (> {SINGLE_RUN_TOLERANCE:g}): "
        f"{dict(zip(STATE_NAMES, deviation))}")
    ours, theirs = alternate(ddmr_simulation.simulate, lambda: reference_rhs.simulate(grid), repeats)
    ratios = [a / b for a, b in zip(ours, theirs)]
    return {
        "single_run_ratio": min(ours) / min(theirs),
        "single_run_ratio_noise": spread(ratios),
        "single_run_max_deviation": worst,
        "single_run": {
            "ddmr_best_seconds": min(ours), "reference_best_seconds": min(theirs),
            "ddmr_seconds": spread(ours), "reference_seconds": spread(theirs),
            "rhs_evaluations": sim.settings["n_rhs"], "output_points": int(grid.size),
            "max_deviation_per_state": dict(zip(STATE_NAMES, map(float, deviation))),
            "what_is_timed": "ddmr.simulation.simulate() with its defaults (integration on a 1 ms "
                             "grid and the signals u, tau, q_e, e on it) against "
                             "reference_rhs.simulate(t_eval=the same grid) (states only)",
            "profile_of_ddmr": profile_summary(ddmr_simulation.simulate),
        },
    }


# --- batch -------------------------------------------------------------------------------------

BATCH_RUNS = 1000
#: Single runs in the loop that the batch is compared with, scaled to BATCH_RUNS (a loop of
#: 1000 solve_ivp runs would take a minute of the three `make bench` may take).
LOOP_RUNS = 20
BATCH_REPEATS = 3
#: Issue 7: every state of the batch within 1e-6 of the solve_ivp run.
BATCH_TOLERANCE = 1e-6


def batch_starts(n, seed=8):
    """n starting poses (x, y, phi) around the reference's start: +-0.5 m, +-0.5 rad (fixed seed)."""
    rng = np.random.default_rng(seed)
    return rng.uniform(-0.5, 0.5, size=(3, n))


def bench_batch(repeats=BATCH_REPEATS):
    """BATCH_RUNS runs of ddmr.batch.simulate_batch, on the NumPy path and compiled, against a
    loop of LOOP_RUNS single ddmr.simulation.simulate() runs of the same starts, scaled; in
    turn, best of `repeats`."""
    from ddmr import TABLE_I, batch, kernel

    starts = batch_starts(BATCH_RUNS)
    record = STATE_NAMES

    def run_batch(engine="numpy"):
        return batch.simulate_batch(TABLE_I, start=Start(pose=tuple(starts)), record=record,
                                    solver=batch.FixedStep(engine=engine))

    grid = np.array(run_batch().t)  # also loads the batch's functions once (not timed)
    compiled = run_batch("compiled")   # compiles the kernel, or loads it from Numba's cache
    assert compiled.engine == "compiled", compiled.settings["fallback"]
    numpy_path = run_batch()
    agreement = max(float(np.max(np.abs(compiled[name] - numpy_path[name])))
                    / float(np.max(np.abs(numpy_path[name]))) for name in record)
    assert agreement < 1e-12, f"the compiled batch is {agreement:.3g} of a scale off"

    def run_loop():
        return [ddmr_simulation.simulate(start=Start(pose=tuple(starts[:, i])), t_eval=grid)
                for i in range(LOOP_RUNS)]

    result, singles = run_batch(), run_loop()
    deviation = max(float(np.max(np.abs(result[name][i] - getattr(single, name))))
                    for i, single in enumerate(singles) for name in record)
    assert not result.diverged.any(), "a batch run diverged"
    assert deviation < BATCH_TOLERANCE, f"batch and single runs differ by {deviation:.3g}"
    batch_times, loop_times = alternate(run_batch, run_loop, repeats)
    compiled_times, compiled_cpu = [], []
    for _ in range(repeats):
        cpu = time.process_time()
        compiled_times.append(timed(lambda: run_batch("compiled"))[0])
        compiled_cpu.append(time.process_time() - cpu)
    loop_scaled = [t * BATCH_RUNS / LOOP_RUNS for t in loop_times]
    speedups = [lo / b for lo, b in zip(loop_scaled, batch_times)]
    return {
        "batch_runs_per_second": BATCH_RUNS / min(batch_times),
        "numpy_batch_runs_per_second": BATCH_RUNS / min(batch_times),
        "compiled_batch_runs_per_second": BATCH_RUNS / min(compiled_times),
        "compiled_batch_runs_per_second_noise": spread([BATCH_RUNS / t for t in compiled_times]),
        "compiled_speedup_vs_loop": min(loop_scaled) / min(compiled_times),
        "compiled_batch": {
            "runs_per_cpu_second": BATCH_RUNS / min(compiled_cpu),
            "threads": kernel.threads(BATCH_RUNS),
            "load_average_1min_at_end": os.getloadavg()[0],
            "agreement_with_numpy": agreement,
            "agreement_over": "every state, the largest difference over the largest magnitude",
            "what_is_timed": "the same call with solver=FixedStep(engine='compiled'), the kernel "
                             "compiled before (compile_seconds)",
        },
        "batch_speedup_vs_loop": min(loop_scaled) / min(batch_times),
        "batch_speedup_vs_loop_noise": spread(speedups),
        "batch_max_deviation": deviation,
        "batch": {
            "runs": BATCH_RUNS, "loop_runs": LOOP_RUNS,
            "loop_scaling": f"the loop ran {LOOP_RUNS} single runs; its time is scaled by "
                            f"{BATCH_RUNS}/{LOOP_RUNS}",
            "batch_best_seconds": min(batch_times), "batch_seconds": spread(batch_times),
            "loop_best_seconds_scaled": min(loop_scaled), "loop_seconds_scaled": spread(loop_scaled),
            "settings": {k: v for k, v in result.settings.items()
                         if isinstance(v, (int, float, str, bool)) or v is None},
            "max_deviation_over": f"every state of the {LOOP_RUNS} looped runs on the batch's "
                                  f"output grid ({grid.size} points)",
            "what_is_timed": f"ddmr.batch.simulate_batch(TABLE_I, start=Start(pose=<{BATCH_RUNS} "
                             f"starts>), record=STATE_NAMES) against ddmr.simulation.simulate("
                             f"start=Start(pose=start), t_eval=the batch's grid) in a loop",
        },
    }


# --- the compiled kernel's compilation, metrics-only studies -------------------------------------

#: Compiles (cold) or loads (warm) the main configuration's kernel in a fresh process.
COMPILE_SCRIPT = r"""
import json, time
from ddmr import kernel
from ddmr.batch import FixedStep, simulate_batch
from ddmr.codegen import LoopConfig
simulate_batch(t_final=0.1)            # ddmr's own first-call costs, outside the timing
cpu, wall = time.process_time(), time.perf_counter()
compiled, why = kernel.compiled(LoopConfig())   # imports Numba, compiles or loads
run = simulate_batch(t_final=0.1, solver=FixedStep(engine="compiled"))
assert why is None and run.engine == "compiled", why
print(json.dumps({"cpu": time.process_time() - cpu, "wall": time.perf_counter() - wall}))
"""


def bench_compile():
    """The kernel's compilation in fresh processes with an empty NUMBA_CACHE_DIR (cold), then
    with the same, filled (warm: Numba's own cache)."""
    with tempfile.TemporaryDirectory(prefix="ddmr-bench-numba-") as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        cold, warm = (json.loads(subprocess.run(
            [sys.executable, "-c", COMPILE_SCRIPT], cwd=ROOT, env=env, check=True,
            capture_output=True, text=True).stdout) for _ in range(2))
    return {"compile_seconds": cold["cpu"],
            "compile": {"cold_cpu_seconds": cold["cpu"], "cold_wall_seconds": cold["wall"],
                        "warm_cpu_seconds": warm["cpu"], "warm_wall_seconds": warm["wall"],
                        "what_is_timed": "kernel.compiled(LoopConfig()) and a first compiled "
                                         "batch of 0.1 s in a fresh process (Numba imported "
                                         "there); CPU seconds are what a quiet machine takes "
                                         "(one thread), wall seconds this shared one's"}}


#: A metrics-only study of N ten-second runs (plants of random base mass) in a fresh process:
#: its seconds and the process's peak RSS.
STUDY_SCRIPT = r"""
import json, resource, sys, time
import numpy as np
from ddmr import TABLE_I, batch, study
n = int(sys.argv[1])
plants = batch.parameter_arrays(TABLE_I, m_a=np.random.default_rng(5).uniform(8.0, 14.0, n))
solver = batch.FixedStep(engine="compiled")
study.batch_metrics(t_final=0.1, solver=solver)   # the kernel loaded, outside the timing
start = time.perf_counter()
kept = study.batch_metrics(plants, batch.TABLE_I, solver=solver)
seconds = time.perf_counter() - start
assert kept.settings["engine"] == "compiled" and not kept.diverged.any()
print(json.dumps({"seconds": seconds, "rss_mib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
                  "settle_time_median": float(np.nanmedian(kept["settle_time"]))}))
"""
STUDY_RUNS = (10_000, 100_000, 1_000_000)


def bench_metrics_only(sizes=STUDY_RUNS):
    """batch_metrics at each size in a fresh process: runs per second and peak RSS."""
    found = {}
    for n in sizes:
        print(f"  {n} runs ...", flush=True)
        found[n] = json.loads(subprocess.run([sys.executable, "-c", STUDY_SCRIPT, str(n)],
                                             cwd=ROOT, check=True, capture_output=True,
                                             text=True).stdout)
    largest = max(sizes)
    return {"metrics_only_runs_per_second": largest / found[largest]["seconds"],
            "metrics_only_peak_rss_mib": {str(n): r["rss_mib"] for n, r in found.items()},
            "metrics_only": {
                "seconds": {str(n): r["seconds"] for n, r in found.items()},
                "runs_per_second": {str(n): n / r["seconds"] for n, r in found.items()},
                "what_is_timed": "ddmr.study.batch_metrics of N ten-second runs (random base "
                                 "mass, every metric, compiled engine, chunks of Keep's default 1000) in a "
                                 "fresh process; the RSS is the process's peak "
                                 "(getrusage ru_maxrss), imports included; runs/s is the "
                                 "largest study's, measured whole (not scaled)"}}


CLUSTER_RUNS = 8000


def bench_local_cluster(n=CLUSTER_RUNS, workers=2):
    """The same metrics-only study in this process and on a LocalCluster of `workers` worker
    processes (started, and warmed by a small study, before the timing); in turn, best of 2."""
    from dask.distributed import Client, LocalCluster

    from ddmr import TABLE_I, batch, study

    plants = batch.parameter_arrays(TABLE_I, m_a=np.random.default_rng(5).uniform(8.0, 14.0, n))
    solver = batch.FixedStep(engine="compiled")
    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=None) as cluster, Client(cluster) as client:
        def here():
            return study.batch_metrics(plants, TABLE_I, solver=solver)

        def there():
            return study.batch_metrics(plants, TABLE_I, solver=solver, cluster=client)
        for warm in (study.batch_metrics, lambda **k: study.batch_metrics(cluster=client, **k)):
            warm(t_final=0.5, solver=solver)   # kernels and multipliers loaded everywhere
        one, many = alternate(here, there, 2)
        same = all(np.array_equal(here()[k], there()[k], equal_nan=True) for k in study.METRICS)
    return {"local_cluster_speedup": min(one) / min(many),
            "local_cluster": {"runs": n, "workers": workers, "one_process_seconds": spread(one),
                              "cluster_seconds": spread(many), "same_numbers_bit_for_bit": same,
                              "what_is_timed": "ddmr.study.batch_metrics of N ten-second runs "
                                               "(compiled, every metric, chunks of 1000) in this "
                                               "process against cluster=Client(LocalCluster)"}}


# --- symbolic build ----------------------------------------------------------------------------

BUILD_SCRIPT = r"""
import json, time
start = time.perf_counter()
import numpy, scipy.integrate, sympy
from ddmr import TABLE_I, codegen, numeric
imported = time.perf_counter()
for backend in ("math", "numpy"):   # what simulate() needs: the scalar loop and the arrays
    numeric.loop_functions(backend=backend).arguments(TABLE_I)
built = time.perf_counter()
print(json.dumps({"import": imported - start, "build": built - imported,
                  "committed": codegen.current()}))
"""


def _fresh_builds(repeats, committed):
    """(builds, imports, processes) of BUILD_SCRIPT in fresh processes: with the committed
    ddmr/generated.py (what every process does), or in a copy of ddmr whose sources no longer
    match it (a comment added to ddmr/codegen.py: the functions are built in memory)."""
    folder = pathlib.Path(tempfile.mkdtemp(prefix="ddmr-bench-build-"))
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    if not committed:
        shutil.copytree(ROOT / "ddmr", folder / "ddmr", ignore=shutil.ignore_patterns("__pycache__"))
        with open(folder / "ddmr" / "codegen.py", "a") as source:
            source.write("# an edit: the sources no longer match ddmr/generated.py\n")
        env["PYTHONPATH"] = str(folder)
    builds, imports, processes = [], [], []
    try:
        for _ in range(repeats):
            start = time.perf_counter()
            out = subprocess.run((sys.executable, "-c", BUILD_SCRIPT), cwd=folder, env=env,
                                 capture_output=True, text=True, check=True)
            processes.append(time.perf_counter() - start)
            parts = json.loads(out.stdout.strip().splitlines()[-1])
            assert parts["committed"] == committed, parts
            builds.append(parts["build"])
            imports.append(parts["import"])
    finally:
        shutil.rmtree(folder, ignore_errors=True)
    return builds, imports, processes


def bench_symbolic(repeats=SYMBOLIC_REPEATS):
    """Fresh processes: import, then get the generated functions of the main scenario, from the
    committed module (what every kernel and test worker does) and built in memory."""
    committed, imports, processes = _fresh_builds(repeats, committed=True)
    in_memory, _, _ = _fresh_builds(repeats, committed=False)
    return {
        "symbolic_build_seconds": min(committed),
        "symbolic_build_seconds_noise": spread(committed),
        "symbolic_build_cold_seconds": min(in_memory),
        "symbolic_build": {
            "what_is_timed": "ddmr.numeric.loop_functions() for simulate() (scalar and arrays) in "
                             "a fresh process, from the committed ddmr/generated.py; beside it the "
                             "same built in memory from the symbolic model and law (in a copy of "
                             "ddmr whose sources no longer match the module); imports excluded, "
                             "given beside",
            "cold_seconds": spread(in_memory), "import_seconds": spread(imports),
            "whole_process_seconds": spread(processes)},
    }


# --- a fresh clone -----------------------------------------------------------------------------

def bench_fresh_setup():
    """A clone of HEAD in a temporary folder, with empty uv and pip caches (a new machine):
    the seconds to build .venv, to a first green `make test`, and of a second `make test` (the
    venv in place, the caches warm: what a developer waits for)."""
    folder = pathlib.Path(tempfile.mkdtemp(prefix="ddmr-bench-clone-"))
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env.update(UV_CACHE_DIR=str(folder / "uv-cache"), PIP_NO_CACHE_DIR="1")
    clone = folder / "clone"
    try:
        start = time.perf_counter()
        subprocess.run(("git", "clone", "-q", str(ROOT), str(clone)), check=True)
        subprocess.run(("make", ".venv/.installed"), cwd=clone, env=env, check=True,
                       capture_output=True)
        setup = time.perf_counter() - start
        first = timed_make_test(clone, env)
        second = timed_make_test(clone, env)
    finally:
        shutil.rmtree(folder, ignore_errors=True)
    return {
        "fresh_setup_seconds": setup + first,
        "make_test_seconds": second,
        "fresh_setup": {
            "clone_and_venv_seconds": setup, "first_make_test_seconds": first,
            "what_is_timed": "git clone of HEAD, make .venv/.installed (uv, empty caches), then "
                             "make test: fresh_setup_seconds is the clone to the first green make "
                             "test; make_test_seconds a second make test with the venv in place"},
    }


def timed_make_test(clone, env):
    start = time.perf_counter()
    run = subprocess.run(("make", "test"), cwd=clone, env=env, capture_output=True, text=True)
    if run.returncode != 0:
        raise RuntimeError(f"make test failed in the fresh clone:\n{run.stdout[-2000:]}")
    return time.perf_counter() - start


# --- notebooks ---------------------------------------------------------------------------------

def notebook_paths(root):
    """The Makefile's NOTEBOOKS: each folder's notebooks in name order."""
    return [p for folder in NOTEBOOK_FOLDERS for p in sorted((root / folder).glob("*.ipynb"))]


def import_lines(nb):
    """The top-level import statements of a notebook's code cells, in order."""
    lines = []
    for cell in nb.cells:
        if cell.cell_type != "code":
            continue
        source = "\n".join(line for line in cell.source.splitlines()
                           if not line.lstrip().startswith(("%", "!")))  # IPython magics
        try:
            tree = ast.parse(source)
        except SyntaxError:
            continue
        lines += [ast.get_source_segment(source, node) for node in tree.body
                  if isinstance(node, (ast.Import, ast.ImportFrom))]
    return lines


def cell_seconds(nb):
    """(seconds, index, first line) of each executed code cell, from nbclient's timing record."""
    rows = []
    for i, cell in enumerate(nb.cells):
        timing = cell.metadata.get("execution", {})
        start, end = timing.get("iopub.execute_input"), timing.get("shell.execute_reply")
        if cell.cell_type == "code" and start and end:
            seconds = (datetime.datetime.fromisoformat(end.replace("Z", "+00:00"))
                       - datetime.datetime.fromisoformat(start.replace("Z", "+00:00"))).total_seconds()
            rows.append((seconds, i, (cell.source.splitlines() or [""])[0][:60]))
    return rows


def bench_notebooks(repeats=1, noise_file=NOTEBOOK_NOISE):
    """Every notebook against an imports-only notebook, alternating, in a temporary copy."""
    import nbformat
    from nbclient import NotebookClient

    def execute(nb, folder, timing=False):
        client = NotebookClient(nb, timeout=600, kernel_name="python3", record_timing=timing,
                                resources={"metadata": {"path": str(folder)}})
        # The kernel's stderr (a warning about its TCP transport on every start) is dropped;
        # errors in cells still reach nbclient and stop the run.
        return timed(lambda: client.execute(stderr=subprocess.DEVNULL))[0]

    with tempfile.TemporaryDirectory(prefix="ddmr-bench-") as tmp:
        tmp = pathlib.Path(tmp)
        for name in COPIED:
            source = ROOT / name
            if source.is_dir():
                shutil.copytree(source, tmp / name,
                                ignore=shutil.ignore_patterns("__pycache__", ".ipynb_checkpoints"))
            elif source.exists():
                shutil.copy2(source, tmp / name)
        # Kernels inherit the environment: `import ddmr` then finds the copy, whose figures/
        # is the one the notebooks write into.
        saved = os.environ.get("PYTHONPATH")
        os.environ["PYTHONPATH"] = str(tmp) + (os.pathsep + saved if saved else "")
        try:
            probe = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(
                "import ddmr, pathlib\nprint(pathlib.Path(ddmr.__file__).resolve())")])
            execute(probe, tmp)  # also warms the kernel start-up (first start is slower)
            where = probe.cells[0].outputs[0]["text"].strip()
            assert where.startswith(str(tmp.resolve())), f"kernels import ddmr from {where}, not the copy"
            kernel_start = execute(nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell("")]), tmp)

            paths = notebook_paths(tmp)
            per_notebook, cells = [], []
            suite_totals, base_totals = [], []
            for r in range(repeats):
                suite = base = 0.0
                for i, path in enumerate(paths):
                    nb = nbformat.read(path, as_version=4)
                    imports_only = nbformat.v4.new_notebook(
                        cells=[nbformat.v4.new_code_cell("\n".join(import_lines(nb)))])
                    if (i + r) % 2 == 0:
                        b = execute(imports_only, path.parent)
                        s = execute(nb, path.parent, timing=True)
                    else:
                        s = execute(nb, path.parent, timing=True)
                        b = execute(imports_only, path.parent)
                    suite, base = suite + s, base + b
                    name = str(path.relative_to(tmp))
                    if r == 0:
                        per_notebook.append({"notebook": name, "seconds": s, "imports_only_seconds": b})
                        cells += [(sec, name, idx, first) for sec, idx, first in cell_seconds(nb)]
                    print(f"  {name}: {s:.1f} s (imports only {b:.1f} s)", flush=True)
                suite_totals.append(suite)
                base_totals.append(base)
        finally:
            if saved is None:
                os.environ.pop("PYTHONPATH", None)
            else:
                os.environ["PYTHONPATH"] = saved

    cells.sort(reverse=True)
    in_cells = sum(c[0] for c in cells)
    result = {
        "notebook_suite_seconds": min(suite_totals),
        "notebooks": {
            "count": len(paths),
            "imports_only_suite_seconds": min(base_totals),
            "kernel_start_seconds": kernel_start,
            "seconds_in_cells": in_cells,
            "per_notebook": per_notebook,
            "slowest_cells": [{"seconds": s, "notebook": n, "cell": i, "first_line": f}
                              for s, n, i, f in cells[:10]],
            "what_is_timed": "nbclient execution of each notebook in a fresh kernel (kernel "
                             "start included), in a temporary copy of the repository; the "
                             "baseline notebook has one cell with the same notebook's imports",
        },
    }
    if repeats > 1:
        noise = {**spread(suite_totals), "measured": f"in this run, {repeats} passes"}
        result["notebook_suite_seconds_noise"] = noise
        noise_file.write_text(json.dumps(significant(
            {**noise, "date": datetime.date.today().isoformat()}), indent=2, sort_keys=True) + "\n")
    elif noise_file.exists():
        # One pass is what the 3-minute budget allows (the suite is most of `make bench`); its
        # noise is the spread measured by the last run with --notebook-repeats N > 1.
        saved = json.loads(noise_file.read_text())
        noise = saved.get("suite_seconds", saved)   # an older file: the suite's under this key
        noise["measured"] = (f"in a separate run with --notebook-repeats {noise['repeats']} "
                             f"on {saved.get('date')} ({noise_file.name})")
        result["notebook_suite_seconds_noise"] = noise
    return result


# --- the table ---------------------------------------------------------------------------------

ROWS = (
    ("single_run_ratio", "x", "single_run_ratio_noise"),
    ("single_run_max_deviation", "", None),
    ("batch_runs_per_second", "1/s", None),
    ("numpy_batch_runs_per_second", "1/s", None),
    ("compiled_batch_runs_per_second", "1/s", "compiled_batch_runs_per_second_noise"),
    ("compiled_speedup_vs_loop", "x", None),
    ("compile_seconds", "s", None),
    ("metrics_only_runs_per_second", "1/s", None),
    ("metrics_only_peak_rss_mib_10000", "MiB", None),
    ("metrics_only_peak_rss_mib_100000", "MiB", None),
    ("metrics_only_peak_rss_mib_1000000", "MiB", None),
    ("local_cluster_speedup", "x", None),
    ("batch_speedup_vs_loop", "x", "batch_speedup_vs_loop_noise"),
    ("batch_max_deviation", "", None),
    ("notebook_suite_seconds", "s", "notebook_suite_seconds_noise"),
    ("symbolic_build_seconds", "s", "symbolic_build_seconds_noise"),
    ("symbolic_build_cold_seconds", "s", None),
    ("fresh_setup_seconds", "s", None),
    ("make_test_seconds", "s", None),
)


def lookup(results, key):
    """results[key], or an entry of metrics_only_peak_rss_mib ("..._mib_10000"); None if absent."""
    prefix = "metrics_only_peak_rss_mib_"
    if key.startswith(prefix):
        return results.get(prefix[:-1], {}).get(key[len(prefix):])
    return results.get(key)


def verdict(key, value):
    if key not in TARGETS or value is None:
        return "", ""
    op, bound = TARGETS[key]
    met = value <= bound if op == "<=" else value >= bound
    return f"{op} {bound:g}", "met" if met else "MISSED"


def table(results):
    lines = [f"{'figure':<34} {'value':>12}  {'target':<8} {'':<6} noise over repeats: "
             f"(max - min) / median, IQR / median",
             "-" * 92]
    for key, unit, noise_key in ROWS:
        value = lookup(results, key)
        if value is None:
            lines.append(f"{key:<34} {'(not measured)':>12}")
            continue
        target, met = verdict(key, value)
        text = f"{value:.3g}" if abs(value) < 1e-3 or abs(value) >= 1e4 else f"{value:.4g}"
        noise = ""
        if noise_key and noise_key in results:
            n = results[noise_key]
            rel = n.get("relative_spread")
            noise = (f"{rel:.1%}, {n['relative_iqr']:.1%} ({n['repeats']} repeats)"
                     if rel is not None else "")
            if "measured" in n and not n["measured"].startswith("in this run"):
                noise += " [" + n["measured"] + "]"
        lines.append(f"{key:<34} {text + (' ' + unit if unit else ''):>12}  {target:<8} {met:<6} {noise}")
    m = results["machine"]
    lines.append("-" * 92)
    lines.append(f"{m['date']}, {m['cores']} cores ({m['cpu']}), Python {m['python']}, "
                 f"NumPy {m['numpy']}, SciPy {m['scipy']}, SymPy {m['sympy']}; "
                 f"make bench took {results['bench_seconds']:.0f} s")
    return "\n".join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--output", type=pathlib.Path, default=RESULTS)
    parser.add_argument("--skip-notebooks", action="store_true",
                        help="leave out the notebook suite (most of the run time)")
    parser.add_argument("--skip-fresh-setup", action="store_true",
                        help="leave out the fresh clone (two make test runs, about 4 minutes)")
    parser.add_argument("--notebook-repeats", type=int, default=1,
                        help="passes over the notebook suite (default 1: the time budget)")
    args = parser.parse_args(argv)
    if args.notebook_repeats < 1:
        parser.error(f"--notebook-repeats must be >= 1, got {args.notebook_repeats}")

    start = time.perf_counter()
    results = {"machine": machine(), "targets": {k: f"{op} {b:g}" for k, (op, b) in TARGETS.items()}}
    print("single run ...", flush=True)
    results.update(bench_single_run())
    print("batch ...", flush=True)
    results.update(bench_batch())
    print("symbolic build ...", flush=True)
    results.update(bench_symbolic())
    print("compiled kernel: compile time ...", flush=True)
    results.update(bench_compile())
    print("metrics-only studies ...", flush=True)
    results.update(bench_metrics_only())
    print("LocalCluster ...", flush=True)
    results.update(bench_local_cluster())
    if not args.skip_notebooks:
        print("notebooks ...", flush=True)
        results.update(bench_notebooks(args.notebook_repeats,
                                       args.output.parent / NOTEBOOK_NOISE.name))
    if not args.skip_fresh_setup:
        print("fresh clone: venv and make test twice ...", flush=True)
        results.update(bench_fresh_setup())
    results["bench_seconds"] = time.perf_counter() - start
    results = significant(results)
    args.output.write_text(json.dumps(results, indent=2, sort_keys=True) + "\n")
    print(table(results))
    print(f"written to {args.output.relative_to(ROOT) if args.output.is_relative_to(ROOT) else args.output}")


if __name__ == "__main__":
    main()
