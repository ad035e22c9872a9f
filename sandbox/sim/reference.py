"""Float64 NumPy kinematics of the quadruped, independent of the Warp kernels.

Used to set the start state (the momentum that corresponds to given velocities) and by the tests
to check the kernels' bodies, velocities and momenta against a second implementation.
"""

from __future__ import annotations

import numpy as np

from sandbox.sim.morphology import LEG_COUNT, Morphology


def quat_to_matrix(r: np.ndarray) -> np.ndarray:
    x, y, z, w = r / np.linalg.norm(r)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def axis_angle_matrix(axis: np.ndarray, angle: float) -> np.ndarray:
    a = axis / np.linalg.norm(axis)
    k = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k


def body_frames(morph: Morphology, p: np.ndarray, r: np.ndarray, q: np.ndarray):
    """Centres (9, 3), rotations (9, 3, 3), hinge axes (8, 3) and hinge points (8, 3), world."""
    com, anchor = morph.body_com, morph.joint_anchor
    rot0 = quat_to_matrix(np.asarray(r, dtype=np.float64))
    centres, rots = [np.asarray(p, dtype=np.float64)], [rot0]
    axes, points = [], []
    for l in range(LEG_COUNT):
        hip = p + rot0 @ (anchor[2 * l] - com[0])
        rot_up = rot0 @ axis_angle_matrix(morph.joint_axis[2 * l], q[2 * l])
        knee = hip + rot_up @ (anchor[2 * l + 1] - anchor[2 * l])
        rot_lo = rot_up @ axis_angle_matrix(morph.joint_axis[2 * l + 1], q[2 * l + 1])
        centres += [hip + rot_up @ (com[1 + 2 * l] - anchor[2 * l]), knee + rot_lo @ (com[2 + 2 * l] - anchor[2 * l + 1])]
        rots += [rot_up, rot_lo]
        axes += [rot0 @ morph.joint_axis[2 * l], rot_up @ morph.joint_axis[2 * l + 1]]
        points += [hip, knee]
    return np.array(centres), np.array(rots), np.array(axes), np.array(points)


def body_velocities(morph: Morphology, p, r, q, base_velocity, qd):
    """Angular and linear (centre) velocities of the 9 bodies, (9, 3) each.

    base_velocity = (angular, linear velocity of the torso centre).
    """
    centres, rots, axes, points = body_frames(morph, p, r, q)
    omega0, v0 = np.asarray(base_velocity[:3], float), np.asarray(base_velocity[3:], float)
    omegas, velocities = [omega0], [v0]
    for l in range(LEG_COUNT):
        omega_parent, v_parent, c_parent = omega0, v0, centres[0]
        for j in (2 * l, 2 * l + 1):
            body = j + 1
            omega = omega_parent + axes[j] * qd[j]
            # velocity of the child's centre: parent rigid motion plus rotation about the hinge
            v = v_parent + np.cross(omega_parent, centres[body] - c_parent) + np.cross(axes[j] * qd[j], centres[body] - points[j])
            omegas.append(omega)
            velocities.append(v)
            omega_parent, v_parent, c_parent = omega, v, centres[body]
    return np.array(omegas), np.array(velocities)


def spatial_momentum(morph: Morphology, p, r, q, base_velocity, qd, masses=None, inertias=None) -> np.ndarray:
    """Total (angular momentum about the world origin, linear momentum), (6,)."""
    masses = morph.body_mass if masses is None else np.asarray(masses, float)
    inertias = morph.body_inertia if inertias is None else np.asarray(inertias, float)
    centres, rots, _, _ = body_frames(morph, p, r, q)
    omegas, velocities = body_velocities(morph, p, r, q, base_velocity, qd)
    angular, linear = np.zeros(3), np.zeros(3)
    for c, rot, omega, v, m, inertia in zip(centres, rots, omegas, velocities, masses, inertias):
        linear += m * v
        angular += rot @ np.diag(inertia) @ rot.T @ omega + np.cross(c, m * v)
    return np.concatenate([angular, linear])


def mass_matrix(morph: Morphology, q, p=(0.0, 0.0, 2.5), r=(0.0, 0.0, 0.0, 1.0)) -> np.ndarray:
    """(14, 14) the generalized mass matrix over (torso angular, torso centre linear velocity, 8
    hinge rates): the kinetic energy's Hessian, sum over bodies of m v_i . v_j + w_i . I w_j."""
    p, r, q = np.asarray(p, float), np.asarray(r, float), np.asarray(q, float)
    _, rots, _, _ = body_frames(morph, p, r, q)
    inertias = [rot @ np.diag(i) @ rot.T for rot, i in zip(rots, morph.body_inertia)]
    columns = [body_velocities(morph, p, r, q, e[:6], e[6:]) for e in np.eye(14)]
    omega = np.stack([c[0] for c in columns])  # (14, 9, 3)
    velocity = np.stack([c[1] for c in columns])
    linear = np.einsum("b,ibk,jbk->ij", morph.body_mass, velocity, velocity)
    angular = np.einsum("ibk,bkl,jbl->ij", omega, np.array(inertias), omega)
    return linear + angular
