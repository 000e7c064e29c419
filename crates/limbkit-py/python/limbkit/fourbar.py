"""The four-bar knee linkage of seed 000 (Al Kouzbary et al. 2022, Section 3.2, Eqs 4-20).

:class:`FourBar` takes link lengths in m (or strings such as "30 mm") and the ground angle in
rad (or "12 deg"); every argument defaults to the paper's Table 5. :meth:`FourBar.analyze`
gives arrays over crank angles, :meth:`FourBar.report` the document of ``limbkit fourbar
analyze --format json``, :meth:`FourBar.schedule` the crank schedule that makes the knee
follow a gait (inversion of the linkage). :func:`synthesize` fits a linkage to a gait by
particle swarm (the ``fourbar synthesize`` study).
"""

from typing import Any, Dict, Mapping, Optional, Union

from ._limbkit import FourBar
from . import study as _study

__all__ = ["FourBar", "synthesize"]


def synthesize(
    study: Union[None, str, Mapping[str, Any]] = None,
    files: Optional[Mapping[str, Union[str, bytes]]] = None,
) -> Dict[str, Any]:
    """Fit a four-bar knee to a gait knee curve by PSO (seed 000 Eq 20 made well-posed).

    ``study`` is the study file (TOML text, or a dict of its tables; ``None``: the built-in
    default, Schwartz 2008 free speed). Returns the document of ``limbkit fourbar synthesize
    --format json`` (best linkage in mm/rad, RMS knee error, runs, convergence, Table 5).
    """
    return _study.run("fourbar_synthesize", study=study, files=files)
