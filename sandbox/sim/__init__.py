"""A batched, differentiable articulated-body simulator of the quadruped, in Warp kernels.

Reduced coordinates: a floating torso (position, quaternion; its spatial momentum is the state
variable) plus eight hinge angles. Contacts are compliant springs at the 72 box corners with
Coulomb friction by tangential stick springs; joint limits and (with the default "implicit"
integrator) unsaturated velocity servos are integrated implicitly in joint space. See
`dynamics.py` for the physics, `state.py` for the state arrays, `kernel.py` for the rollout loop.

Importing the package or its plain settings (`config.py`, `morphology.py`) does not load Warp:
`model.py`, which every kernel module and the simulator import, starts it (`startup.init_warp`).
"""
