"""Gradients: tape gradients through the simulator, gradient estimators, fine-tuning, the torch
bridge, and the timing of forward and differentiated steps."""
