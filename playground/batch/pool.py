"""Where a sweep's episodes run: in this process, on local worker processes, or on a Dask cluster. Each
runner calls ``run(job)`` for every job and yields the results as they finish (in any order); an error in
``run`` reaches the caller whole, with a note saying where it happened.

The local pool is a pool of its own (forked processes, a pipe each, no threads, no shared queues):
interrupted at any moment it stops its workers and leaves nothing behind that the interpreter waits for at
exit. concurrent.futures' ProcessPoolExecutor could hang there, after the summary was printed, when Ctrl-C
landed inside one of its lock sections or a worker was stopped while writing to its shared result queue.
"""

from __future__ import annotations

import signal
from collections.abc import Callable, Iterator
from typing import Any, TypeVar

JobT = TypeVar("JobT")
ResultT = TypeVar("ResultT")


def run_serial(run: Callable[[JobT], ResultT], jobs: list[JobT]) -> Iterator[ResultT]:
    for job in jobs:
        yield run(job)


def _worker_main(run: Callable[[Any], Any], conn: Any) -> None:
    """A local worker process: run each job it is sent, send back ``(True, result)`` or ``(False, error)``."""
    # Ctrl-C goes to the whole process group: the parent handles it (keeps the rows, stops the workers)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    while True:
        try:
            job = conn.recv()
        except EOFError:  # the parent is gone
            return
        if job is None:
            return
        try:
            reply: tuple[bool, Any] = (True, run(job))
        except Exception as e:  # noqa: BLE001 - handed to the parent, which raises it
            import traceback

            e.add_note(f"(in a sweep worker process)\n{traceback.format_exc()}")
            reply = (False, e)
        try:
            conn.send(reply)
        except Exception as e:  # noqa: BLE001 - an error that does not pickle: send its text
            conn.send((False, RuntimeError(f"{type(reply[1]).__name__}: {reply[1]} ({e})")))


def run_processes(run: Callable[[JobT], ResultT], jobs: list[JobT], workers: int) -> Iterator[ResultT]:
    """Run ``jobs`` on ``workers`` forked processes (at most one per job), two jobs in flight per process
    (so a worker never idles while the parent writes a row), results as they finish. Ctrl-C raises
    KeyboardInterrupt here between two results, after which every worker is stopped."""
    import multiprocessing as mp
    import threading
    from multiprocessing.connection import wait

    from .. import (
        kernels,
        sim,  # noqa: F401 - imported before the fork, so workers start warm
    )

    if kernels.enabled():
        kernels.get()  # compile (or load) the kernels once here: the forked workers inherit them

    # Ctrl-C only sets a flag; the loop turns it into KeyboardInterrupt at a point of its own
    stop = threading.Event()
    old_handler = None
    if threading.current_thread() is threading.main_thread():
        old_handler = signal.signal(signal.SIGINT, lambda *_: stop.set())
    ctx = mp.get_context("fork") if "fork" in mp.get_all_start_methods() else mp.get_context()
    procs: dict[Any, Any] = {}  # the parent's end of a worker's pipe -> the worker's process
    in_flight: dict[Any, int] = {}  # per worker: jobs sent and not answered yet
    pending = iter(jobs)
    clean = False

    def died(conn: Any) -> RuntimeError:
        proc = procs[conn]
        proc.join(timeout=1)
        return RuntimeError(
            f"a sweep worker process died (exit code {proc.exitcode}) while it ran an episode; "
            "the rows finished so far are kept"
        )

    def send_next(conn: Any) -> None:
        job = next(pending, None)
        if job is None:
            return
        try:
            conn.send(job)
        except (BrokenPipeError, ConnectionResetError):
            raise died(conn) from None
        in_flight[conn] += 1

    try:
        for i in range(min(workers, len(jobs))):
            here, there = ctx.Pipe()
            proc = ctx.Process(target=_worker_main, args=(run, there), daemon=True, name=f"sweep-worker-{i}")
            proc.start()
            there.close()
            procs[here], in_flight[here] = proc, 0
        # one job each, then a second that waits in each worker's pipe
        for _ in range(2):
            for conn in procs:
                send_next(conn)
        while True:
            active = [conn for conn, n in in_flight.items() if n]
            if not active:
                break
            if stop.is_set():
                raise KeyboardInterrupt
            by_sentinel = {procs[conn].sentinel: conn for conn in active}
            for ready in wait(active + list(by_sentinel), timeout=0.1):
                conn = by_sentinel.get(ready, ready)
                if not in_flight[conn]:
                    continue  # its reply and its exit were both ready: handled once
                try:
                    ok, value = conn.recv()
                except (EOFError, ConnectionResetError):
                    raise died(conn) from None
                if not ok:
                    raise value
                in_flight[conn] -= 1
                yield value
                if stop.is_set():
                    raise KeyboardInterrupt
                send_next(conn)
        for conn in procs:
            try:
                conn.send(None)  # done: the worker returns
            except OSError:
                pass  # already gone; joined below
        clean = True
    finally:
        for proc in procs.values():
            if not clean and proc.is_alive():
                proc.terminate()
        for proc in procs.values():
            proc.join(timeout=5)
            if proc.is_alive():
                proc.kill()
                proc.join()
        if old_handler is not None:
            signal.signal(signal.SIGINT, old_handler)


def run_dask(run: Callable[[JobT], ResultT], jobs: list[JobT], scheduler: Any) -> Iterator[ResultT]:
    """Run ``jobs`` on a Dask distributed cluster: ``scheduler`` is its address or a ``distributed.Client``
    (``run`` must pickle)."""
    try:
        from distributed import Client, as_completed
    except ImportError:
        raise SystemExit(
            "error: --scheduler needs dask's distributed package: pip install 'fpm-playground[batch]'"
        ) from None
    own = not isinstance(scheduler, Client)
    client = Client(scheduler, set_as_default=False) if own else scheduler
    futures = []
    try:
        futures = [client.submit(run, job, pure=False) for job in jobs]
        for future in as_completed(futures, loop=client.loop):
            yield future.result()
    finally:
        if futures:
            client.cancel([f for f in futures if not f.done()])
        if own:
            client.close()
