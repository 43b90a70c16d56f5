"""Batch evaluation (issue 5): the scenario suite and its generator, parameter sweeps on worker processes or a
Dask cluster, and paper-style figures. Nothing here changes the core: every episode is
``Simulator(load_scene(path, overrides)).run().metrics()``."""
