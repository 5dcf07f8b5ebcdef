"""A study of many runs in constant working memory: ddmr.batch.simulate_batch over chunks of the
runs, each chunk reduced at once to the few numbers per run a robustness study keeps.

batch_metrics(plants, controllers, keep=Keep(...), **options) takes simulate_batch's inputs (the
same forms: numbers or arrays over runs) and returns Metrics, one array over runs per number: the
settling time, the extremes of the error, the peak torques, the friction coefficient the run needs,
whether it diverged or was too coarse for its step.  Only a chunk's recorded signals live at once
(Keep.chunk runs x the output grid x the signals its metrics need), so 1e6 runs need the per-run
numbers (about 80 bytes a run) and one chunk.
"""
from __future__ import annotations

import dataclasses
import functools
import inspect
import sys

import numpy as np

from . import batch, codegen, metrics
from .checks import of_type, positive
from .mjcf import GRAVITY
from .codegen import LoopConfig
from .scenario import Start
from .symbols import PARAMETERS

__all__ = ["METRICS", "Keep", "Metrics", "batch_metrics"]

#: The numbers a study can keep per run, and the signals each needs from the batch.
NEEDS = {
    "settle_time": ("x_e", "y_e", "phi_e"),
    "max_position_error": ("x_e", "y_e"),
    "max_heading_error": ("phi_e",),
    "peak_abs_tau": (),
    "peak_abs_tau_cmd": (),
    "friction_needed": ("phi", "v", "omega", "tau_R", "tau_L"),
}
#: Every number a study can keep (Keep.metrics), besides diverged and too_coarse, always kept.
METRICS = tuple(NEEDS)


@dataclasses.dataclass(frozen=True)
class Keep:
    """What batch_metrics keeps of each run, and how it goes through them.

    Attributes
    ----------
    metrics : tuple of str
        Items of METRICS (all by default): settle_time (ddmr.metrics.settle_time on the output
        grid, NaN if the run ends outside the band), max_position_error and max_heading_error
        (the largest sqrt(x_e^2 + y_e^2) and |phi_e| on the output grid), peak_abs_tau and
        peak_abs_tau_cmd (as BatchResult's), friction_needed (the largest coefficient the floor
        must give on the output grid, ddmr.verdicts.friction_need's LOAD_ASSUMPTION).
    chunk : int
        Runs per simulate_batch call (> 0): the working memory is about chunk x (output times)
        x 8 bytes per signal needed.
    progress : bool or None
        A progress bar (tqdm) on stderr; None: only when stderr is a terminal.
    """

    metrics: tuple = METRICS
    chunk: int = 1000
    progress: object = None

    def __post_init__(self):
        names = (self.metrics,) if isinstance(self.metrics, str) else tuple(self.metrics)
        unknown = [name for name in names if name not in METRICS]
        if unknown:
            raise ValueError(f"metrics must name items of {METRICS}, got {unknown}")
        object.__setattr__(self, "metrics", names)
        if isinstance(self.chunk, bool) or not isinstance(self.chunk, (int, np.integer)):
            raise ValueError(f"chunk must be a whole number of runs > 0, got {self.chunk!r}")
        positive("chunk", self.chunk)
        if self.progress not in (None, True, False):
            raise ValueError(f"progress must be None, True or False, got {self.progress!r}")


@dataclasses.dataclass(frozen=True, eq=False)
class Metrics:
    """The kept numbers of every run of a study: {name: array (n_runs,)} in ``values`` (also
    ``metrics[name]``), with ``diverged`` and ``too_coarse`` (bool) always, and ``settings`` (the
    first chunk's BatchResult.settings, n_runs the study's)."""

    values: dict
    diverged: np.ndarray
    too_coarse: np.ndarray
    settings: dict

    @property
    def n_runs(self):
        return int(self.diverged.size)

    def __getitem__(self, name):
        if name not in self.values:
            raise KeyError(f"{name!r} was not kept; kept: {tuple(self.values)}")
        return self.values[name]


