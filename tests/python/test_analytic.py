"""Accuracy against analytic truth: curv.generate's sphere and torus (whose truth is first checked
against the closed forms), a numpy-built sphere through principal_curvature, scale and rotation
covariance, conventions, and curv.evaluate.

Tolerances: the estimator is deterministic, so each bound below is the value measured on this
exact mesh (given in the comment) with some headroom, never raised to hide a regression."""

import numpy as np
import pytest

import curv

# The torus of curv.generate (README: R = 4, r = 1) and the unit sphere.
TORUS_R, TORUS_r = 4.0, 1.0

# Per-vertex |k - k*| over interior vertices of 10000-vertex meshes, robust defaults.
# (rms, p99) bounds; measured values in the comments (k1 / k2).
ROBUST_BOUNDS = {
    # measured rms 0.00157 / 0.00171, p99 0.00438 / 0.00477
    ("sphere", "regular"): (0.0025, 0.0065),
    # measured rms 0.0099 / 0.0077, p99 0.0289 / 0.0227
    ("sphere", "irregular"): (0.014, 0.040),
    # measured rms 0.00154 / 0.00127, p99 0.0051 / 0.0026
    ("torus", "regular"): (0.0025, 0.0075),
    # measured rms 0.0129 / 0.0108, p99 0.0372 / 0.0323
    ("torus", "irregular"): (0.018, 0.050),
}

# (mean, p99) bounds of the normal error in degrees; measured values at the assertion.
NORMAL_ERROR_BOUNDS_DEG = {
    ("sphere", "regular"): (0.02, 0.06),
    ("sphere", "irregular"): (0.09, 0.3),
    ("torus", "regular"): (0.07, 0.11),
    ("torus", "irregular"): (0.5, 1.3),
}

CASES = sorted(ROBUST_BOUNDS)


def errors_on_interior(result, truth):
    """|k1 - k1*|, |k2 - k2*| on interior vertices; asserts every interior vertex has an estimate
    (a smooth closed analytic surface leaves the estimator no excuse)."""
    interior = np.asarray(truth.interior, dtype=bool)
    missing = interior & ~result.ok
    assert not missing.any(), (
        f"{missing.sum()} interior vertices without an estimate, statuses "
        f"{sorted(set(np.asarray(result.status_names)[missing]))}")
    return (np.abs(result.k1 - truth.k1)[interior], np.abs(result.k2 - truth.k2)[interior])


def rms(x):
    return float(np.sqrt(np.mean(np.square(x))))


@pytest.mark.parametrize("surface, tessellation", CASES)
def test_generated_truth_matches_closed_form(generated, surface, tessellation):
    """The truth that the accuracy tests lean on, checked against the formulas themselves."""
    g = generated(surface, tessellation)
    V, t = g.surface.V, g.truth
    n = g.surface.num_vertices
    assert 5000 <= n <= 20000
    assert t.k1.shape == t.k2.shape == (n,) and t.normals.shape == t.d1.shape == (n, 3)
    assert t.derivatives.shape == (n, 4) and t.derivatives_valid.shape == (n,)
    assert g.regions.shape == (g.surface.num_faces,) and g.regions.dtype == np.int32
    assert np.asarray(t.interior).all(), "closed surfaces have no boundary vertices"
    if surface == "sphere":
        np.testing.assert_allclose(np.linalg.norm(V, axis=1), 1.0, atol=1e-12)
        np.testing.assert_allclose(t.k1, 1.0, atol=1e-12)
        np.testing.assert_allclose(t.k2, 1.0, atol=1e-12)
        np.testing.assert_allclose(t.normals, V, atol=1e-12)
    else:
        rho = np.hypot(V[:, 0], V[:, 1])
        np.testing.assert_allclose((rho - TORUS_R) ** 2 + V[:, 2] ** 2, TORUS_r ** 2, atol=1e-12)
        cos_t = (rho - TORUS_R) / TORUS_r
        np.testing.assert_allclose(t.k1, 1.0 / TORUS_r, atol=1e-9)
        np.testing.assert_allclose(t.k2, cos_t / (TORUS_R + TORUS_r * cos_t), atol=1e-9)
        normal = np.column_stack([cos_t * V[:, 0] / rho, cos_t * V[:, 1] / rho, V[:, 2] / TORUS_r])
        np.testing.assert_allclose(t.normals, normal, atol=1e-9)
        # d1 (k1 = 1) runs around the tube: orthogonal to the azimuthal direction.
        azimuth = np.column_stack([-V[:, 1] / rho, V[:, 0] / rho, np.zeros(n)])
        np.testing.assert_allclose(np.einsum("ij,ij->i", t.d1, azimuth), 0.0, atol=1e-9)


