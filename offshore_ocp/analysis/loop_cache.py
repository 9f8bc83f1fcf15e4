"""Compiled loops kept per process: a Dask worker is handed many batches of one study."""


class LoopCache:
    """At most ``size`` built objects by key, the oldest dropped first; ``get(key, build)``
    builds on a miss. A study's controllers alternate on a worker, so the cache holds
    several: dropping the last on every change of controller would rebuild at every batch."""

    def __init__(self, size):
        self.size, self.items = int(size), {}

    def get(self, key, build):
        if key not in self.items:
            if len(self.items) >= self.size:
                self.items.pop(next(iter(self.items)))
            self.items[key] = build()
        return self.items[key]
