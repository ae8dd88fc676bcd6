"""fgc-toolkit: stiffness calibration and feedforward gravity compensation (FGC) of legged
climbing robots.

SI units (m, N, rad, s) and body-frame vectors unless a name says otherwise (``_mm``,
``_deg``, ``_px``). Forces are applied TO the feet BY the surface. Failures of the library
(bad file, unknown leg, no convergence, ...) raise :class:`fgc.Error` (a ``RuntimeError``)
with the same one-line message the command-line tool ``fgc`` prints after ``fgc: error:``.
Options are classes whose fields are keyword arguments with the documented defaults, e.g.
``fgc.GaitOptions(period_s=8.0, body_velocity_mps=0.003)``. See docs/library.md.
"""
from ._fgc import *  # noqa: F401,F403
from ._fgc import Error, __version__, data_dir  # noqa: F401
