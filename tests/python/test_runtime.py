"""How the bindings run: results independent of the thread count, the GIL released during the
long calls, progress reporting, read-only zero-copy arrays that outlive their owners."""

import gc
import sys
import threading
import time

import numpy as np
import pytest

import curv

# ---------------------------------------------------------------- threads


def test_estimate_is_independent_of_threads(fandisk, generated):
    noisy = generated("torus", "irregular", 5000, 0.2).surface  # noise: IRLS works harder
    for surface in (fandisk, noisy):
        one = curv.estimate(surface, method="robust", derivatives=True, threads=1)
        two = curv.estimate(surface, method="robust", derivatives=True, threads=2)
        for name in ("k1", "k2", "d1", "d2", "normals", "derivatives", "status", "se_k1",
                     "se_k2"):
            assert np.array_equal(getattr(one, name), getattr(two, name)), name


def test_segment_is_independent_of_threads(fandisk):
    one = curv.segment(fandisk, threads=1)
    assert np.array_equal(one, curv.segment(fandisk, threads=2))
    assert len(np.unique(one)) > 1


def test_render_is_independent_of_threads(fandisk):
    one = curv.render(fandisk, size="160x120", threads=1)
    assert np.array_equal(one, curv.render(fandisk, size="160x120", threads=2))

# ---------------------------------------------------------------- GIL


# A Python thread that only counts runs ~10^6-10^7 increments a second whenever it holds the GIL.
# If a native call keeps the GIL, the counter stalls for the whole call (the longest pause it
# sees is the call's length); if the call releases it, the counter keeps going, pausing no longer
# than the interpreter's switch interval (5 ms) plus the scheduler's slices. A count alone can
# mislead: the spinner also runs for a switch interval before the call starts (~2*10^4 increments
# measured with a GIL-holding builtin), hence the longest pause as well.
MIN_INCREMENTS = 1000
MAX_PAUSE_SHARE = 0.25  # of the call's duration


def increments_during(call):
    """(increments while `call` ran, the spinner's longest pause then, the call's duration)."""
    state = {"count": 0, "pause": 0.0, "inside": False}
    stop = threading.Event()
    running = threading.Event()

    def spin():
        last = time.perf_counter()
        running.set()
        while not stop.is_set():
            now = time.perf_counter()
            if state["inside"]:
                state["count"] += 1
                state["pause"] = max(state["pause"], now - last)
            last = now

    spinner = threading.Thread(target=spin, daemon=True)
    spinner.start()
    running.wait()
    try:
        start = time.perf_counter()
        state["inside"] = True
        call()
        state["inside"] = False
        elapsed = time.perf_counter() - start
    finally:
        state["inside"] = False
        stop.set()
        spinner.join()
    return state["count"], state["pause"], elapsed


def assert_gil_released(what, call):
    count, pause, elapsed = increments_during(call)
    assert elapsed > 0.1, f"{what}: the call ({elapsed:.2f} s) is too short to tell"
    assert count > MIN_INCREMENTS and pause < MAX_PAUSE_SHARE * elapsed, (
        f"{what}: {count} increments in {elapsed:.2f} s, longest pause {pause:.3f} s: "
        "the GIL was held")


@pytest.fixture(scope="module")
def big_torus():
    return curv.generate(surface="torus", vertices=200000).surface


def test_gil_released_during_estimate(big_torus):
    assert big_torus.num_vertices >= 190000
    # threads=1 leaves the second core to the counting thread: its pauses are then the GIL's.
    assert_gil_released("estimate", lambda: curv.estimate(big_torus, method="robust", threads=1))


def test_gil_released_during_segment_and_render(examples):
    nefertiti = curv.read(str(examples / "nefertiti_lowres.obj"))
    assert_gil_released("segment", lambda: curv.segment(nefertiti, method="rusinkiewicz",
                                                        threads=1))
    assert_gil_released("render", lambda: curv.render(nefertiti, method="rusinkiewicz",
                                                      size="400x320", supersample=2,
                                                      threads=1))


def test_gil_check_detects_a_held_gil():
    """The check itself must be able to fail: sum() over a range keeps the GIL throughout."""
    count, pause, elapsed = increments_during(lambda: sum(range(10 ** 8)))
    assert elapsed > 0.1 and pause > 0.5 * elapsed, (count, pause, elapsed)

# ---------------------------------------------------------------- progress


def check_fractions(fractions, what):
    assert fractions, f"{what}: the callback was never called"
    assert all(isinstance(f, float) for f in fractions), f"{what}: fractions must be floats"
    assert all(0.0 <= f <= 1.0 for f in fractions), f"{what}: {min(fractions)}..{max(fractions)}"
    assert all(a <= b for a, b in zip(fractions, fractions[1:])), f"{what}: not nondecreasing"
    assert fractions[-1] >= 0.99, f"{what}: ends at {fractions[-1]}"


