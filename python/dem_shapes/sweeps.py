"""Parameter sweeps: run independent cases of a scene function on local processes or on a Dask
cluster and gather one table (issue 9 item 4).

``sweep(fn, cases)`` calls ``fn(**case)`` for every case (a dict of parameters). ``fn`` returns
a dict of results (merged into the case's row) or any other value (stored as ``result``). A case
that raises is recorded with its parameters, the exception text and traceback; the other cases'
results are kept. Runs on a ProcessPoolExecutor by default (spawned workers; ``fn`` must then
be picklable: a module-level function of an importable module), in this process with
``processes=1``, or on a Dask cluster when given a ``dask.distributed.Client``
(``pip install dem_shapes[dask]``)."""

from __future__ import annotations

import multiprocessing
import pickle
import time
import traceback
from collections.abc import Callable, Iterable, Mapping
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .errors import InvalidParameterError


@dataclass(frozen=True)
class CaseResult:
    params: dict[str, Any]
    ok: bool
    result: dict[str, Any]
    error: str | None  # "ExceptionType: message" of a failed case
    traceback: str | None
    seconds: float


def _run_case(fn: Callable[..., Any], params: dict[str, Any]) -> CaseResult:
    t0 = time.perf_counter()
    try:
        out = fn(**params)
    except Exception as e:  # a failed case is data, not a crash of the sweep
        return CaseResult(
            params,
            False,
            {},
            f"{type(e).__name__}: {e}",
            traceback.format_exc(),
            time.perf_counter() - t0,
        )
    res = dict(out) if isinstance(out, Mapping) else {"result": out}
    return CaseResult(params, True, res, None, None, time.perf_counter() - t0)


def _lost(params: dict[str, Any], e: BaseException) -> CaseResult:
    """A case whose worker died or whose result could not come back."""
    return CaseResult(params, False, {}, f"{type(e).__name__}: {e}", None, float("nan"))


@dataclass(frozen=True)
class SweepResult:
    cases: list[CaseResult]

    @property
    def failures(self) -> list[CaseResult]:
        return [c for c in self.cases if not c.ok]

    @property
    def rows(self) -> list[dict[str, Any]]:
        """One dict per case: its parameters, its results, ``ok``, ``error``, ``seconds``."""
        return [
            {**c.params, **c.result, "ok": c.ok, "error": c.error or "", "seconds": c.seconds}
            for c in self.cases
        ]

    def columns(self) -> dict[str, NDArray[Any]]:
        """Column name -> array over the cases. Numbers give float (NaN where a case lacks the
        key, e.g. a failed one) or int/bool arrays, strings give str arrays ("" where missing),
        anything else an object array (None where missing)."""
        rows = self.rows
        keys: list[str] = []
        for r in rows:
            keys += [k for k in r if k not in keys]
        out: dict[str, NDArray[Any]] = {}
        for k in keys:
            vals = [r.get(k, None) for r in rows]
            present = [v for v in vals if v is not None]
            missing = len(present) < len(vals)
            if present and all(isinstance(v, bool | np.bool_) for v in present) and not missing:
                out[k] = np.array(vals, dtype=bool)
            elif present and all(
                isinstance(v, int | float | np.integer | np.floating)
                and not isinstance(v, bool | np.bool_)
                for v in present
            ):
                if not missing and all(isinstance(v, int | np.integer) for v in present):
                    out[k] = np.array(vals, dtype=np.int64)
                else:
                    out[k] = np.array([np.nan if v is None else v for v in vals], dtype=float)
            elif present and all(isinstance(v, str) for v in present):
                out[k] = np.array(["" if v is None else v for v in vals], dtype=str)
            else:
                arr = np.empty(len(vals), dtype=object)
                arr[:] = vals
                out[k] = arr
        return out

    def table(self) -> NDArray[Any]:
        """The columns as one numpy structured array (one record per case)."""
        cols = self.columns()
        dtype = [(k, v.dtype) for k, v in cols.items()]
        rec = np.empty(len(self.cases), dtype=dtype)
        for k, v in cols.items():
            rec[k] = v
        return rec


def sweep(
    fn: Callable[..., Any],
    cases: Iterable[Mapping[str, Any]],
    processes: int | None = None,
    client: Any = None,
) -> SweepResult:
    """Run ``fn(**case)`` for every case; see the module docstring. ``processes``: worker
    processes (default: the CPU count; 1 runs the cases here, in order); ``client``: a
    ``dask.distributed.Client`` to run on its cluster instead."""
    todo = []
    for k, c in enumerate(cases):
        if not isinstance(c, Mapping) or not all(isinstance(key, str) for key in c):
            raise InvalidParameterError(f"cases[{k}] must be a dict of parameter name -> value")
        todo.append(dict(c))
    if not callable(fn):
        raise InvalidParameterError("fn must be callable")
    if processes is not None and (not isinstance(processes, int) or processes < 1):
        raise InvalidParameterError(f"processes = {processes!r}: must be an integer >= 1")
    if client is not None:
        futures = [client.submit(_run_case, fn, c, pure=False) for c in todo]
        results = []
        for c, f in zip(todo, futures, strict=True):
            try:
                results.append(f.result())
            except Exception as e:  # worker lost, result not deserialisable, ...
                results.append(_lost(c, e))
        return SweepResult(results)
    if processes == 1:
        return SweepResult([_run_case(fn, c) for c in todo])
    try:
        pickle.dumps(fn)
    except Exception as e:
        raise InvalidParameterError(
            f"fn cannot be pickled for worker processes ({e}): use a module-level function, "
            "or processes=1",
            parameter="fn",
        ) from None
    results = []
    # spawn, not fork: a forked child of a process whose rayon thread pool is running inherits
    # the pool's state but not its threads, and the engine's parallel step would hang
    ctx = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=processes, mp_context=ctx) as ex:
        futs = [ex.submit(_run_case, fn, c) for c in todo]
        for c, f in zip(todo, futs, strict=True):
            try:
                results.append(f.result())
            except Exception as e:  # the worker died (BrokenProcessPool) or pickling failed
                results.append(_lost(c, e))
    return SweepResult(results)


__all__ = ["CaseResult", "SweepResult", "sweep"]
