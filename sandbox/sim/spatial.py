"""Spatial algebra in the world frame at the world origin (Featherstone's convention).

A motion vector is (angular velocity w, linear velocity v_O of the body point at the origin);
a force vector is (moment n_O about the origin, force f). Both are `wp.spatial_vector`, angular
part first. The power of force f on motion m is the plain 6-D dot product.
"""

import warp as wp


@wp.func
def top(v: wp.spatial_vector) -> wp.vec3:
    return wp.vec3(v[0], v[1], v[2])


@wp.func
def bottom(v: wp.spatial_vector) -> wp.vec3:
    return wp.vec3(v[3], v[4], v[5])


@wp.func
def spatial(a: wp.vec3, b: wp.vec3) -> wp.spatial_vector:
    return wp.spatial_vector(a[0], a[1], a[2], b[0], b[1], b[2])


@wp.func
def cross_motion(v: wp.spatial_vector, m: wp.spatial_vector) -> wp.spatial_vector:
    """v x m for motion vectors: the rate of change of m moving with velocity v."""
    w = top(v)
    return spatial(wp.cross(w, top(m)), wp.cross(w, bottom(m)) + wp.cross(bottom(v), top(m)))


@wp.func
def cross_force(v: wp.spatial_vector, f: wp.spatial_vector) -> wp.spatial_vector:
    """v x* f for a force vector f carried by a body moving with velocity v."""
    w = top(v)
    return spatial(wp.cross(w, top(f)) + wp.cross(bottom(v), bottom(f)), wp.cross(w, bottom(f)))


@wp.func
def hinge_motion(axis: wp.vec3, point: wp.vec3) -> wp.spatial_vector:
    """Motion subspace of a hinge with unit `axis` through `point` (world)."""
    return spatial(axis, wp.cross(point, axis))


@wp.func
def point_velocity(v: wp.spatial_vector, x: wp.vec3) -> wp.vec3:
    """Velocity of the body point at world position x."""
    return bottom(v) + wp.cross(top(v), x)


@wp.func
def force_at(f: wp.vec3, x: wp.vec3) -> wp.spatial_vector:
    """A pure force f applied at world point x, as a spatial force about the origin."""
    return spatial(wp.cross(x, f), f)


@wp.func
def body_inertia_about_origin(mass: float, com: wp.vec3, inertia_com: wp.mat33) -> wp.mat33:
    """Rotational inertia about the origin, J_O = J_c + m (|c|^2 1 - c c^T) (parallel axis)."""
    return inertia_com + mass * (wp.dot(com, com) * wp.identity(n=3, dtype=float) - wp.outer(com, com))


@wp.func
def inertia_apply(mass: float, first_moment: wp.vec3, inertia_origin: wp.mat33, v: wp.spatial_vector) -> wp.spatial_vector:
    """Spatial inertia (mass M, first moment s = M c, J_O) times motion v: the momentum."""
    w = top(v)
    vo = bottom(v)
    return spatial(inertia_origin * w + wp.cross(first_moment, vo), mass * vo - wp.cross(first_moment, w))


@wp.func
def body_apply(mass: float, com: wp.vec3, inertia_com: wp.mat33, v: wp.spatial_vector) -> wp.spatial_vector:
    """One body's momentum for motion v: p = m v_c, L_O = J_c w + c x p (no inertia about O,
    which the bias forces do not need and whose adjoint is costly)."""
    w = top(v)
    p = mass * (bottom(v) + wp.cross(w, com))
    return spatial(inertia_com * w + wp.cross(com, p), p)


@wp.func
def skew(a: wp.vec3) -> wp.mat33:
    return wp.mat33(0.0, -a[2], a[1], a[2], 0.0, -a[0], -a[1], a[0], 0.0)
