"""A smooth profile: a least-squares cubic B-spline z(y) on uniform knots.

Smoothing (documented choice): the profile points are fitted in the least-squares sense by a
cubic B-spline whose knots are uniformly spaced by ``knot_spacing`` h (default 0.5 mm) and
extend 3 h beyond the data, so that on the whole data range every evaluation uses the uniform
basis. The knot spacing is the smoothing length: features shorter than about h (measurement
noise, digitisation steps) are averaged out, curvature is continuous (C2), and the residual
RMS is recorded (``rms_residual``; 0.8 um for the shipped S1002 and 0.7 um for the UIC60
file at h = 0.5 mm). Scipy builds the fit (``make_lsq_spline``); the coefficients on the
uniform grid are the table the compiled kernels read (``bspline_eval_nb``), so online
(scipy) and table (numba) evaluations are the same function.

Rail inclination: ``cant_profile`` rotates rail points by the inclination beta (1:40 ->
atan(1/40)) so that the head tilts toward the track centre, then puts the top at z = 0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from contact_plugin.errors import ContactInputError
from contact_plugin.geometry.profiles.reader import ProfileData, ProfileKind
from contact_plugin.kernel_cache import njit

if TYPE_CHECKING:
    from scipy.interpolate import BSpline

DEFAULT_KNOT_SPACING = 0.5e-3  # [m]


@dataclass(frozen=True)
class SmoothProfile:
    """z(y) [m] as a uniform cubic B-spline (profile coordinates, reader's docstring)."""

    kind: ProfileKind
    source: str
    y_min: float  # [m], data range start (knot t[3])
    y_max: float  # [m], data range end
    step: float  # h [m], knot spacing
    coefficients: np.ndarray  # (n,) B-spline coefficients; knots y_min + (j - 3) h
    rms_residual: float  # [m], RMS of the fit residual at the data points

    @property
    def spline(self) -> BSpline:
        """The scipy BSpline (the online evaluation)."""
        from scipy.interpolate import BSpline  # deferred: a slow import

        n = len(self.coefficients)
        knots = self.y_min + (np.arange(n + 4) - 3.0) * self.step
        return BSpline(knots, self.coefficients, 3, extrapolate=True)

    def height(self, y: np.ndarray | float) -> np.ndarray:
        """z(y) [m] (+ down)."""
        return np.asarray(self.spline(y))

    def slope(self, y: np.ndarray | float) -> np.ndarray:
        """dz/dy [-]."""
        return np.asarray(self.spline.derivative(1)(y))

    def curvature(self, y: np.ndarray | float) -> np.ndarray:
        """Signed curvature z'' / (1 + z'^2)^(3/2) [1/m] (> 0 convex seen from above for a rail)."""
        d1 = self.slope(y)
        d2 = np.asarray(self.spline.derivative(2)(y))
        return d2 / (1.0 + d1 * d1) ** 1.5


def cant_profile(profile: ProfileData, inclination: float) -> ProfileData:
    """Rail points rotated by ``inclination`` beta [rad] (head toward the track centre, y < 0).

    In profile coordinates (y field side, z down) the rotation maps the top's upward normal
    (0, -1) to (-sin beta, -cos beta): ``y' = y cos b + z sin b``, ``z' = -y sin b + z cos b``;
    the highest point is then shifted to z = 0.
    """
    c, s = math.cos(inclination), math.sin(inclination)
    y = profile.y * c + profile.z * s
    z = -profile.y * s + profile.z * c
    return ProfileData(y=y, z=z - float(np.min(z)), kind=profile.kind, source=profile.source)


def smooth_profile(
    profile: ProfileData, knot_spacing: float = DEFAULT_KNOT_SPACING
) -> SmoothProfile:
    """Fit the uniform-knot least-squares cubic B-spline (module docstring)."""
    h = float(knot_spacing)
    if not (math.isfinite(h) and 1e-6 <= h <= 5e-3):
        raise ContactInputError(
            f"knot_spacing = {knot_spacing!r} m must lie in [1e-6, 5e-3] m (0.5e-3 is typical)"
        )
    y, z = profile.y, profile.z
    y0, y1 = float(y[0]), float(y[-1])
    n_int = max(1, int(math.ceil((y1 - y0) / h - 1e-9)))
    y1 = y0 + n_int * h
    knots = y0 + (np.arange(n_int + 7) - 3.0) * h
    # points per knot interval: the fit needs data in every interval (Schoenberg-Whitney)
    counts = np.bincount(np.minimum(((y - y0) / h).astype(int), n_int - 1), minlength=n_int)
    if np.any(counts == 0):
        gap = int(np.argmin(counts))
        raise ContactInputError(
            f"profile {profile.source}: no point between y = {(y0 + gap * h) * 1e3:.3f} mm and "
            f"{(y0 + (gap + 1) * h) * 1e3:.3f} mm; use a larger knot_spacing than {h:g} m"
        )
    from scipy.interpolate import make_lsq_spline  # deferred: a slow import

    try:
        spl = make_lsq_spline(y, z, knots, k=3)
    except (ValueError, np.linalg.LinAlgError) as exc:
        raise ContactInputError(f"profile {profile.source}: spline fit failed ({exc})") from None
    rms = float(np.sqrt(np.mean((spl(y) - z) ** 2)))
    return SmoothProfile(
        kind=profile.kind,
        source=profile.source,
        y_min=y0,
        y_max=float(y[-1]),
        step=h,
        coefficients=np.ascontiguousarray(spl.c, dtype=float),
        rms_residual=rms,
    )


@njit(cache=True)
def bspline_eval_nb(coef, y0, h, y):
    """(z, z', z'') of the uniform cubic B-spline with coefficients ``coef`` and knots
    ``y0 + (j - 3) h`` at ``y`` (outside the range: the end interval's cubic, extrapolated).

    Uniform basis on [y0 + i h, y0 + (i + 1) h), local s in [0, 1): weights
    (1 - s)^3 / 6, (3 s^3 - 6 s^2 + 4) / 6, (-3 s^3 + 3 s^2 + 3 s + 1) / 6, s^3 / 6 on
    coefficients i .. i + 3. O(1), allocation-free.
    """
    n_int = coef.shape[0] - 3
    t = (y - y0) / h
    i = int(math.floor(t))
    if i < 0:
        i = 0
    elif i > n_int - 1:
        i = n_int - 1
    s = t - i
    c0 = coef[i]
    c1 = coef[i + 1]
    c2 = coef[i + 2]
    c3 = coef[i + 3]
    s2 = s * s
    s3 = s2 * s
    om = 1.0 - s
    val = (om * om * om * c0 + (3.0 * s3 - 6.0 * s2 + 4.0) * c1) / 6.0 + (
        (-3.0 * s3 + 3.0 * s2 + 3.0 * s + 1.0) * c2 + s3 * c3
    ) / 6.0
    d1 = (
        -om * om * c0 + (3.0 * s2 - 4.0 * s) * c1 + (-3.0 * s2 + 2.0 * s + 1.0) * c2 + s2 * c3
    ) / (2.0 * h)
    d2 = (om * c0 + (3.0 * s - 2.0) * c1 + (1.0 - 3.0 * s) * c2 + s * c3) / (h * h)
    return val, d1, d2


@njit(cache=True)
def bspline_value_nb(coef, y0, h, y):
    """z(y) only (the value of ``bspline_eval_nb``, for scans)."""
    n_int = coef.shape[0] - 3
    t = (y - y0) / h
    i = int(math.floor(t))
    if i < 0:
        i = 0
    elif i > n_int - 1:
        i = n_int - 1
    s = t - i
    s2 = s * s
    s3 = s2 * s
    om = 1.0 - s
    return (
        om * om * om * coef[i]
        + (3.0 * s3 - 6.0 * s2 + 4.0) * coef[i + 1]
        + (-3.0 * s3 + 3.0 * s2 + 3.0 * s + 1.0) * coef[i + 2]
        + s3 * coef[i + 3]
    ) / 6.0


def bspline_eval_ref(profile: SmoothProfile, y: float) -> tuple[float, float, float]:
    """Reference twin of ``bspline_eval_nb``: scipy's BSpline and its derivatives."""
    spl = profile.spline
    return float(spl(y)), float(spl.derivative(1)(y)), float(spl.derivative(2)(y))