def batch_metrics(plant_params=batch.TABLE_I, controller_params=None, *, keep=Keep(), cluster=None,
                  **options):
    """simulate_batch's runs, chunk by chunk, reduced to the numbers of `keep` per run.

    Parameters
    ----------
    plant_params, controller_params
        As simulate_batch's (numbers or arrays over runs, in any of its forms).
    keep : Keep, optional
        The numbers kept, the chunk size, the progress bar.
    cluster : None, "local", str or dask.distributed.Client, optional
        Where the chunks run: None, in this process one after another; "local", on a Dask
        LocalCluster of one single-threaded worker process per core, bound to 127.0.0.1 with no
        dashboard, started and closed here; a scheduler's address ("tcp://host:8786"), or a
        Client.  Each run's numbers are the same wherever its chunk ran (with the compiled
        engine, bit for bit, whatever the chunking).  Needs the "cluster" extra (dask).
    **options
        simulate_batch's keyword arguments (reference, t_final, start, loop, torques, solver);
        not record (the study chooses it).  A disturbance must return the same values for every
        run (numbers, not arrays over runs): a chunk cannot slice a function's output.

    Returns
    -------
    Metrics

    Raises
    ------
    TypeError, ValueError
        As simulate_batch, naming the input; ValueError for a record= option or a disturbance
        that returns arrays over runs.

    Examples
    --------
    >>> fields = batch.parameter_arrays(batch.TABLE_I, m_a=[8.0, 10.0, 12.0])
    >>> study = batch_metrics(fields, batch.TABLE_I, keep=Keep(chunk=2), t_final=3.0)
    >>> study["settle_time"].round(2).tolist(), study["friction_needed"].round(2).tolist()
    ([1.71, 1.62, 1.55], [5.07, 4.24, 3.65])
    >>> study.diverged.tolist()
    [False, False, False]
    """
    of_type("keep", keep, Keep, "such as Keep(metrics=('settle_time',), chunk=1000)")
    if not (cluster is None or cluster == "local" or isinstance(cluster, str)
            or type(cluster).__name__ == "Client"):
        raise TypeError(f"cluster must be None, 'local', a scheduler's address or a "
                        f"dask.distributed.Client, got {cluster!r}")
    if "record" in options:
        raise ValueError("batch_metrics chooses what the batch records; name the numbers to keep "
                         "in keep=Keep(metrics=...) instead of record=")
    unknown = sorted(set(options) - {"reference", "t_final", "start", "loop", "torques", "solver"})
    if unknown:
        raise TypeError(f"batch_metrics got unknown options {unknown}; it takes simulate_batch's "
                        f"reference, t_final, start, loop, torques and solver")
    defaults = {name: p.default for name, p in _BATCH_PARAMETERS.items()
                if name in ("reference", "t_final", "start", "loop", "torques", "solver")}
    options = {**defaults, **options}
    inputs = batch._checked_inputs(plant_params, controller_params, options["reference"],
                                   options["t_final"], options["start"], options["loop"],
                                   options["torques"], (), options["solver"])
    if options["torques"].disturbance is not None and any(
            np.ndim(c) for c in batch._disturbance_values(options["torques"].disturbance, 0.0)):
        raise ValueError("batch_metrics needs a disturbance that returns numbers shared by every "
                         "run, not arrays over runs (a chunk cannot slice them)")
    n = inputs.n
    record = tuple(dict.fromkeys(s for name in keep.metrics for s in NEEDS[name]))
    tasks = _tasks(inputs, controller_params is not None, options, record, keep)
    values = {name: np.full(n, np.nan) for name in keep.metrics}
    diverged, too_coarse = np.zeros(n, dtype=bool), np.zeros(n, dtype=bool)
    settings = None
    with _progress(n, keep.progress) as bar:
        for lo, hi, got, chunk_diverged, chunk_too_coarse, chunk_settings in _results(tasks, cluster):
            for name, value in got.items():
                values[name][lo:hi] = value
            diverged[lo:hi], too_coarse[lo:hi] = chunk_diverged, chunk_too_coarse
            settings = settings or dict(chunk_settings, n_runs=n, chunk=keep.chunk)
            bar.update(hi - lo)
    return Metrics(values, diverged, too_coarse, settings)


@dataclasses.dataclass(frozen=True)
class _Task:
    """One chunk's inputs: what a worker process needs (pickled by Dask)."""

    plant: dict
    controller: object
    options: dict
    record: tuple
    names: tuple
    lo: int
    hi: int


def _tasks(inputs, controller_given, options, record, keep):
    """The _Task of every chunk of keep.chunk runs, in order (made as they are asked for)."""
    n = inputs.n
    for lo in range(0, n, keep.chunk):
        hi = min(n, lo + keep.chunk)
        yield _Task(_sliced(inputs.plant, lo, hi, n),
                    _sliced(inputs.controller, lo, hi, n) if controller_given else None,
                    dict(options, start=_start_slice(options["start"], lo, hi, n),
                         torques=dataclasses.replace(options["torques"],
                                                     limit=_cut(inputs.limit, lo, hi, n))),
                    record, keep.metrics, lo, hi)


