"""Benchmarks of the engine's fidelity knobs (``dem-shapes bench accuracy``)."""

from .accuracy import accuracy

__all__ = ["accuracy"]