@pytest.mark.parametrize("surface, tessellation", CASES)
def test_robust_matches_analytic_truth(generated, surface, tessellation):
    g = generated(surface, tessellation)
    result = curv.estimate(g.surface)
    assert len(result) == g.surface.num_vertices and result.method == "robust"
    e1, e2 = errors_on_interior(result, g.truth)
    rms_bound, p99_bound = ROBUST_BOUNDS[surface, tessellation]
    for name, e in (("k1", e1), ("k2", e2)):
        assert rms(e) < rms_bound, f"RMS error of {name} {rms(e):.4g} >= {rms_bound}"
        p99 = float(np.percentile(e, 99))
        assert p99 < p99_bound, f"99th percentile error of {name} {p99:.4g} >= {p99_bound}"
    # The same numbers through curv.evaluate, whose definitions (accuracy.h) are "over interior
    # vertices with an estimate": here all of them.
    stats = curv.evaluate(result, g.truth)
    assert stats["vertices"] == int(np.sum(g.truth.interior)) and stats["failed"] == 0
    assert stats["rms_k1"] == pytest.approx(rms(e1), rel=1e-9)
    assert stats["rms_k2"] == pytest.approx(rms(e2), rel=1e-9)
    assert stats["max_abs_k1"] == pytest.approx(e1.max(), rel=1e-9)
    assert stats["max_abs_k2"] == pytest.approx(e2.max(), rel=1e-9)
    mean_error = (result.k1 + result.k2) / 2 - (g.truth.k1 + g.truth.k2) / 2
    assert stats["rms_mean"] == pytest.approx(rms(mean_error), rel=1e-9)
    assert stats["gross_fraction"] == 0.0
    # Normal error (degrees), measured mean / p99: sphere regular 0.014 / 0.042, irregular
    # 0.063 / 0.22; torus regular 0.051 / 0.078, irregular 0.37 / 0.98.
    mean_bound, p99_bound = NORMAL_ERROR_BOUNDS_DEG[surface, tessellation]
    assert stats["normal_error_mean_deg"] < mean_bound
    assert stats["normal_error_p99_deg"] < p99_bound


def test_evaluate_uses_interior_vertices_only(generated):
    """The open cylinder's boundary rings are not interior: evaluate must leave them out of
    `vertices` and of the RMS (accuracy.h), where the one-sided estimates would dominate."""
    g = generated("cylinder", "regular")
    interior = np.asarray(g.truth.interior, dtype=bool)
    assert 0 < interior.sum() < g.surface.num_vertices
    np.testing.assert_allclose(g.truth.k1[interior], 1.0, atol=1e-12)  # radius 1
    np.testing.assert_allclose(g.truth.k2[interior], 0.0, atol=1e-12)  # straight along z
    result = curv.estimate(g.surface)
    stats = curv.evaluate(result, g.truth)
    assert stats["vertices"] == int(interior.sum())
    assert stats["failed"] == int(np.sum(interior & ~result.ok))
    e1, e2 = errors_on_interior(result, g.truth)
    assert stats["rms_k1"] == pytest.approx(rms(e1), rel=1e-9)
    assert stats["rms_k2"] == pytest.approx(rms(e2), rel=1e-9)