def _chunk(task):
    """(lo, hi, {name: array over the chunk}, diverged, too_coarse, settings) of one chunk: its
    batch, reduced at once (the batch's signals are gone when this returns)."""
    run = batch.simulate_batch(task.plant, task.controller, record=task.record, **task.options)
    got = _reduce(run, task.names, task.plant)
    return task.lo, task.hi, got, run.diverged, run.too_coarse, run.settings


def _results(tasks, cluster):
    """_chunk of every task: here one after another, or on a Dask cluster as they finish."""
    if cluster is None:
        yield from map(_chunk, tasks)
        return
    from dask.distributed import Client, LocalCluster, as_completed
    if isinstance(cluster, Client):
        yield from _gathered(cluster, tasks, as_completed)
        return
    if cluster == "local":
        with LocalCluster(host="127.0.0.1", dashboard_address=None, processes=True,
                          threads_per_worker=1) as local, Client(local) as client:
            yield from _gathered(client, tasks, as_completed)
        return
    with Client(cluster) as client:
        yield from _gathered(client, tasks, as_completed)


def _gathered(client, tasks, as_completed):
    futures = [client.submit(_chunk, task, pure=False) for task in tasks]
    for future in as_completed(futures):
        yield future.result()
        future.release()


_BATCH_PARAMETERS = inspect.signature(batch.simulate_batch).parameters


def _cut(value, lo, hi, n):
    """An input's share of runs lo..hi-1: an array over the n runs sliced, a shared value as is."""
    if value is None or np.ndim(value) == 0:
        return value
    return np.asarray(value)[lo:hi]


def _sliced(columns, lo, hi, n):
    return {name: _cut(value, lo, hi, n) for name, value in columns.items()}


def _start_slice(start, lo, hi, n):
    return Start(**{field: tuple(_cut(value, lo, hi, n) for value in getattr(start, field))
                    for field in ("pose", "velocity", "reference_pose")})


def _reduce(run, names, plant):
    """{name: array over the chunk's runs} from one chunk's BatchResult."""
    out = {}
    with np.errstate(invalid="ignore"):
        for name in names:
            if name == "settle_time":
                out[name] = metrics.settle_time(run)
            elif name == "max_position_error":
                out[name] = np.max(run.position_error(), axis=1)
            elif name == "max_heading_error":
                out[name] = np.max(np.abs(run["phi_e"]), axis=1)
            elif name in ("peak_abs_tau", "peak_abs_tau_cmd"):
                out[name] = getattr(run, name)
            else:
                out[name] = _friction_needed(run, plant)
    return out


def _friction_needed(run, plant):
    """The largest friction coefficient each run needs on the output grid: ddmr.verdicts's
    friction_need (the floor's forces, the Lagrange multipliers of (7)-(9), over half the weight),
    with each run's own plant."""
    values = [np.asarray(plant[s.name], dtype=float)[..., None] for s in PARAMETERS]
    lateral, right, left = _multipliers()(run["phi"], run["v"], run["omega"], run["tau_R"],
                                          run["tau_L"], *values)
    load = (np.asarray(plant["m_a"], float) + 2 * np.asarray(plant["m_w"], float)) * GRAVITY / 2
    return np.max(np.maximum(np.hypot(right, lateral / 2), np.hypot(left, lateral / 2)), axis=1) / load


@functools.lru_cache(maxsize=None)
def _multipliers():
    """lambda of (7)-(9) as a NumPy function of (phi, v, omega, tau_R, tau_L, *PARAMETERS): the
    generated one (ddmr/generated.py, or built in memory where ddmr's sources changed)."""
    return codegen.functions(LoopConfig(plant_point="A"), "numpy",
                             roles=("multipliers",))["multipliers"]


class _progress:
    """tqdm's bar on stderr when asked (or stderr is a terminal), else nothing."""

    def __init__(self, total, wanted):
        self.total = total
        self.wanted = sys.stderr.isatty() if wanted is None else wanted
        self.bar = None

    def __enter__(self):
        if self.wanted:
            from tqdm import tqdm
            self.bar = tqdm(total=self.total, unit="run", file=sys.stderr)
        return self

    def update(self, count):
        if self.bar is not None:
            self.bar.update(count)

    def __exit__(self, *exc):
        if self.bar is not None:
            self.bar.close()
