"""Exceptions raised by gymnast_mj.

Every error derives from :class:`GymnastError`, so one ``except GymnastError`` catches all of
them, and each also inherits the builtin that fits it (``ValueError``, ``OSError``, ...), so
code that does not know this package still handles them sensibly. Messages name the problem
and say how to fix it.
"""

from __future__ import annotations


class GymnastError(Exception):
    """Base class of every error raised by gymnast_mj."""


class InvalidParametersError(GymnastError, ValueError):
    """A body parameter (mass, inertia, length) is missing, non-finite or out of range."""


class InvalidInputError(GymnastError, ValueError):
    """A planning or simulation input (state, u_max, timestep, ...) is not usable."""


class ZeroMomentumError(GymnastError, ValueError):
    """P0 is zero: the two-switch bang-bang scheme cannot reorient a body without momentum."""


class UnreachableTargetError(GymnastError, ValueError):
    """No two-switch bang-bang plan reaches the target body angle."""


class CaseFileError(GymnastError, ValueError):
    """A case or parameter file cannot be read or does not hold a valid case."""


class ModelMismatchError(GymnastError, ValueError):
    """A plan and an MJCF model disagree (different body parameters or structure)."""


class OutputPathError(GymnastError, OSError):
    """An output file or folder cannot be written."""


class RenderBackendError(GymnastError, RuntimeError):
    """No OpenGL backend is available for offscreen rendering."""
