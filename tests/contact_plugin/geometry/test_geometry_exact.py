"""The exact contact search (cone on a crowned rail / roller torus) against closed forms, limits
and independent derivations; the numba kernel against its numpy/scipy twin."""

import math

import numpy as np
import pytest

from contact_plugin.geometry.contact import (
    MODEL_EXACT,
    MODEL_PAPER,
    constrained_pose,
    effective_coefficients,
    pack_geometry,
    pose_contacts,
    rotation_from_angles,
    wheel_contact,
    wheel_contact_frame,
    wheel_contact_ref,
)
from contact_plugin.geometry.exact import (
    N_OUT,
    GeometryOut,
    exact_contact_frame,
    exact_search,
)
from contact_plugin.geometry.paper import paper_coefficients
from wheelset_mj.config.params import reference_params

P = reference_params()
R0, A0_HALF, G0, CROWN, RR = 0.46, 0.75, 0.035, 0.30, 0.9  # paper_dicone.toml
TRACK = pack_geometry(P)
ROLLERS = pack_geometry(P.with_support("rollers"))
BIG = pack_geometry(P.with_overrides({"support.kind": "rollers", "support.roller_radius": 1e6}))
V_SMALL, PSI_SMALL = 1e-4, 1e-4  # small enough for the closed forms: v = 0.1 mm, psi = 0.1 mrad
GEOM_SLOTS = [i for i in range(GeometryOut.ITER)]  # every geometry output (creepages: 25..27 too)


def constrained(gp, v, psi, u=0.0):
    w, phi = constrained_pose(gp, v, psi, u, MODEL_EXACT)
    return w, phi, pose_contacts(gp, v, psi, u, w, phi, 30.0, MODEL_EXACT)


@pytest.mark.parametrize("gp", [TRACK, ROLLERS], ids=["track", "rollers"])
def test_centred_pose_is_the_nominal_contact(gp):
    """By construction: zero gap at (0, -+a0, -r0), normal tilted by gamma0 toward the centre,
    wheel radius r0, support radius r_r; Hertz curvatures by Meusnier: A = (cos g0/r0 +
    cos g0/r_r)/2 (cone and roller parallels), B = 1/(2 R_R) (straight generatrix, crown)."""
    out = pose_contacts(gp, 0.0, 0.0)
    kappa = gp[5]
    for side, sg in ((0, -1.0), (1, 1.0)):
        o = out[side]
        assert np.allclose(
            o[GeometryOut.P : GeometryOut.P + 3], [0.0, sg * A0_HALF, -R0], atol=1e-15
        )
        assert np.allclose(
            o[GeometryOut.N : GeometryOut.N + 3],
            [0.0, -sg * math.sin(G0), math.cos(G0)],
            atol=1e-15,
        )
        assert abs(o[GeometryOut.GAP]) < 1e-15 and o[GeometryOut.RW] == pytest.approx(R0, rel=1e-15)
        assert o[GeometryOut.ANGLE] == pytest.approx(G0, rel=1e-13)
        assert o[GeometryOut.SUPPORT_CURV] == pytest.approx(kappa, rel=1e-13, abs=1e-15)
        assert o[GeometryOut.A] == pytest.approx(0.5 * math.cos(G0) * (1 / R0 + kappa), rel=1e-12)
        assert o[GeometryOut.B] == pytest.approx(0.5 / CROWN, rel=1e-12)


def _random_poses(n, seed):
    rng = np.random.default_rng(seed)
    for _ in range(n):
        centre = rng.uniform(-1, 1, 3) * np.array([5e-3, 5e-3, 2e-4])
        rot = rotation_from_angles(rng.uniform(-1, 1) * 5e-3, rng.uniform(-1, 1) * 1e-2)
        spin = rng.uniform(0, 2 * math.pi)  # spin about the axle must not matter
        c, s = math.cos(spin), math.sin(spin)
        rot = rot @ np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
        yield centre, rot, rng.uniform(-1, 1, 3) * 0.05, rng.uniform(-1, 1, 3) * 0.1


