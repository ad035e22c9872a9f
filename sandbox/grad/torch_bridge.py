"""A rollout as a torch function: distance(w_ih, w_ho) with its gradient from the Warp tape.

    from sandbox.grad.torch_bridge import TorchRollout
    rollout = TorchRollout(rho, steps=60, sim=SimConfig())        # rho (n, H), fixed structure
    w_ih = torch.randn(n, 13, H, requires_grad=True); w_ho = torch.randn(n, H + 1, 8, requires_grad=True)
    distance = rollout(w_ih, w_ho)                                 # (n,) float32 tensor
    (-distance.sum()).backward()                                   # w_ih.grad, w_ho.grad

The creatures are independent worlds, so the Jacobian of distance (n,) with respect to genome k's
weights has one non-zero row; `forward` therefore runs the tape's backward pass with unit seeds
at once (one reverse sweep for all n) and `backward` only scales each genome's gradient by the
incoming grad_output[k]. Gradients reach torch through `wp.to_torch` views (no copy); the weights
go in through the genome (a 13x15 + 16x8 float32 copy per creature, negligible beside the rollout).
CPU tensors only. With `horizon`, the output is the sum of the window distances (see
`sandbox.grad.tape`).
"""

from __future__ import annotations

import numpy as np
import torch

from sandbox.sim.config import SimConfig
from sandbox.genome import Genomes
from sandbox.grad.tape import GradientSimulator


class RolloutFunction(torch.autograd.Function):
    @staticmethod
    def forward(ctx, w_ih: torch.Tensor, w_ho: torch.Tensor, rho: np.ndarray, simulator: GradientSimulator,
                extras: dict | None = None):
        genomes = Genomes(w_ih.detach().cpu().numpy(), w_ho.detach().cpu().numpy(), rho, **(extras or {}))
        result = simulator(genomes, as_torch=True)
        ctx.save_for_backward(result.d_w_ih, result.d_w_ho)
        return torch.as_tensor(result.distance, dtype=w_ih.dtype)

    @staticmethod
    def backward(ctx, grad_distance: torch.Tensor):
        d_ih, d_ho = ctx.saved_tensors
        g = grad_distance.to(d_ih.dtype)
        return g[:, None, None] * d_ih, g[:, None, None] * d_ho, None, None, None


class TorchRollout(torch.nn.Module):
    """Module form: holds the structure (rho) and a reusable `GradientSimulator`."""

    def __init__(self, rho: np.ndarray, steps: int = 500, sim: SimConfig | None = None, horizon: int | None = None,
                 extras: dict | None = None):
        """`extras`: the genomes' optional arrays (w_io, ...), held fixed: only w_ih and w_ho are tensors."""
        super().__init__()
        self.rho = np.asarray(rho, dtype=np.int8)
        self.extras = dict(extras or {})
        self.simulator = GradientSimulator(sim or SimConfig(), len(self.rho), steps, horizon)

    @property
    def last(self):
        """The `GradResult` of the last call (validity, step counts)."""
        return self.simulator.last

    def forward(self, w_ih: torch.Tensor, w_ho: torch.Tensor) -> torch.Tensor:
        return RolloutFunction.apply(w_ih, w_ho, self.rho, self.simulator, self.extras)
