"""hpmodel's speed and memory, measured by :mod:`benchmarks.run` into ``benchmarks/results.json`` (never by timed
assertions in tests)."""