def test_torus_conventions(generated):
    """k1 >= k2 signed with outward normals, (d1, d2, n) right-handed, d1 around the tube: the
    conventions that a sphere cannot check (README, Conventions)."""
    g = generated("torus", "regular")
    r = curv.estimate(g.surface)
    assert np.all(r.k1 >= r.k2)
    assert np.all(np.einsum("ij,ij->i", r.normals, g.truth.normals) > 0.999)  # outward
    handed = np.einsum("ij,ij->i", np.cross(r.d1, r.d2), r.normals)
    np.testing.assert_allclose(handed, 1.0, atol=1e-9)
    # measured: |d1 . d1*| >= 0.99999 (0.17 deg at the 1st percentile)
    assert np.abs(np.einsum("ij,ij->i", r.d1, g.truth.d1)).min() > 0.999
    # The outer equator: (k1, k2) = (1, 0.2); the inner one: (1, -1/3).
    outer = np.hypot(g.surface.V[:, 0], g.surface.V[:, 1]) > TORUS_R + 0.99 * TORUS_r
    assert outer.any()
    np.testing.assert_allclose(r.k2[outer], 0.2, atol=0.01)
    np.testing.assert_allclose(r.mean, (r.k1 + r.k2) / 2, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(r.gaussian, r.k1 * r.k2, rtol=1e-12, atol=1e-15)


# Derivative tensor (a, b, c, d) = (C111, C112, C122, C222) against the truth, after putting
# both in the same frame (a flip of d1 flips a and c, a flip of d2 flips b and d). The torus has
# c up to 0.28, the other components 0. Measured RMS per component: regular
# (0.0046, 0.0017, 0.0027, 0.0010), irregular (0.044, 0.020, 0.020, 0.035).
DERIVATIVE_RMS_BOUNDS = {"regular": 0.007, "irregular": 0.06}


@pytest.mark.parametrize("tessellation", ["regular", "irregular"])
def test_derivatives_match_torus_truth(generated, tessellation):
    g = generated("torus", tessellation)
    r = curv.estimate(g.surface, derivatives=True)
    assert r.derivatives is not None and r.derivatives.shape == (len(r), 4)
    s1 = np.sign(np.einsum("ij,ij->i", r.d1, g.truth.d1))
    s2 = np.sign(np.einsum("ij,ij->i", r.d2, g.truth.d2))
    aligned = r.derivatives * np.column_stack([s1, s2, s1, s2])
    valid = np.asarray(g.truth.derivatives_valid, dtype=bool) & r.ok
    assert valid.sum() > 0.99 * len(r)
    error = np.sqrt(np.mean((aligned - g.truth.derivatives)[valid] ** 2, axis=0))
    assert np.all(error < DERIVATIVE_RMS_BOUNDS[tessellation]), f"RMS per component {error}"
    # Without derivatives=True there are none, and the curvatures do not depend on the request.
    plain = curv.estimate(g.surface)
    assert plain.derivatives is None
    assert np.array_equal(plain.k1, r.k1) and np.array_equal(plain.k2, r.k2)


def test_converges_under_refinement(generated):
    """Regular torus, 5000 -> 20000 vertices (edge length halved): measured RMS error of k1
    0.0030 -> 0.00081 (x3.7, second order). Less than x2.5 means the order was lost."""
    coarse, fine = generated("torus", "regular", 5000), generated("torus", "regular", 20000)
    e_coarse = rms(errors_on_interior(curv.estimate(coarse.surface), coarse.truth)[0])
    e_fine = rms(errors_on_interior(curv.estimate(fine.surface), fine.truth)[0])
    assert e_coarse / e_fine > 2.5, f"RMS k1 {e_coarse:.3g} -> {e_fine:.3g}"


def test_robust_beats_rusinkiewicz_on_irregular_torus(generated):
    """The paper's claim on irregular tessellations (measured RMS k1 0.0129 vs 0.0487)."""
    g = generated("torus", "irregular")
    robust = curv.evaluate(curv.estimate(g.surface), g.truth)
    baseline = curv.evaluate(curv.estimate(g.surface, method="rusinkiewicz"), g.truth)
    assert robust["rms_k1"] < 0.5 * baseline["rms_k1"]
    assert robust["rms_k2"] < 0.5 * baseline["rms_k2"]


# principal_curvature on a numpy icosphere (4 subdivisions, 2562 vertices) of radius R.
SPHERE_RADIUS = 2.5
# Robust defaults; measured max |k R - 1| = 0.0025 (k1) / 0.0016 (k2).
ICOSPHERE_REL_BOUND = 0.004


@pytest.fixture(scope="module")
def sphere_arrays(icosphere):
    return icosphere(4, SPHERE_RADIUS)


def test_principal_curvature_on_numpy_sphere(sphere_arrays):
    V, F = sphere_arrays
    d1, d2, k1, k2 = curv.principal_curvature(V, F)
    n = len(V)
    assert d1.shape == d2.shape == (n, 3) and k1.shape == k2.shape == (n,)
    assert np.all(k1 >= k2)
    # +1/R: outward normals, signed curvature (README, Conventions).
    assert np.abs(k1 * SPHERE_RADIUS - 1).max() < ICOSPHERE_REL_BOUND
    assert np.abs(k2 * SPHERE_RADIUS - 1).max() < ICOSPHERE_REL_BOUND
    np.testing.assert_allclose(np.linalg.norm(d1, axis=1), 1.0, atol=1e-9)
    # d1 is tangent to the estimated normal (measured |d1 . V| / R <= 3.2e-4, 0.02 deg).
    np.testing.assert_allclose(np.einsum("ij,ij->i", d1, V), 0.0, atol=1e-3 * SPHERE_RADIUS)
    # The same numbers as estimate() with the same keywords.
    r = curv.estimate(V, F)
    assert np.array_equal(r.k1, k1) and np.array_equal(r.k2, k2)
    assert np.array_equal(r.d1, d1) and np.array_equal(r.d2, d2)
    cubic = curv.principal_curvature(V, F, method="cubic")
    assert np.array_equal(cubic[2], curv.estimate(V, F, method="cubic").k1)


# Scaling the input by s scales every curvature by 1/s and leaves directions alone. Relative
# change of k * s: measured <= 2.5e-14 for all four methods (round-off only); an absolute
# threshold or epsilon somewhere would show as 1e-6 or worse.
SCALE_REL_TOL = 1e-12


@pytest.mark.parametrize("method", ["robust", "rusinkiewicz", "cubic", "normal-cycle"])
@pytest.mark.parametrize("scale", [1e-3, 1e3])
def test_scale_covariance(sphere_arrays, method, scale):
    V, F = sphere_arrays
    _, _, k1, k2 = curv.principal_curvature(V, F, method=method)
    _, _, k1s, k2s = curv.principal_curvature(V * scale, F, method=method)
    np.testing.assert_allclose(k1s * scale, k1, rtol=SCALE_REL_TOL)
    np.testing.assert_allclose(k2s * scale, k2, rtol=SCALE_REL_TOL)


# Rotating the input leaves k1, k2 and rotates normals and directions. Measured max |dk|
# 4.3e-11, normals 5e-11, 1 - |d1 . R d1| 6e-16 (round-off through reordered sums).
ROTATION_ABS_TOL = 1e-9


def test_rotation_covariance(generated):
    g = generated("torus", "irregular", 5000)
    V, F = g.surface.arrays()
    angle = 0.7
    axis = np.array([1.0, 2.0, 3.0]) / np.sqrt(14.0)
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    rotation = np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K
    base = curv.estimate(V, F)
    turned = curv.estimate(V @ rotation.T, F)
    np.testing.assert_allclose(turned.k1, base.k1, atol=ROTATION_ABS_TOL)
    np.testing.assert_allclose(turned.k2, base.k2, atol=ROTATION_ABS_TOL)
    np.testing.assert_allclose(turned.normals, base.normals @ rotation.T, atol=ROTATION_ABS_TOL)
    dots = np.abs(np.einsum("ij,ij->i", turned.d1, base.d1 @ rotation.T))
    assert dots.min() > 1 - 1e-9


# A point cloud of 4000 random points on the unit sphere with exact normals. RMS |k - 1|
# measured: robust 3e-12 / 5.7e-12 (the normal field of a sphere is exactly linear, so the fit
# is exact up to round-off), cubic 0.0064 / 0.0052.
CLOUD_RMS_BOUNDS = {"robust": 1e-9, "cubic": 0.009}


@pytest.mark.parametrize("method", sorted(CLOUD_RMS_BOUNDS))
def test_point_cloud_sphere(method):
    rng = np.random.default_rng(7)
    P = rng.normal(size=(4000, 3))
    P /= np.linalg.norm(P, axis=1, keepdims=True)
    cloud = curv.Surface.from_arrays(P, N=P)
    assert cloud.kind == "point_cloud" and cloud.F.shape == (0, 3) and cloud.num_faces == 0
    assert cloud.arrays()[1] is None
    r = curv.estimate(cloud, method=method)
    assert r.ok.all()
    bound = CLOUD_RMS_BOUNDS[method]
    assert rms(r.k1 - 1) < bound and rms(r.k2 - 1) < bound, (rms(r.k1 - 1), rms(r.k2 - 1))
