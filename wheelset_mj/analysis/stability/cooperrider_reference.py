"""An independent seven-freedom linear model of the Cooperrider bogie benchmark (Kaas-Petersen's
form), assembled by hand with numpy from the benchmark's structure, using nothing else of the
package (no parameter file, no contact kernel, no MuJoCo): the check of the MuJoCo bogie's
linearisation (``tests/validation/test_cooperrider_independent.py``) and the report's third
column beside the published point and ours.

Freedoms q = (y1, psi1, y2, psi2, y_f, psi_f, phi_f): the lateral displacement y and yaw psi of
both wheelsets (absolute, track frame), the frame's lateral y_f, yaw psi_f and roll phi_f; the
car body fixed, the speed constant. Conical wheels on knife-edge rails (constant conicity
lambda, no gravitational stiffness, no spin creepage, the normal load constant); per wheelset
the linear creep forces (Cooperrider 1972; Kaas-Petersen 1986)

    F_y = -2 f_lat (y'/V - psi),    M_z = -2 a f_lon (a psi'/V + lambda y / r0),

the primary lateral springs 2 k1 at axle level, h1 below the frame's centre of mass (deflection
y_i - y_f - x_i psi_f - h1 phi_f, x_i = +-b), the primary longitudinal springs (yaw stiffness
2 k2 d1^2 against the frame), the primary vertical springs (frame roll 2 k3 d1^2 per wheelset),
the secondary lateral spring and damper 2 k4, 2 D_lat at h2 above the frame's centre of mass
(deflection y_f - h2 phi_f), the secondary vertical ones (roll 2 k5 d2^2, 2 D_vert d2^2) and the
secondary yaw spring k6. M q'' + C q' + K q = 0; the Hopf speed is where the least-damped
eigenvalue of the first-order system crosses the imaginary axis (brentq).

Values: the reconstructed benchmark set, typed in here (their sources and status:
``models/params/cooperrider_bogie.toml``, ``models/vehicles/bogie.toml``): DYTSI's masses and
suspension, Hassard's G pi a_e b_e, the recalled conicity, creep-coefficient divisors and k6.
SI units.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import brentq

__all__ = ["FREEDOMS", "PUBLISHED_HOPF", "eigen", "hopf", "matrices"]

PUBLISHED_HOPF = 68.66  # [m/s]

# the benchmark set, typed in here (not read from the package)
M_W, I_WZ = 1022.0, 678.0  # wheelset mass [kg], yaw inertia [kg m^2]
M_F, I_FZ, I_FX = 2918.9, 6780.0, 6780.0  # frame mass [kg], yaw and roll inertia [kg m^2]
R0, A, LAMBDA = 0.4572, 0.716, 0.05  # rolling radius [m], contact half distance [m], conicity
B, D1, D2, H1, H2 = 1.074, 0.62, 0.68, 0.0762, 0.6584  # lengths [m]
K1, K2, K3, K4, K5 = 1.823e6, 3.646e6, 3.646e6, 1.823e5, 3.333e5  # springs [N/m]
K6 = 2.71e6  # secondary yaw spring [N m/rad]
D_LAT, D_VERT = 2.92e4, 2.0e4  # secondary dampers [N s/m]
G_PI_AB = 6.563e6  # G pi a_e b_e [N]
F_LAT, F_LON = G_PI_AB / 0.54219, G_PI_AB / 0.60252  # creep coefficients per wheel [N]

FREEDOMS = ("y1", "psi1", "y2", "psi2", "yf", "psif", "phif")


def matrices(speed: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """M, C, K of M q'' + C q' + K q = 0 at speed V [m/s], q in ``FREEDOMS`` order."""
    m = np.diag([M_W, I_WZ, M_W, I_WZ, M_F, I_FZ, I_FX])
    c = np.zeros((7, 7))
    k = np.zeros((7, 7))

    def spring(gradient: dict[int, float], stiffness: float, damping: float = 0.0) -> None:
        g = np.zeros(7)
        for i, v in gradient.items():
            g[i] = v
        k[:, :] += stiffness * np.outer(g, g)
        c[:, :] += damping * np.outer(g, g)

    for y, psi, x in ((0, 1, B), (2, 3, -B)):
        spring({y: 1.0, 4: -1.0, 5: -x, 6: -H1}, 2.0 * K1)
        spring({psi: 1.0, 5: -1.0}, 2.0 * K2 * D1**2)
        k[6, 6] += 2.0 * K3 * D1**2
        c[y, y] += 2.0 * F_LAT / speed
        k[y, psi] -= 2.0 * F_LAT
        c[psi, psi] += 2.0 * A * A * F_LON / speed
        k[psi, y] += 2.0 * A * F_LON * LAMBDA / R0
    spring({4: 1.0, 6: -H2}, 2.0 * K4, 2.0 * D_LAT)
    spring({6: 1.0}, 2.0 * K5 * D2**2, 2.0 * D_VERT * D2**2)
    k[5, 5] += K6
    return m, c, k


def eigen(speed: float) -> tuple[np.ndarray, np.ndarray]:
    m, c, k = matrices(speed)
    mi = np.linalg.inv(m)
    a = np.block([[np.zeros((7, 7)), np.eye(7)], [-mi @ k, -mi @ c]])
    return np.linalg.eig(a)


def hopf() -> tuple[float, float, np.ndarray]:
    """(V_c [m/s], frequency [Hz], mode shape relative to y1) of the independent model."""
    speed = brentq(lambda v: float(eigen(v)[0].real.max()), 40.0, 100.0, xtol=1e-10)
    values, vectors = eigen(speed)
    j = int(np.argmax(values.real))
    return speed, abs(values[j].imag) / (2.0 * np.pi), vectors[:7, j] / vectors[0, j]
