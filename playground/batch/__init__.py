"""Batch evaluation (docs/batch.md): the scenario suite and its generator, parameter sweeps on worker
processes or a Dask cluster, and paper-style figures. Nothing here changes the core: every episode is
``Simulator(load_scene(path, overrides)).run().metrics()``.

One job a module: :mod:`.jobs` (the episodes of a sweep, running one), :mod:`.pool` (where they run: this
process, forked workers, Dask), :mod:`.results` (the CSV), :mod:`.summary` (the table), :mod:`.sweep`
(``playground sweep``); :mod:`.blocks` (pieces of a generated scene, its YAML text), :mod:`.families`
(the scene families and their seeded draw), :mod:`.suite` (the hand-picked suite), :mod:`.generate`
(``playground generate``); :mod:`.report` (figures, ``playground report``)."""
