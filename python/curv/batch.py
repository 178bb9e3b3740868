"""`curv batch` on a Dask distributed cluster.

    import curv
    rows = curv.batch(["meshes/"], task="segment", out="out/", options=["--clusters", "8"],
                      scheduler="tcp://head:8786")      # or workers=4: a local cluster

    python3 -m curv.batch meshes/ --task segment -o out/ --scheduler tcp://head:8786 -- --clusters 8

The item list, the output names and the resume decisions are those of `curv batch` (asked of the
`curv` command with `--plan`), each item runs the `curv` command on a worker with the task's own
command line (so its outputs are byte-identical to a local `curv batch`), and the client keeps the
results table of the output tree (results.jsonl, results.csv) in the format `curv batch` reads: a
Dask run and a local run resume each other. The inputs and the output tree must be at the same
paths on the client and on every worker (a shared file system).
"""

import argparse
import errno
import fcntl
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import types
from pathlib import Path

__all__ = ["batch", "BatchError", "curv_executable", "main"]

OK, USAGE, FAILED, INTERNAL = 0, 1, 2, 3


class BatchError(Exception):
    """A batch that could not run or stopped: `exit_code` is that of `curv batch` (1 usage, 2
    input, output or cluster, 3 internal)."""

    def __init__(self, message, exit_code=FAILED):
        super().__init__(message)
        self.exit_code = exit_code


def curv_executable():
    """The `curv` command beside this package: $CURV_EXE, else PREFIX/bin/curv of an installed
    package (PREFIX/lib/python3.X/dist-packages/curv), else <build>/apps/curv of a build tree
    (<build>/python/curv), else `curv` on PATH; None when there is none."""
    value = os.environ.get("CURV_EXE")
    if value:
        return value if os.access(value, os.X_OK) else None
    here = Path(__file__).resolve().parent
    for candidate in (here.parents[2] / "bin" / "curv", here.parents[1] / "apps" / "curv"):
        if candidate.is_file() and os.access(candidate, os.X_OK):
            return str(candidate)
    return shutil.which("curv")


def _require_executable():
    exe = curv_executable()
    if exe is None:
        raise BatchError("cannot find the curv command (set CURV_EXE, or install curv so that "
                         "PREFIX/bin/curv is beside the package)", INTERNAL)
    return exe


def _utc(seconds, nanoseconds=None):
    text = time.strftime("%Y-%m-%dT%H:%M:%S", time.gmtime(seconds))
    return text + ("" if nanoseconds is None else f".{nanoseconds:09d}") + "Z"


def _failure_message(text, exit_code):
    """The last line of the task's standard error without the "curv: error: " prefix, or what
    ended it (as `curv batch` words it)."""
    text = text.rstrip("\r\n ")
    line = text.splitlines()[-1] if text else ""
    for prefix in ("curv: error: ", "curv: "):
        if line.startswith(prefix):
            line = line[len(prefix):]
            break
    if exit_code > 128:
        try:
            name = signal.Signals(exit_code - 128).name
        except ValueError:
            name = f"signal {exit_code - 128}"
        why = f"killed by {name}" + (" (out of memory?)" if name == "SIGKILL" else "")
        return f"{why}: {line}" if line else why
    return line or f"exit code {exit_code}"


def _row(entry, status, exit_code, message, seconds=0.0, peak_rss_kib=0, stamp=(-1, "")):
    return {
        "item": entry["item"], "task": entry["task"], "input": entry["input"],
        "options": entry["options"], "status": status, "exit_code": exit_code,
        "message": message, "seconds": round(seconds, 3), "peak_rss_kib": peak_rss_kib,
        "input_bytes": stamp[0], "input_mtime": stamp[1], "outputs": entry["outputs"],
        "finished": _utc(time.time()),
    }


