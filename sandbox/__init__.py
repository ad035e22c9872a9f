"""sandbox: brain-behaviour evolution of the Teo & Abbass (2002) quadruped.

A batched, differentiable Warp simulator of the creature (`sandbox.sim`), Pareto-frontier
Differential Evolution of its neural controller (`sandbox.evolution.methods.pde`), gradient fine-tuning hybrids
(`sandbox.evolution.methods`) and meshcat gait viewing (`sandbox.viewer`).
"""

__version__ = "0.1.0"
