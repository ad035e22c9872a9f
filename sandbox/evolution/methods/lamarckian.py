"""Lamarckian hybrid: the tuned weights replace the child's, so acquired traits are inherited."""

from __future__ import annotations

from sandbox.evolution.methods.tuning import GradientTuned


class Lamarckian(GradientTuned):
    name = "lamarckian"

    def adopt(self, X, pick, tuned, phenotypes, first_id):
        X.w_ih[pick], X.w_ho[pick] = tuned.w_ih, tuned.w_ho
