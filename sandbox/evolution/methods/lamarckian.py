"""Lamarckian hybrid: the tuned weights replace the child's, so acquired traits are inherited."""

from __future__ import annotations

import dataclasses

from sandbox.evolution.methods.tuning import GradientTuned


class Lamarckian(GradientTuned):
    name = "lamarckian"

    def adopt(self, X, pick, tuned, phenotypes, first_id):
        w_ih, w_ho = X.w_ih.copy(), X.w_ho.copy()  # a genome's arrays are read-only: a new X
        w_ih[pick], w_ho[pick] = tuned.w_ih, tuned.w_ho
        return dataclasses.replace(X, w_ih=w_ih, w_ho=w_ho)
