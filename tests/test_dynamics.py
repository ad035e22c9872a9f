"""The simulator's linear algebra against NumPy."""

import numpy as np
import warp as wp

from sandbox.sim.dynamics import solve_spd6, velocity_from_momentum


@wp.kernel
def _solve(P: wp.array(dtype=wp.mat33), Q: wp.array(dtype=wp.mat33), R: wp.array(dtype=wp.mat33),
           b: wp.array(dtype=wp.spatial_vector), x: wp.array(dtype=wp.spatial_vector)):
    i = wp.tid()
    x[i] = solve_spd6(P[i], Q[i], R[i], b[i])


@wp.kernel
def _velocity(J: wp.array(dtype=wp.mat33), s: wp.array(dtype=wp.vec3), m: wp.array(dtype=float),
              h: wp.array(dtype=wp.spatial_vector), v: wp.array(dtype=wp.spatial_vector)):
    i = wp.tid()
    v[i] = velocity_from_momentum(J[i], s[i], m[i], h[i])


def test_solve_spd6_matches_numpy_on_random_spd_systems():
    rng = np.random.default_rng(0)
    n = 50
    M = rng.normal(size=(n, 6, 6))
    A = M @ M.transpose(0, 2, 1) + 0.5 * np.eye(6)
    b = rng.normal(size=(n, 6))
    x = wp.zeros(n, dtype=wp.spatial_vector)
    wp.launch(_solve, n, inputs=[wp.array(A[:, :3, :3], dtype=wp.mat33), wp.array(A[:, :3, 3:], dtype=wp.mat33),
                                 wp.array(A[:, 3:, 3:], dtype=wp.mat33), wp.array(b, dtype=wp.spatial_vector), x])
    expected = np.linalg.solve(A, b[..., None])[..., 0]
    assert np.allclose(x.numpy(), expected, rtol=1e-3, atol=1e-4)


def test_velocity_from_momentum_inverts_the_spatial_inertia():
    # A composite body: mass M, first moment s = M c, rotational inertia about the origin J_O.
    rng = np.random.default_rng(1)
    mass, com = 5.0, np.array([3.0, -2.0, 2.5])
    J_com = np.diag([2.0, 3.0, 4.0])
    skew = np.array([[0, -com[2], com[1]], [com[2], 0, -com[0]], [-com[1], com[0], 0]])
    J_O = J_com - mass * skew @ skew
    omega, v_origin = rng.normal(size=3), rng.normal(size=3)
    p = mass * (v_origin + np.cross(omega, com))
    L = J_O @ omega + np.cross(mass * com, v_origin)
    v = wp.zeros(1, dtype=wp.spatial_vector)
    wp.launch(_velocity, 1, inputs=[wp.array([J_O], dtype=wp.mat33), wp.array([mass * com], dtype=wp.vec3),
                                    wp.array([mass], dtype=float), wp.array([np.concatenate([L, p])], dtype=wp.spatial_vector), v])
    assert np.allclose(v.numpy()[0], np.concatenate([omega, v_origin]), atol=1e-4)
