"""The verification cases of docs/PHYSICS.md §4 posed as scenes (G3, G4, S1): their exact
solutions, the initial fields the scene keys can lay, and the errors read from a run.

A scene cannot give the gas an initial field, only charges; so a field is laid as one charge per
G-node: a box of one cell centred on the node (half a cell at the grid's edge), its density the
field's value at the node, burnt at once (a VOD of 1e12 m/s). The boxes tile the grid, and a box
puts 3/4 of its mass on its own node and 1/8 on each neighbour in each direction
(gas_solver/geometry.cpp, node_integrals), so the laid density is the field filtered by
(1/8, 3/4, 1/8) along x and along y: a cosine mode stays the same mode (G3 compares two times
after it, which the filter cancels), a smooth profile moves by O(a²) (G4)."""
import math

INSTANT_VOD = 1e12  # m/s: every box burns at t ~ 1e-13 s
G3_RHO0, G3_EPS, G3_MODE = 100.0, 1e-3, (1, 1)  # kg/m³, amplitude, (k, l) on the unit square
G4_MASS, G4_TAU0, G4_TAU1 = 2500.0, 4e-6, 1.6e-5  # kg per m of thickness; tau = K R T t / 2
MIN_DENSITY = 10.0  # kg/m³: the least gas.charges[].density accepts (docs/SCENE-KEYS.md)
S1_RISE, S1_PEAK = 2e-4, 1e3  # s, Pa: configs/verification/solid-s1-bar-wave.json


def node_boxes(grid):
    """(centre, size) of each node's box, the boxes tiling the grid; node (i, j) -> key."""
    n_x, n_y = grid["cells"]
    a, (x0, y0) = grid["cell_size"], grid["origin"]

    def span(k, n, lo):
        left = lo + (k - 0.5) * a if k > 0 else lo
        right = lo + (k + 0.5) * a if k < n else lo + n * a
        return 0.5 * (left + right), right - left

    out = {}
    for j in range(n_y + 1):
        cy, sy = span(j, n_y, y0)
        for i in range(n_x + 1):
            cx, sx = span(i, n_x, x0)
            out[(i, j)] = ([cx, cy], [sx, sy])
    return out


def charges_for(grid, density):
    """gas.charges laying density(x, y) at the nodes (kg/m³; a node below MIN_DENSITY gets
    none: vacuum there)."""
    a, (x0, y0) = grid["cell_size"], grid["origin"]
    out = []
    for (i, j), (centre, size) in node_boxes(grid).items():
        rho = density(x0 + i * a, y0 + j * a)
        if rho >= MIN_DENSITY:
            out.append({"region": {"type": "rectangle", "centre": centre, "size": size},
                        "density": rho, "vod": INSTANT_VOD, "heat": 1.0, "initiation": centre})
    return out


def rt0(scene):
    eos = scene["gas"]["eos"]
    return eos["gas_constant"] * eos["temperature"]


# ---------------------------------------------------------------------------- G3, eigenmode
def g3_mode(x, y, side=1.0):
    k, l = G3_MODE
    return math.cos(k * math.pi * x / side) * math.cos(l * math.pi * y / side)


def g3_density(x, y):
    return G3_RHO0 * (1.0 + G3_EPS * g3_mode(x, y))


def g3_exact_ratio(scene, t0, t1):
    """The continuous decay of the mode from t0 to t1: exp(-D (k² + l²) pi² (t1 - t0) / L²),
    D = K_max R T0 rho0 / phi (phi = 1), the equation linearised about rho0."""
    k, l = G3_MODE
    side = scene["grid"]["cell_size"] * scene["grid"]["cells"][0]
    D = scene["gas"]["permeability_max"] * rt0(scene) * G3_RHO0
    return math.exp(-D * (k * k + l * l) * math.pi ** 2 * (t1 - t0) / side ** 2)


def trapezoid_weights(n):
    return [0.5 if k in (0, n) else 1.0 for k in range(n + 1)]


def g3_amplitude(rho, grid):
    """The mode's coefficient in the nodal density: the cosines are orthogonal under the
    trapezoid weights (the lumped volumes), so this is exact for any mix of modes."""
    n_x, n_y = grid["cells"]
    a, side = grid["cell_size"], grid["cell_size"] * n_x
    wx, wy = trapezoid_weights(n_x), trapezoid_weights(n_y)
    num = den = 0.0
    for j in range(n_y + 1):
        for i in range(n_x + 1):
            f = g3_mode(i * a, j * a, side)
            num += wx[i] * wy[j] * rho[j][i] * f
            den += wx[i] * wy[j] * f * f
    return num / den


# ---------------------------------------------------------------------------- G4, Barenblatt
def barenblatt(r, tau, mass=G4_MASS):
    """rho_tau = Laplacian(rho²): rho = tau^-1/2 [C - r² / (16 sqrt(tau))]+, C = sqrt(M / 8 pi)."""
    C = math.sqrt(mass / (8.0 * math.pi))
    return max(0.0, C - r * r / (16.0 * math.sqrt(tau))) / math.sqrt(tau)


def g4_front(tau, mass=G4_MASS):
    return 4.0 * math.sqrt(math.sqrt(mass / (8.0 * math.pi))) * tau ** 0.25


def g4_end_time(scene):
    """t1 - t0 for tau0 -> tau1, tau = K R T t / (2 phi), phi = 1."""
    return 2.0 * (G4_TAU1 - G4_TAU0) / (scene["gas"]["permeability_max"] * rt0(scene))


def g4_l1(rho, grid, tau=G4_TAU1):
    """Sum of V_n |rho_n - rho_B| over the mass: the L1 error relative to M."""
    n_x, n_y = grid["cells"]
    a, (x0, y0) = grid["cell_size"], grid["origin"]
    wx, wy = trapezoid_weights(n_x), trapezoid_weights(n_y)
    err = sum(wx[i] * wy[j] * a * a * abs(rho[j][i] - barenblatt(math.hypot(x0 + i * a, y0 + j * a), tau))
              for j in range(n_y + 1) for i in range(n_x + 1))
    return err / G4_MASS


# ---------------------------------------------------------------------------- S1, bar wave
def bar_u(X, t, young=1e9, density=1000.0, peak=S1_PEAK, rise=S1_RISE):
    """u(X, t) = (1 / (rho c)) integral of p(s) ds over [0, t - X/c], nu = 0, c = sqrt(E / rho),
    p rising linearly to its peak over rise and then held: a wave into the bar from its loaded
    left end (before any reflection)."""
    c = math.sqrt(young / density)
    s = t - X / c
    if s <= 0.0:
        return 0.0
    impulse = peak * s * s / (2.0 * rise) if s < rise else peak * (0.5 * rise + (s - rise))
    return impulse / (density * c)
