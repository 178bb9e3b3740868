"""curv.batch on a Dask distributed cluster: the items, outputs and results table of `curv batch`,
each item exactly once when a worker dies mid-run, and clear messages for what a cluster gets
wrong. A scheduler and workers run as subprocesses on 127.0.0.1 (random free ports)."""

import filecmp
import json
import os
import re
import resource
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

distributed = pytest.importorskip(
    "distributed", reason="Dask distributed is not installed (Debian: python3-distributed): the "
                          "tests of curv.batch on a cluster are skipped")

import curv  # noqa: E402  (after the skip: curv.batch is the module, callable)

STARTUP_SECONDS = 20  # a scheduler or worker that is not up by then fails the test
RUN_SECONDS = 40      # a batch that has not ended by then fails the test


TEST_SECONDS = 60     # any test still running by then is stopped and fails


@pytest.fixture(autouse=True)
def hard_timeout():
    def expired(signum, frame):
        raise TimeoutError(f"the test ran longer than {TEST_SECONDS} s")

    previous = signal.signal(signal.SIGALRM, expired)
    signal.alarm(TEST_SECONDS)
    yield
    signal.alarm(0)
    signal.signal(signal.SIGALRM, previous)


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Cluster:
    """A dask-scheduler and dask-workers (no nanny: a killed worker stays dead) on 127.0.0.1."""

    def __init__(self, tmp_path):
        self.port = free_port()
        self.address = f"tcp://127.0.0.1:{self.port}"
        self.tmp = tmp_path
        self.procs = []
        self.workers = []
        self.scheduler = self._start("scheduler", [
            "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1", "--port",
            str(self.port), "--no-dashboard"], os.environ.copy())

    def _start(self, name, args, env, preexec=None):
        log = open(self.tmp / f"{name}.log", "wb")
        proc = subprocess.Popen([sys.executable] + args, env=env, stdout=log,
                                stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                                preexec_fn=preexec)
        self.procs.append(proc)
        return proc

    def add_worker(self, env=None, preexec=None):
        name = f"worker{len(self.workers)}"
        proc = self._start(name, [
            "-m", "distributed.cli.dask_worker", self.address, "--host", "127.0.0.1",
            "--nthreads", "1", "--no-nanny", "--no-dashboard", "--name", name,
            "--death-timeout", str(STARTUP_SECONDS)], env or os.environ.copy(), preexec)
        self.workers.append(proc)
        return proc

    def wait_for_workers(self, n):
        with distributed.Client(self.address, timeout=STARTUP_SECONDS) as client:
            client.wait_for_workers(n, timeout=STARTUP_SECONDS)

    def close(self):
        for proc in reversed(self.procs):
            if proc.poll() is None:
                proc.kill()
            proc.wait(timeout=10)


@pytest.fixture
def cluster(tmp_path):
    c = Cluster(tmp_path)
    yield c
    c.close()


@pytest.fixture(scope="module")
def corpus(tmp_path_factory, curv_exe, examples):
    """Seven meshes in two folders: analytic surfaces and the fandisk."""
    root = tmp_path_factory.mktemp("corpus")
    (root / "parts").mkdir()
    (root / "fandisk.off").write_bytes((examples / "fandisk.off").read_bytes())
    for i, (surface, n) in enumerate([("sphere", 2000), ("torus", 2500), ("ellipsoid", 2000),
                                      ("helicoid", 2000), ("gaussian-bump", 2500),
                                      ("monkey-saddle", 2000)]):
        where = root / ("parts" if i % 2 else "") / f"{surface}.off"
        subprocess.run([str(curv_exe), "generate", "-s", surface, "-n", str(n), "-o", str(where),
                        "-q"], check=True)
    return root


TASK = ["--task", "estimate", "--outputs", "ply,csv"]
OPTIONS = ["--method", "robust"]


@pytest.fixture(scope="module")
def serial(tmp_path_factory, curv_exe, corpus):
    """The serial `curv batch` run the cluster runs must agree with."""
    out = tmp_path_factory.mktemp("serial")
    subprocess.run([str(curv_exe), "batch", str(corpus), "-o", str(out), *TASK, "-q", "--",
                    *OPTIONS], check=True)
    return out


def output_files(out):
    return sorted(str(p.relative_to(out)) for p in out.rglob("*")
                  if p.is_file() and not p.name.startswith(("results.", ".batch")))


def assert_same_outputs(a, b):
    files = output_files(a)
    assert files and files == output_files(b)
    _, mismatch, errors = filecmp.cmpfiles(a, b, files, shallow=False)
    assert not mismatch and not errors


def rows_of(out):
    return [json.loads(line) for line in (out / "results.jsonl").read_text().splitlines()]