@pytest.mark.parametrize("gp", [TRACK, ROLLERS], ids=["track", "rollers"])
@pytest.mark.parametrize("model", [MODEL_EXACT, MODEL_PAPER], ids=["exact", "paper"])
def test_numba_kernel_equals_reference_twin(gp, model):
    """numba == reference (scipy root on the stationarity condition, vector-form distance)."""
    speed = 30.0
    for centre, rot, lv, av in _random_poses(6, 3):
        angvel = (speed / R0) * rot[:, 1] + av
        for side in (0, 1):
            out = np.zeros(N_OUT)
            it = wheel_contact(centre, rot, lv, angvel, side, gp, speed, model, np.zeros(2), out)
            ref = wheel_contact_ref(centre, rot, lv, angvel, side, gp, speed, model, np.zeros(2))
            assert it >= 0
            slots = [i for i in range(N_OUT) if i != GeometryOut.ITER]
            assert np.allclose(out[slots], ref[slots], rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("gp", [TRACK, ROLLERS], ids=["track", "rollers"])
@pytest.mark.parametrize("model", [MODEL_EXACT, MODEL_PAPER], ids=["exact", "paper"])
def test_wheel_contact_frame_equals_wheel_contact_and_its_twin(gp, model):
    """The native kernel's call (``wheel_contact_frame``, ``exact_contact_frame``) gives the
    contact point, normal, tangents, support point, gap, creepages and iteration count of
    ``wheel_contact`` bit for bit (the same Newton iterates from the same warm start), so also
    those of the reference twin; the exact model leaves the slots RW to LATPOS untouched."""
    force_slots = list(range(GeometryOut.GAP + 1)) + [
        GeometryOut.VX, GeometryOut.VY, GeometryOut.SPIN, GeometryOut.ITER,
    ]  # fmt: skip
    speed = 30.0
    for centre, rot, lv, av in _random_poses(6, 5):
        angvel = (speed / R0) * rot[:, 1] + av
        for side in (0, 1):
            full, frame = np.zeros(N_OUT), np.full(N_OUT, 7.0)
            warm_full, warm_frame = np.array([1e-3, -2e-3]), np.array([1e-3, -2e-3])
            it = wheel_contact(centre, rot, lv, angvel, side, gp, speed, model, warm_full, full)
            it_frame = wheel_contact_frame(
                centre, rot, lv, angvel, side, gp, speed, model, warm_frame, frame
            )
            ref = wheel_contact_ref(centre, rot, lv, angvel, side, gp, speed, model, np.zeros(2))
            assert it_frame == it >= 0 and np.array_equal(warm_frame, warm_full)
            assert np.array_equal(frame[force_slots], full[force_slots])
            assert np.allclose(frame[force_slots[:-1]], ref[force_slots[:-1]], rtol=1e-9,
                               atol=1e-12)  # fmt: skip
            if model == MODEL_EXACT:
                assert np.all(frame[GeometryOut.RW : GeometryOut.LATPOS + 1] == 7.0)
            exact_out, exact_full = np.full(N_OUT, 7.0), np.zeros(N_OUT)
            it_exact = exact_contact_frame(centre, rot, side, gp, np.zeros(2), exact_out)
            assert exact_search(centre, rot, side, gp, np.zeros(2), exact_full) == it_exact >= 0
            assert np.array_equal(
                exact_out[: GeometryOut.GAP + 1], exact_full[: GeometryOut.GAP + 1]
            )
            assert np.all(exact_out[GeometryOut.RW : GeometryOut.LATPOS + 1] == 7.0)


def test_warm_start_converges_in_few_iterations():
    """Warm start from the previous step's (s, theta): a step of 1e-5 m / 1e-5 rad needs <= 3."""
    warm = np.zeros(2)
    out = np.zeros(N_OUT)
    zero = np.zeros(3)
    for k in range(1, 20):
        centre = np.array([0.0, 1e-5 * k, 0.0])
        rot = rotation_from_angles(1e-6 * k, 1e-5 * k)
        it = exact_search(centre, rot, 0, ROLLERS, warm, out)
        assert 0 < it <= 3
    assert zero.sum() == 0.0


@pytest.mark.parametrize("gp", [TRACK, ROLLERS], ids=["track", "rollers"])
def test_small_displacement_closed_forms(gp):
    """Paper vs exact at v = 0.1 mm, psi = 0.1 mrad where the closed forms are right (0.5 %):
    eq 7 (phi = A0 v), eq 10 (r_j - r0 = sigma lambda v), eq 11 (a_j - a0 = -sigma lambda v /
    gamma0), eq 22 (delta_j - gamma0 = sigma phi), eq 24 with the numerator r0 (docs/ERRATA.md
    E1) and eq 25 (xi*, xi at yaw; on track eqs 15 and 19)."""
    c = paper_coefficients(P)
    kappa = gp[5]
    w, phi, out = constrained(gp, V_SMALL, 0.0)
    assert phi == pytest.approx(c.A0 * V_SMALL, rel=5e-3)
    _, _, out_y = constrained(gp, 0.0, PSI_SMALL)
    for side, sg in ((0, -1.0), (1, 1.0)):
        o = out[side]
        assert o[GeometryOut.RW] - R0 == pytest.approx(sg * c.lambda_ * V_SMALL, rel=5e-3)
        assert o[GeometryOut.LATPOS] - A0_HALF == pytest.approx(
            -sg * c.lambda_ * V_SMALL / G0, rel=5e-3
        )
        assert o[GeometryOut.ANGLE] - G0 == pytest.approx(sg * phi, rel=5e-3)
        xi_star = R0 * sg * (A0_HALF * kappa + G0) * PSI_SMALL / (1 + R0 * kappa)
        xi = -sg * c.b0 * PSI_SMALL / (1 + R0 * kappa)
        assert out_y[side, GeometryOut.XI_STAR] == pytest.approx(xi_star, rel=5e-3)
        assert out_y[side, GeometryOut.XI] == pytest.approx(xi, rel=5e-3)


def test_rollers_shift_per_u_is_erratas_eq24_not_the_printed_one():
    """Eq 24 as printed (numerator r_r) is wrong (docs/ERRATA.md E1). Independent derivation:
    moving the wheelset forward by u on rollers, the wheel and roller circles (radii r0, r_r)
    stay tangent on the line of centres, so the contact sits r_r/(r0 + r_r) of the way from the
    roller axis: xi = u r_r/(r0 + r_r), xi* = xi - u = -u r0/(r0 + r_r)."""
    eff = effective_coefficients(ROLLERS)
    assert eff.shift_per_u == pytest.approx(-R0 / (R0 + RR), rel=1e-6)
    assert eff.support_shift_per_u == pytest.approx(RR / (R0 + RR), rel=1e-6)
    printed = -RR / (R0 + RR)
    assert abs(eff.shift_per_u - printed) > 0.3 * abs(printed)  # differ by (r_r - r0)/(r0 + r_r)
    # the wheelset sinks as the circles roll round each other: w = -u^2 / (2 (r0 + r_r))
    assert eff.vertical_per_u2 == pytest.approx(-1.0 / (R0 + RR), rel=1e-5)


def test_track_coefficients_match_the_closed_forms():
    """Eq 9 and 13 on track: effective A0, C0, D0, lambda within 0.5 %."""
    c = paper_coefficients(P)
    eff = effective_coefficients(TRACK)
    assert pytest.approx(c.A0, rel=5e-3) == eff.A0
    assert pytest.approx(c.C0, rel=5e-3) == eff.C0
    assert pytest.approx(c.D0, rel=5e-3) == eff.D0
    assert eff.lambda_ == pytest.approx(c.lambda_, rel=5e-3)
    assert eff.shift_per_yaw == pytest.approx(-R0 * G0, rel=5e-3)  # eq 15, right wheel


def test_roller_D0_is_not_the_tracks():
    """The paper keeps eq 8's D0 = gamma0^2/A0 on rollers: wrong. Independent derivation: the
    yawed wheel's circle and the roller's circle touch at xi = b0 psi r_r/(r0 + r_r); their
    centres are b0 psi apart along x, so the wheelset sinks by (b0 psi)^2 / (2 (r0 + r_r)) on top
    of the track's D0 psi^2/2: D0_rollers = gamma0 b0 + b0^2/(r0 + r_r)
    = b0 (gamma0 + a0 kappa)/(1 + r0 kappa). lambda, A0, C0 (yaw-free) are unchanged."""
    c = paper_coefficients(P)
    eff = effective_coefficients(ROLLERS)
    eff_track = effective_coefficients(TRACK)
    b0 = A0_HALF - R0 * G0
    assert pytest.approx(eff_track.D0 + b0**2 / (R0 + RR), rel=5e-3) == eff.D0
    assert eff.D0 > 10 * c.D0
    for name in ("A0", "C0", "lambda_"):
        assert getattr(eff, name) == pytest.approx(getattr(eff_track, name), rel=1e-9)


@pytest.mark.parametrize("gp", [TRACK, ROLLERS], ids=["track", "rollers"])
def test_support_radius_change_comes_only_from_the_crown(gp):
    """docs/ERRATA.md F1, on A3.24: the support's rolling radius at the contact changes only as
    the contact moves over the crown: rho_Q - r_r = R_R (cos delta - cos gamma0) exactly (a
    torus's parallel radius depends only on the meridian angle delta), about R_R gamma0 (+-phi),
    not the paper's r0 - r_j (which is larger by the factor (a0 + R_R gamma0)/(R_R gamma0) ~ 70).
    """
    _, phi, out = constrained(gp, 2e-3, 1e-3)
    for side in (0, 1):
        o = out[side]
        assert o[GeometryOut.SUPPORT_DR] == pytest.approx(
            CROWN * (math.cos(o[GeometryOut.ANGLE]) - math.cos(G0)), rel=1e-9, abs=1e-16
        )
        assert abs(o[GeometryOut.SUPPORT_DR]) < 0.05 * abs(R0 - o[GeometryOut.RW])


@pytest.mark.parametrize("model", [MODEL_EXACT, MODEL_PAPER], ids=["exact", "paper"])
def test_big_roller_reproduces_the_track(model):
    """Limit r_r -> inf: r_r = 1e6 m gives the track's contacts to 1e-4 relative (scale of each
    quantity: 1 m for points, 1 for directions, the track value otherwise)."""
    pose = (3e-3, 2e-3, 1e-3, 1e-5, 2e-4)  # v, psi, u, w, phi
    a = pose_contacts(TRACK, *pose, speed=30.0, model=model)
    b = pose_contacts(BIG, *pose, speed=30.0, model=model)
    for i in GEOM_SLOTS + [25, 26, 27]:
        if i in (GeometryOut.SUPPORT_CURV,):
            assert abs(b[0, i]) < 1.01e-6
            continue
        scale = max(abs(a[0, i]), abs(a[1, i]), 1e-3)
        assert np.allclose(a[:, i], b[:, i], rtol=0, atol=1e-4 * scale), i


@pytest.mark.parametrize("gp", [TRACK, ROLLERS], ids=["track", "rollers"])
def test_mirrored_pose_gives_mirrored_results(gp):
    """Reflection y -> -y: (u, v, w, phi, psi) -> (u, -v, w, -phi, -psi) swaps the wheels,
    negates y of points and normals, the lateral creepage and the spin."""
    a = pose_contacts(gp, 3e-3, 2e-3, 1e-3, 1e-6, 1.5e-4, speed=30.0)
    b = pose_contacts(gp, -3e-3, -2e-3, 1e-3, 1e-6, -1.5e-4, speed=30.0)
    flip = np.ones(N_OUT)
    for base in (GeometryOut.P, GeometryOut.N, 6, 9, GeometryOut.Q):
        flip[base + 1] = -1.0
    flip[9] = flip[11] = -1.0  # t_y = n x t_x: its x and z flip, y stays
    flip[10] = 1.0
    flip[26] = flip[27] = -1.0
    slots = [i for i in range(N_OUT) if i != GeometryOut.ITER]
    for s in (0, 1):
        assert np.allclose(a[s, slots], flip[slots] * b[1 - s, slots], rtol=1e-9, atol=1e-14)


def test_penetration_gap_is_first_order_normal_approach():
    """Lowering the centred wheelset by delta: gap = -delta cos(gamma0) + O(delta^2 / R)."""
    delta = 1e-5
    out = pose_contacts(TRACK, 0.0, 0.0, vertical=-delta)
    assert out[0, GeometryOut.GAP] == pytest.approx(-delta * math.cos(G0), rel=1e-4)
    assert out[1, GeometryOut.GAP] == pytest.approx(-delta * math.cos(G0), rel=1e-4)
