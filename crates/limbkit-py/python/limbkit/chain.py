"""Serial chains (seed 001 Section 2): forward kinematics, Jacobian, RNEA inverse dynamics,
mass matrix, gravity and Coriolis torques, forward dynamics, compliance, inverse kinematics,
URDF export; each state-wise function also has a ``*_batch`` form over ``(N, dof)`` arrays,
computed in parallel with the GIL released.

Units: joint positions rad (m for prismatic joints), speeds rad/s, accelerations rad/s²,
efforts N m (N), lengths m, masses kg, gravity m/s² in the chain's base frame.

>>> from limbkit.chain import Chain
>>> leg = Chain.builtin("prosthesis3")
>>> leg.rnea([0.3, -0.1, 0.1], [1.0, -0.5, 0.25], [2.0, 1.0, -1.0])  # N m per joint
"""

from ._limbkit import Chain

__all__ = ["Chain", "BUILTINS"]

#: Names accepted by :meth:`Chain.builtin`.
BUILTINS = ("prosthesis3", "puma560")