def run_item(entry, out_dir, host_slots=None):
    """Runs one item of a plan (a line of `curv batch --plan`) on this machine and returns its
    results row. Idempotent: the outputs are written atomically by the task, so running an item
    twice (Dask reruns the tasks of a worker that died) leaves the same files. `host_slots`: the
    worker threads of each machine (by address host), which share its cores."""
    host = socket.gethostname()
    exe = curv_executable()
    if exe is None:
        return _row(entry, "failed", INTERNAL,
                    f"worker {host}: the curv package has no curv command beside it (install "
                    "curv on every worker, or set CURV_EXE there)")
    try:
        st = os.stat(entry["input"])
    except OSError as error:
        return _row(entry, "failed", FAILED,
                    f"{entry['input']}: not visible on worker {host} ({error.strerror}): the "
                    "inputs must be at the same path on every worker (a shared file system)")
    stamp = (st.st_size, _utc(st.st_mtime_ns // 10**9, st.st_mtime_ns % 10**9))
    for output in entry["outputs"]:
        folder = (Path(out_dir) / output.rstrip("/")).parent
        try:
            folder.mkdir(parents=True, exist_ok=True)
        except OSError as error:
            return _row(entry, "failed", FAILED,
                        f"{folder}: cannot create the folder on worker {host}: {error.strerror}",
                        stamp=stamp)
    argv = [exe] + entry["argv"]
    if entry.get("threads"):  # this machine's cores shared among the worker threads on it
        slots = 1
        try:
            from distributed import get_worker
            from distributed.comm import get_address_host
            worker = get_worker()
            slots = (host_slots or {}).get(get_address_host(worker.address), worker.state.nthreads)
        except (ImportError, ValueError, AttributeError):
            pass
        argv += ["--threads", str(max(1, (os.cpu_count() or 1) // max(1, slots)))]
    with tempfile.TemporaryFile() as err:
        start = time.monotonic()
        proc = subprocess.Popen(argv, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                stderr=err)
        _, status, usage = os.wait4(proc.pid, 0)
        proc.returncode = 0  # reaped here (for its rusage), not by Popen
        seconds = time.monotonic() - start
        code = (128 + os.WTERMSIG(status)) if os.WIFSIGNALED(status) else os.WEXITSTATUS(status)
        message = ""
        if code != 0:
            err.seek(max(0, err.seek(0, os.SEEK_END) - 8192))
            message = _failure_message(err.read().decode("utf-8", "replace"), code)
            if code == FAILED and "o space left" in message:
                message += f" (worker {host})"
    return _row(entry, "ok" if code == 0 else "failed", code, message, seconds, usage.ru_maxrss,
                stamp)


def _curv(exe, args):
    proc = subprocess.run([exe, "batch"] + args, stdin=subprocess.DEVNULL, capture_output=True,
                          text=True)
    if proc.returncode != 0:
        message = proc.stderr.strip().splitlines()[-1] if proc.stderr.strip() else ""
        message = message[len("curv: error: "):] if message.startswith("curv: error: ") else message
        raise BatchError(message or f"curv batch exited with {proc.returncode}",
                         proc.returncode if proc.returncode in (USAGE, FAILED, INTERNAL)
                         else INTERNAL)
    return proc.stdout


def _task_error_message(error, host_hint=""):
    """A clear message for an exception a task raised on its worker (or that Dask raised for it)."""
    name = type(error).__name__
    text = str(error)
    if isinstance(error, ImportError) or "No module named" in text:
        return (f"a worker cannot import the curv package ({name}: {text}): install curv on "
                "every worker (the same version), or start dask-worker with a PYTHONPATH "
                "holding it")
    if name == "KilledWorker":
        return f"its workers died while running it ({text})"
    return f"{name}: {text}"


class _Progress:
    def __init__(self, total, quiet):
        self.total, self.quiet, self.done, self.failed = total, quiet, 0, 0
        self.start = time.monotonic()
        self.width = len(str(total))

    def finished(self, row):
        self.done += 1
        ok = row["status"] == "ok"
        self.failed += not ok
        elapsed = time.monotonic() - self.start
        per_min = 60.0 * self.done / elapsed if elapsed > 0 else 0.0
        eta = (self.total - self.done) * elapsed / self.done
        rate = f"{per_min:.1f} items/min, ETA {int(eta // 60)}:{int(eta % 60):02d}"
        if not self.quiet:
            print(f"[{self.done:{self.width}d}/{self.total}] {'ok' if ok else 'FAILED'} "
                  f"{row['item']} ({row['task']}) {row['seconds']:.1f} s, "
                  f"{row['peak_rss_kib'] // 1024} MB{'' if ok else ': ' + row['message']} | {rate}",
                  file=sys.stderr, flush=True)
        elif not ok:
            print(f"batch: failed: {row['item']} ({row['task']}): {row['message']}",
                  file=sys.stderr, flush=True)


def _require_distributed():
    try:
        import distributed
    except ImportError as error:
        raise BatchError(f"Dask distributed is not installed ({error}); on Debian: apt-get "
                         "install python3-distributed", USAGE) from error
    return distributed


def _connect(scheduler, workers, timeout):
    _require_distributed()
    from distributed import Client, LocalCluster

    if scheduler:
        try:
            return Client(scheduler, timeout=timeout), None
        except (OSError, TimeoutError) as error:
            raise BatchError(f"cannot reach the Dask scheduler at {scheduler} within {timeout} s "
                             f"({type(error).__name__}: {error}); is dask-scheduler running "
                             "there and its port open?", FAILED) from error
    cluster = LocalCluster(n_workers=workers or os.cpu_count() or 1, threads_per_worker=1,
                           processes=True, dashboard_address=None, host="127.0.0.1",
                           local_directory=tempfile.gettempdir())  # not the current folder
    return Client(cluster, timeout=timeout), cluster


def batch(sources, task=None, out=None, options=(), outputs=None, scheduler=None, workers=None,
          force=False, dry_run=False, quiet=False, timeout=10.0):
    """Runs `curv batch` over `sources` (folders, globs, manifests, files) into the output tree
    `out` on a Dask cluster: the scheduler at `scheduler` ("tcp://host:8786"), else a local
    cluster of `workers` worker processes (default: one per core). `task`, `options` (the task's
    options, words), `outputs` (a list or a comma-separated text), `force` and `dry_run` are
    those of `curv batch`. Returns the results rows (dicts with the fields of results.jsonl) of
    the items of `sources`, sorted by item and task (with `dry_run`: the plan, nothing done).
    Raises BatchError with the exit code of `curv batch` (1 usage, 2 unreachable scheduler or
    unwritable output tree, 3 internal); an item that fails is a row with status "failed"."""
    if out is None:
        raise BatchError("out: the output tree is required", USAGE)
    if isinstance(sources, (str, os.PathLike)):
        sources = [sources]
    if workers is not None and (workers < 1 or workers > 1024):
        raise BatchError("workers: expected 1 to 1024 worker processes", USAGE)
    exe = _require_executable()
    out_dir = os.path.abspath(out)
    args = [os.fspath(s) for s in sources] + ["-o", out_dir]
    if task:
        args += ["--task", task]
    if outputs:
        args += ["--outputs", outputs if isinstance(outputs, str) else ",".join(outputs)]
    if force:
        args.append("--force")
    words = ["--"] + [str(w) for w in options] if options else []
    plan = [json.loads(line) for line in _curv(exe, args + ["--plan"] + words).splitlines()]
    if dry_run:
        return plan
    _require_distributed()  # before anything is written
    try:
        os.makedirs(out_dir, exist_ok=True)
    except OSError as error:
        raise BatchError(f"{out_dir}: cannot create the output folder: {error.strerror}") from error
    _curv(exe, args + ["--rewrite-results"] + words)  # drops the lines a crash cut
    todo = [e for e in plan if e["action"] == "run"]
    rows = {}
    fatal = None
    lock_path = os.path.join(out_dir, ".batch.lock")
    try:
        lock = os.open(lock_path, os.O_RDWR | os.O_CREAT | os.O_CLOEXEC, 0o666)
    except OSError as error:
        raise BatchError(f"{lock_path}: cannot create the lock: {error.strerror}") from error
    try:
        try:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError as error:
            if error.errno in (errno.EWOULDBLOCK, errno.EAGAIN):
                raise BatchError(f"{out_dir}: another curv batch is writing this output tree "
                                 "(it holds .batch.lock)") from error
            raise BatchError(f"{lock_path}: cannot lock: {error.strerror}") from error
        if todo:
            fatal = _run(todo, out_dir, rows, scheduler, workers, timeout, quiet)
    finally:
        os.close(lock)
    _curv(exe, args + ["--rewrite-results"] + words)
    if fatal:
        raise BatchError(f"{fatal}: the batch stopped")
    keys = {(e["item"], e["task"]) for e in plan}
    table = {}
    with open(os.path.join(out_dir, "results.jsonl"), encoding="utf-8") as f:
        for line in f:
            row = json.loads(line)
            if (row["item"], row["task"]) in keys:
                table[(row["item"], row["task"])] = row
    if not quiet:
        done = len(rows)
        failed = sum(r["status"] != "ok" for r in rows.values())
        print(f"batch: {done} done ({done - failed} ok, {failed} failed), "
              f"{len(plan) - len(todo)} skipped as done before; results: "
              f"{os.path.join(out_dir, 'results.csv')}", file=sys.stderr)
    return [table[k] for k in sorted(table)]


def _run(todo, out_dir, rows, scheduler, workers, timeout, quiet):
    """Runs the items on the cluster, appending each finished item's row to results.jsonl (synced)
    as its future completes: one row per item whatever Dask reran. Returns why the batch stopped,
    or None."""
    client, cluster = _connect(scheduler, workers, timeout)
    journal_path = os.path.join(out_dir, "results.jsonl")
    progress = _Progress(len(todo), quiet)
    fatal = None
    try:
        from distributed import as_completed
        host_slots = {}
        for worker in client.scheduler_info().get("workers", {}).values():
            host_slots[worker["host"]] = host_slots.get(worker["host"], 0) + worker["nthreads"]
        if not quiet:
            n = len(client.scheduler_info().get("workers", {}))
            print(f"batch: {len(todo)} items to do on {n} Dask workers "
                  f"({scheduler or 'a local cluster'}) -> {out_dir}", file=sys.stderr, flush=True)
        futures = {}
        for entry in todo:
            future = client.submit(run_item, entry, out_dir, host_slots, pure=False,
                                   key=f"curv-batch-{entry['task']}-{entry['item']}-{os.getpid()}"
                                       f"-{time.time_ns()}")
            futures[future] = entry
        with open(journal_path, "a", encoding="utf-8") as journal:
            for future in as_completed(futures):
                entry = futures[future]
                try:
                    row = future.result()
                except Exception as error:  # the task could not run on its worker
                    row = _row(entry, "failed", FAILED, _task_error_message(error))
                key = (row["item"], row["task"])
                if key in rows:
                    continue  # never two rows of one item
                rows[key] = row
                if fatal is None:
                    try:
                        journal.write(json.dumps(row, ensure_ascii=False) + "\n")
                        journal.flush()
                        os.fsync(journal.fileno())
                    except OSError as error:
                        fatal = f"{journal_path}: write failed: {error.strerror}"
                        for f in futures:
                            f.cancel()
                progress.finished(row)
                if fatal:
                    break
    except KeyboardInterrupt:
        raise BatchError("interrupted", 128 + signal.SIGINT) from None
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    return fatal


def main(argv=None):
    """The command line: `curv batch`'s flags plus --scheduler and --workers; exit codes 0 every
    item ok, 1 usage, 2 an item failed or the cluster or output tree cannot be used, 3 internal."""
    args = sys.argv[1:] if argv is None else list(argv)
    words = []
    if "--" in args:
        cut = args.index("--")
        args, words = args[:cut], args[cut + 1:]
    parser = argparse.ArgumentParser(
        prog="python3 -m curv.batch",
        description="curv batch on a Dask distributed cluster (the same items, outputs and "
                    "results table as `curv batch`).",
        epilog="Exit codes: 0 every item ok, 1 usage, 2 an item failed or the cluster or output "
               "tree cannot be used, 3 internal failure.")
    parser.add_argument("sources", nargs="+", help="folders, globs, manifests or input files")
    parser.add_argument("-o", "--output", required=True, help="the output tree")
    parser.add_argument("-t", "--task", help="estimate, segment, render or compare")
    parser.add_argument("--outputs", help="the task's outputs, comma-separated")
    parser.add_argument("--force", action="store_true", help="do every item again")
    parser.add_argument("--dry-run", action="store_true",
                        help="print what a run would do (run or skip, item, task, why) and do "
                             "nothing")
    parser.add_argument("--scheduler", metavar="ADDRESS",
                        help="the dask-scheduler's address (tcp://host:8786); default: a local "
                             "cluster")
    parser.add_argument("--workers", type=int, metavar="N",
                        help="worker processes of the local cluster (default: one per core)")
    parser.add_argument("--timeout", type=float, default=10.0,
                        help="seconds to wait for the scheduler (default 10)")
    parser.add_argument("-q", "--quiet", action="store_true", help="print failures only")
    try:
        a = parser.parse_args(args)
    except SystemExit as stop:
        return USAGE if stop.code else OK
    if a.scheduler and a.workers:
        print("curv: error: --scheduler and --workers: give one (the scheduler's workers are "
              "its own)", file=sys.stderr)
        return USAGE
    try:
        rows = batch(a.sources, task=a.task, out=a.output, options=words, outputs=a.outputs,
                     scheduler=a.scheduler, workers=a.workers, force=a.force,
                     dry_run=a.dry_run, quiet=a.quiet, timeout=a.timeout)
    except BatchError as error:
        print(f"curv: error: {error}", file=sys.stderr)
        return error.exit_code
    if a.dry_run:
        for e in rows:
            print(f"{e['action']}\t{e['item']}\t{e['task']}\t{e['reason']}")
        return OK
    return OK if all(r["status"] == "ok" for r in rows) else FAILED


class _CallableModule(types.ModuleType):
    """`curv.batch` is this module and `curv.batch(...)` its function batch()."""

    def __call__(self, *args, **kwargs):
        return batch(*args, **kwargs)


if __name__ == "__main__":
    from curv.batch import main as _main  # the module's own functions, which workers import

    sys.exit(_main())
else:
    sys.modules[__name__].__class__ = _CallableModule
