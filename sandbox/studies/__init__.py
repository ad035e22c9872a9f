"""Studies built on runs: method comparison, sweeps, the paper report, the sensitivity and
estimator studies, benchmarks, the robustness study, limb analysis and statistics."""
