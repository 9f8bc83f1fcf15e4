"""The benchmarks: each module is one, run from the repository root as
``python -m benchmarks.NAME``; :mod:`benchmarks.harness` is what they share."""
