"""Benchmarks of whole scenes: the cost of shape fidelity (``dem-shapes bench cost``) and the
error-versus-cost of every fidelity knob (``dem-shapes bench accuracy``); criterion covers the
Rust kernels."""

from .accuracy import accuracy
from .cost import COST_LABELS, CostResult, cost, cost_bed, load_rows, plot_files, targets

__all__ = [
    "COST_LABELS",
    "CostResult",
    "accuracy",
    "cost",
    "cost_bed",
    "load_rows",
    "plot_files",
    "targets",
]
