"""A batched, differentiable articulated-body simulator of the quadruped, in Warp kernels.

Reduced coordinates: a floating torso (position, quaternion; its spatial momentum is the state
variable) plus eight hinge angles. Contacts are compliant springs at the 72 box corners with
Coulomb friction by tangential stick springs; joint limits and velocity servos are integrated
implicitly in joint space. See `dynamics.py` for the physics, `state.py` for the state arrays,
`kernel.py` for the rollout loop.
"""

import warp as _wp

# Warp prints its start-up banner and module loads to stdout, which would corrupt --json output.
_wp.config.quiet = True
_wp.config.log_level = _wp.LOG_WARNING
