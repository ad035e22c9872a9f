"""A batched, differentiable articulated-body simulator of the quadruped, in Warp kernels.

Reduced coordinates: a floating torso (position, quaternion; its spatial momentum is the state
variable) plus eight hinge angles. Contacts are compliant springs at the 72 box corners with
Coulomb friction by tangential stick springs; joint limits and velocity servos are integrated
implicitly in joint space. See `dynamics.py` for the physics, `state.py` for the state arrays,
`kernel.py` for the rollout loop.
"""

from sandbox.sim.startup import init_warp as _init_warp

# Quiet (no banner on stdout), and no missing-CUDA-driver warning on CPU machines: startup.py.
_init_warp()
