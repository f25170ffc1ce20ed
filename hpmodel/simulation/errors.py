"""The error of a run that cannot be simulated as asked."""

__all__ = ["SimulationError"]


class SimulationError(ValueError):
    """Settings that cannot be simulated (duration, output step, tolerances), or a run's series that left the
    model's domain."""
