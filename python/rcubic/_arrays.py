"""Argument checks shared by the public functions: every array argument becomes a C-contiguous
float64 numpy array of the documented shape, or the call raises TypeError (not real numbers)
or ValueError (wrong shape). Values (NaN, rotations, times) are checked by the C++ core."""

import numpy as np


def as_float_array(value, name, shape):
    """`value` as a contiguous float64 array; `shape` is a tuple with None for any length."""
    try:
        a = np.asarray(value)
    except ValueError as e:  # ragged nested sequences
        raise ValueError(f"{name}: {e}") from None
    if a.dtype.kind not in "iuf":
        raise TypeError(f"{name} must be an array of real numbers, got dtype {a.dtype}")
    if a.ndim != len(shape) or any(w is not None and n != w for n, w in zip(a.shape, shape)):
        want = "(" + ", ".join("n" if w is None else str(w) for w in shape) + (",)" if len(shape) == 1 else ")")
        raise ValueError(f"{name} must have shape {want}, got {a.shape}")
    return np.ascontiguousarray(a, dtype=np.float64)


def as_times(value, name="times"):
    """(times as a 1-D float64 array, whether a scalar was given)."""
    a = np.asarray(value) if not isinstance(value, np.ndarray) else value
    if a.ndim == 0:
        return as_float_array(a.reshape(1), name, (None,)), True
    return as_float_array(a, name, (None,)), False


def as_matrices(rotations, name, count=None):
    """A scipy Rotation (its as_matrix()) or an array of rotation matrices, as (n, 3, 3)."""
    if hasattr(rotations, "as_matrix"):
        rotations = rotations.as_matrix()
    return as_float_array(rotations, name, (count, 3, 3))


def as_rotation(rotation, name):
    """One rotation (a single scipy Rotation or a (3, 3) matrix) as a (3, 3) array; None is I."""
    if rotation is None:
        return np.eye(3)
    if hasattr(rotation, "as_matrix"):
        rotation = rotation.as_matrix()
    return as_float_array(rotation, name, (3, 3))
