"""Judging parameter sets on fixed motions in this process or in worker processes.

The sets are the classical MCA's (sp7_drake.tuning.evaluate.evaluate, the default) or any
other cueing's, judged by an evaluator with evaluate's signature (e.g. evaluate_mpc, bound
with functools.partial: it must pickle, to reach the workers).

The motions are sent to each worker once (when it starts); each call then sends only the
parameter sets, split into one contiguous chunk per worker, and returns the Evaluations in
the order of the sets, so the result does not depend on the number of workers.
"""

from __future__ import annotations

import concurrent.futures
import multiprocessing
import signal
from collections.abc import Callable, Sequence

import numpy as np

from sp7_drake.mca.params import ClassicalMcaParams
from sp7_drake.perception.params import PerceptionParams
from sp7_drake.tuning.evaluate import Evaluation, JudgedMotion, evaluate

_WORKER: dict = {}


def _start_worker(motions, perception, head_m, evaluator) -> None:
    # Ctrl-C reaches the whole process group: the parent stops the search, the workers
    # must not die with it mid-chunk.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    _WORKER.update(motions=motions, perception=perception, head_m=head_m,
                   evaluator=evaluator)


def _evaluate_in_worker(param_sets) -> list[Evaluation]:
    return _WORKER["evaluator"](param_sets, _WORKER["motions"], _WORKER["perception"],
                                _WORKER["head_m"])


class SetJudge:
    """Callable: param_sets -> [Evaluation] on the motions given here (a context manager
    that stops its workers)."""

    def __init__(self, motions: Sequence[JudgedMotion], perception: PerceptionParams,
                 head_above_platform_m: float, workers: int = 1,
                 evaluator: Callable = evaluate):
        if workers < 1:
            raise ValueError(f"workers must be >= 1, got {workers}")
        self._args = (list(motions), perception, head_above_platform_m)
        self._evaluator = evaluator
        self.workers = workers
        self._pool = None
        if workers > 1:
            self._pool = concurrent.futures.ProcessPoolExecutor(
                max_workers=workers, mp_context=multiprocessing.get_context("spawn"),
                initializer=_start_worker, initargs=(*self._args, evaluator))

    def __call__(self, param_sets: Sequence[ClassicalMcaParams]) -> list[Evaluation]:
        param_sets = list(param_sets)
        if self._pool is None or len(param_sets) < 2:
            return self._evaluator(param_sets, *self._args)
        chunks = [list(c) for c in np.array_split(np.array(param_sets, dtype=object),
                                                   min(self.workers, len(param_sets)))]
        futures = [self._pool.submit(_evaluate_in_worker, chunk) for chunk in chunks]
        return [e for f in futures for e in f.result()]

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None

    def __enter__(self) -> SetJudge:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
