"""Run a function over many inputs on a local process pool or a Ray cluster.

Results come back in input order whatever order the workers finish in, so a campaign's
output does not depend on the engine or the number of workers. ``process`` uses
`concurrent.futures.ProcessPoolExecutor` (one process with ``jobs=1`` runs in-process);
``ray`` connects to the cluster at `address` (``auto`` for the one `ray start` runs on
this machine) or starts a local one with `jobs` CPUs. Ray is an optional dependency
(``pip install demircf[ray]``).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from typing import Any, TypeVar

from tqdm import tqdm

ENGINES = ("process", "ray")

In = TypeVar("In")
Out = TypeVar("Out")


class EngineError(RuntimeError):
    """The engine cannot run (Ray missing, cluster unreachable); the message says why."""


def run_all(
    function: Callable[[In], Out],
    items: Sequence[In],
    engine: str = "process",
    jobs: int = 1,
    address: str | None = None,
    desc: str = "runs",
    progress: bool = True,
) -> list[Out]:
    """`function` over `items`, in input order, with a progress bar."""
    bar = tqdm(total=len(items), desc=desc, unit="run", disable=not progress)
    try:
        if engine == "ray":
            return _ray(function, items, jobs, address, bar)
        if jobs <= 1:
            results = []
            for item in items:
                results.append(function(item))
                bar.update(1)
            return results
        with ProcessPoolExecutor(max_workers=jobs) as pool:
            futures = {pool.submit(function, item): index for index, item in enumerate(items)}
            done: dict[int, Out] = {}
            for future in as_completed(futures):
                done[futures[future]] = future.result()
                bar.update(1)
        return [done[index] for index in range(len(items))]
    finally:
        bar.close()


def _ray(
    function: Callable[[In], Out],
    items: Sequence[In],
    jobs: int,
    address: str | None,
    bar: Any,
) -> list[Out]:
    try:
        import ray
    except ImportError:
        raise EngineError("--engine ray needs Ray: pip install 'demircf[ray]'") from None
    started = not ray.is_initialized()
    if started:
        try:
            if address:
                ray.init(address=address, log_to_driver=False)
            else:
                ray.init(num_cpus=max(1, jobs), include_dashboard=False, log_to_driver=False)
        except (ConnectionError, RuntimeError, ValueError) as error:
            raise EngineError(
                f"cannot start or reach Ray at {address or 'local'}: {error}"
            ) from None
    try:
        remote = ray.remote(function)
        pending = {remote.remote(item): index for index, item in enumerate(items)}
        done: dict[int, Out] = {}
        waiting = list(pending)
        while waiting:
            ready, waiting = ray.wait(waiting, num_returns=1)
            for ref in ready:
                done[pending[ref]] = ray.get(ref)
                bar.update(1)
        return [done[index] for index in range(len(items))]
    finally:
        if started:
            ray.shutdown()
