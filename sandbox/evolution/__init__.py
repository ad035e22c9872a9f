"""Evolution: PDE (ask / tell), Pareto dominance, the method registry, the one driver loop,
terminations, and run directories."""
