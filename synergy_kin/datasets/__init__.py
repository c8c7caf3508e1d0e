"""Whole datasets: many recordings onto many robot hands, on a local process pool or on Ray,
resumable, nothing lost.

- :mod:`~synergy_kin.datasets.items`: a pair (recording, robot) and where recordings come from;
  :mod:`~synergy_kin.datasets.manifest`: a manifest's rows; :mod:`~synergy_kin.datasets.reading`:
  what a file holds;
- :mod:`~synergy_kin.datasets.plan`: the run checked before it starts;
- :mod:`~synergy_kin.datasets.worker`: one worker running pairs (robots and kernels loaded once);
  :mod:`~synergy_kin.datasets.setup`: what every worker is given (registered solvers included);
- :mod:`~synergy_kin.datasets.pool` and :mod:`~synergy_kin.datasets.ray_backend`: the backends;
  :mod:`~synergy_kin.datasets.hooks`: a caller's part in an interruption (the CLI's signals);
- :mod:`~synergy_kin.datasets.complete`: an earlier output kept on a rerun;
  :mod:`~synergy_kin.datasets.root`: the output folder; :mod:`~synergy_kin.datasets.summary`:
  ``summary.csv``;
- :mod:`~synergy_kin.datasets.run`: :func:`retarget_many`.
"""

import lazy_loader

__getattr__, __dir__, __all__ = lazy_loader.attach_stub(__name__, __file__)
