"""Benchmarks of whole scenes (the cost of shape fidelity); criterion covers the Rust kernels."""

from .cost import COST_LABELS, CostResult, cost, cost_bed

__all__ = ["COST_LABELS", "CostResult", "cost", "cost_bed"]