def test_progress_callback(fandisk):
    calls = (
        ("estimate", lambda p: curv.estimate(fandisk, progress=p), lambda r: r.k1),
        ("segment", lambda p: curv.segment(fandisk, method="rusinkiewicz", progress=p),
         np.asarray),
        ("render", lambda p: curv.render(fandisk, method="rusinkiewicz", size="120x90",
                                         progress=p), np.asarray),
    )
    for what, call, values in calls:
        fractions = []
        result = call(fractions.append)
        check_fractions(fractions, what)
        # Watching must not change the result.
        assert np.array_equal(values(call(None)), values(result)), what


def test_progress_callback_exception_propagates(fandisk):
    class Stop(Exception):
        pass

    def stop(fraction):
        raise Stop(fraction)

    with pytest.raises((Stop, curv.CurvError)):
        curv.estimate(fandisk, progress=stop)
    # The module keeps working afterwards.
    assert curv.estimate(fandisk, method="rusinkiewicz").ok.any()


def test_progress_true_with_tqdm(fandisk, capsys):
    pytest.importorskip("tqdm", reason="tqdm is not installed: the tqdm bar is not exercised")
    result = curv.estimate(fandisk, method="rusinkiewicz", progress=True)
    assert "100%" in capsys.readouterr().err, "no tqdm bar reached 100% on stderr"
    assert np.array_equal(result.k1, curv.estimate(fandisk, method="rusinkiewicz").k1)


def test_progress_true_without_tqdm(fandisk, monkeypatch):
    """progress=True must work where tqdm is not installed: hide it (None in sys.modules makes
    `import tqdm` raise ImportError)."""
    for name in [m for m in sys.modules if m == "tqdm" or m.startswith("tqdm.")]:
        monkeypatch.delitem(sys.modules, name)
    monkeypatch.setitem(sys.modules, "tqdm", None)
    monkeypatch.setitem(sys.modules, "tqdm.auto", None)
    result = curv.estimate(fandisk, method="rusinkiewicz", progress=True)
    assert len(result) == fandisk.num_vertices
    assert curv.segment(fandisk, method="rusinkiewicz", progress=True).shape == (
        fandisk.input_face_count,)

# ---------------------------------------------------------------- memory


def churn():
    """Free and reuse memory so that a dangling array would show other numbers."""
    gc.collect()
    for seed in range(3):
        g = curv.generate(surface="sphere", vertices=3000, seed=seed + 11)
        curv.estimate(g.surface, method="rusinkiewicz")
        del g
    _ = [np.full(1 << 16, 7.0) for _ in range(32)]
    gc.collect()


def test_surface_arrays_are_readonly_views(fandisk):
    for name in ("V", "F", "face_source"):
        array = getattr(fandisk, name)
        assert not array.flags.writeable, f"Surface.{name} must be read-only"
        with pytest.raises(ValueError):
            array[0] = 0
    # Zero-copy: two reads of .V are views of the same memory, not fresh copies.
    assert np.shares_memory(fandisk.V, fandisk.V)
    assert fandisk.V.__array_interface__["data"][0] == fandisk.V.__array_interface__["data"][0]
    V, F = fandisk.arrays()
    assert np.shares_memory(V, fandisk.V) and np.shares_memory(F, fandisk.F)


def test_surface_from_arrays_is_independent_of_callers_array(icosphere):
    """Editing the caller's array afterwards must not reach into the surface (or its results)."""
    V, F = icosphere(2)
    V = V.copy()
    s = curv.Surface.from_arrays(V, F)
    kept = s.V.copy()
    V *= 2.0
    assert np.array_equal(s.V, kept)


def test_arrays_outlive_their_owners(examples):
    surface = curv.read(str(examples / "fandisk.off"))
    V = surface.V
    V_copy = V.copy()
    result = curv.estimate(surface, derivatives=True)
    k1, d1, status, derivatives, se = (result.k1, result.d1, result.status, result.derivatives,
                                       result.se_k1)
    copies = [a.copy() for a in (k1, d1, status, derivatives, se)]
    g = curv.generate(surface="torus", vertices=2000)
    truth_k2, regions = g.truth.k2, g.regions
    truth_copy, regions_copy = truth_k2.copy(), regions.copy()
    image = curv.render(surface, size="80x60")
    pixels = np.asarray(image).copy()
    del surface, result, g
    churn()
    assert np.array_equal(V, V_copy)
    for array, copy in zip((k1, d1, status, derivatives, se), copies):
        assert np.array_equal(array, copy)
    assert np.array_equal(truth_k2, truth_copy) and np.array_equal(regions, regions_copy)
    assert np.array_equal(image, pixels)


def test_result_outlives_surface(examples):
    """The result keeps what it needs; deleting the surface first is allowed."""
    surface = curv.read(str(examples / "fandisk.off"))
    result = curv.estimate(surface, method="cubic")
    expected = result.k1.copy()
    del surface
    churn()
    assert np.array_equal(result.k1, expected)
    assert len(result) == expected.shape[0]