def test_a_killed_worker_leaves_every_item_done_exactly_once(cluster, corpus, serial, curv_exe,
                                                             tmp_path):
    cluster.add_worker()
    cluster.add_worker()
    cluster.wait_for_workers(2)
    out = tmp_path / "out"
    run = subprocess.Popen([sys.executable, "-m", "curv.batch", str(corpus), "-o", str(out),
                            *TASK, "--scheduler", cluster.address, "--", *OPTIONS],
                           stderr=subprocess.PIPE, text=True)
    lines = []
    killed = False
    try:
        for line in run.stderr:  # a line per finished item
            lines.append(line)
            if not killed and line.startswith("[1/"):
                cluster.workers[0].send_signal(signal.SIGKILL)
                killed = True
        assert run.wait(timeout=RUN_SECONDS) == 0, "".join(lines)
    finally:
        if run.poll() is None:
            run.kill()
            run.wait()
    assert killed and cluster.workers[0].wait(timeout=5) == -signal.SIGKILL
    # It died with work assigned, which the other worker did again.
    log = (tmp_path / "scheduler.log").read_text()
    assert re.search(r"Remove worker .*name: worker0, .*processing: [1-9]", log), log
    n = len(list(corpus.rglob("*.off")))
    assert sum(line.startswith("[") for line in lines) == n, "".join(lines)
    rows = rows_of(out)
    assert len(rows) == n and len({(r["item"], r["task"]) for r in rows}) == n
    assert all(r["status"] == "ok" and r["exit_code"] == 0 for r in rows), rows
    assert_same_outputs(serial, out)
    # The table is curv batch's: a local rerun finds every item done.
    plan = subprocess.run([str(curv_exe), "batch", str(corpus), "-o", str(out), *TASK,
                           "--dry-run", "--", *OPTIONS], capture_output=True, text=True,
                          check=True).stdout.splitlines()
    assert len(plan) == n and all(line.startswith("skip\t") for line in plan), plan


def test_a_local_cluster_resumes_a_local_batch(corpus, serial, curv_exe, tmp_path):
    out = tmp_path / "out"
    # curv batch does the sphere first; the local cluster does the rest and skips it.
    subprocess.run([str(curv_exe), "batch", str(corpus / "sphere.off"), "-o", str(out), *TASK,
                    "-q", "--", *OPTIONS], check=True)
    sphere = rows_of(out)
    assert [r["item"] for r in sphere] == ["sphere"]
    rows = curv.batch([str(corpus / "sphere.off"), str(corpus)], out=out, task="estimate",
                      outputs="ply,csv", options=OPTIONS, workers=2, quiet=True)
    n = len(list(corpus.rglob("*.off")))
    assert len(rows) == n and all(r["status"] == "ok" for r in rows)
    assert [r for r in rows if r["item"] == "sphere"] == sphere  # skipped, its row kept
    assert_same_outputs(serial, out)


def test_an_unreachable_scheduler_is_a_clear_error(corpus, tmp_path):
    address = f"tcp://127.0.0.1:{free_port()}"
    start = time.monotonic()
    with pytest.raises(curv.batch.BatchError, match="cannot reach the Dask scheduler at "
                                                    + address) as error:
        curv.batch(str(corpus / "sphere.off"), task="estimate", out=tmp_path / "out",
                   scheduler=address, timeout=1, quiet=True)
    assert error.value.exit_code == 2 and time.monotonic() - start < 15
    cli = subprocess.run([sys.executable, "-m", "curv.batch", str(corpus / "sphere.off"), "-o",
                          str(tmp_path / "out"), "--task", "estimate", "--scheduler", address,
                          "--timeout", "1"], capture_output=True, text=True)
    assert cli.returncode == 2 and "cannot reach the Dask scheduler" in cli.stderr


def test_usage_errors_are_curv_batchs(corpus, tmp_path):
    cli = subprocess.run([sys.executable, "-m", "curv.batch", str(corpus), "-o",
                          str(tmp_path / "out"), "--task", "estimate", "--", "--no-such-flag"],
                         capture_output=True, text=True)
    assert cli.returncode == 1 and "--no-such-flag" in cli.stderr
    assert not (tmp_path / "out").exists()


def test_an_input_a_worker_cannot_see_fails_its_item_clearly(corpus, curv_exe, tmp_path):
    plan = subprocess.run([str(curv_exe), "batch", str(corpus / "sphere.off"), "-o",
                           str(tmp_path / "out"), "--task", "estimate", "--plan"],
                          capture_output=True, text=True, check=True).stdout.splitlines()
    entry = json.loads(plan[0])
    entry["input"] = str(tmp_path / "elsewhere" / "sphere.off")  # as a worker would not see it
    row = curv.batch.run_item(entry, str(tmp_path / "out"))
    assert row["status"] == "failed" and row["exit_code"] == 2
    assert "not visible on worker" in row["message"] and entry["input"] in row["message"]
    assert "shared file system" in row["message"]


def test_a_worker_without_the_package_fails_each_item_clearly(cluster, corpus, tmp_path):
    env = os.environ.copy()
    env["PYTHONPATH"] = ""  # the build's package is not on this worker's path
    cluster.add_worker(env)
    cluster.wait_for_workers(1)
    out = tmp_path / "out"
    rows = curv.batch(str(corpus / "parts"), task="estimate", out=out,
                      scheduler=cluster.address, quiet=True)
    assert len(rows) == len(list((corpus / "parts").glob("*.off")))
    for r in rows:
        assert r["status"] == "failed", r
        assert "cannot import the curv package" in r["message"], r["message"]
    assert not output_files(out)


def limit_file_size():
    """A full disk as a worker's tasks see it: writes beyond 4 KiB fail (EFBIG, not SIGXFSZ)."""
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    resource.setrlimit(resource.RLIMIT_FSIZE, (4096, 4096))


def test_a_full_disk_on_a_worker_fails_its_items_and_names_the_file(cluster, corpus, tmp_path):
    cluster.add_worker(preexec=limit_file_size)
    cluster.wait_for_workers(1)
    out = tmp_path / "out"
    rows = curv.batch(str(corpus / "sphere.off"), task="estimate", out=out,
                      scheduler=cluster.address, quiet=True)
    assert [r["status"] for r in rows] == ["failed"]
    assert rows[0]["exit_code"] == 2 and str(out / "sphere.ply") in rows[0]["message"], rows
    assert not (out / "sphere.ply").exists()  # nothing partial
