"""Baldwinian hybrid: selection sees the tuned distance, the genome keeps its untuned weights.

Learning guides selection only (Hinton & Nowlan 1987). The creature that walked the tuned
distance is the phenotype (genome plus its deterministic fine-tune), so the run keeps the tuned
weights by id and `controllers` returns phenotypes: what the final front is scored with.
"""

from __future__ import annotations

from sandbox.evolution.methods.tuning import GradientTuned


class Baldwinian(GradientTuned):
    name = "baldwinian"

    def adopt(self, X, pick, tuned, phenotypes, first_id):
        for k, index in enumerate(pick):
            phenotypes[first_id + int(index)] = tuned[k]
        return X
