"""Shared helpers of the rcubic pytest suite (run by ctest as python_pytest)."""

import os
import pathlib
import pickle

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import rcubic

DATA_DIR = pathlib.Path(os.environ.get(
    "RCUBIC_TEST_DATA_DIR", pathlib.Path(__file__).resolve().parents[2] / "tests" / "data"))


def random_walk(n_keys, step, seed, dt=1.0):
    """Keyframes at t = 0, dt, 2 dt, ...: each rotation is the last one times a random body
    rotation by `step` rad (as tests/support's random walks)."""
    rng = np.random.default_rng(seed)
    axes = rng.normal(size=(n_keys - 1, 3))
    axes *= step / np.linalg.norm(axes, axis=1)[:, None]
    rotations = [Rotation.from_rotvec(rng.normal(size=3))]
    for a in axes:
        rotations.append(rotations[-1] * Rotation.from_rotvec(a))
    return dt * np.arange(n_keys, dtype=float), Rotation.concatenate(rotations)


def read_reference(name):
    """A reference CSV of tests/data (scipy solve_ivp, independent of rcubic):
    t (n,), V, dV, ddV (n, 3), x (n, 3, 3)."""
    d = np.loadtxt(DATA_DIR / name, delimiter=",", comments="#", skiprows=3)
    return d[:, 0], d[:, 1:4], d[:, 4:7], d[:, 7:10], d[:, 10:19].reshape(-1, 3, 3)


def vee(a):
    """(..., 3, 3) skew-symmetric part -> (..., 3)."""
    return 0.5 * np.stack([a[..., 2, 1] - a[..., 1, 2], a[..., 0, 2] - a[..., 2, 0],
                           a[..., 1, 0] - a[..., 0, 1]], axis=-1)


def body_rate_by_differences(matrices_at, t, h=1e-5):
    """vee(x^T x') with x' from a central difference of x(t)."""
    x = matrices_at(t)
    dx = (matrices_at(t + h) - matrices_at(t - h)) / (2 * h)
    return vee(np.swapaxes(x, -1, -2) @ dx)


@pytest.fixture
def walk():
    return random_walk(9, 0.5, 4242)


def pickle_of_another_version(obj):
    """A pickle of obj as "rcubic 99…9" would write it (the version string replaced by one of
    the same length, so the opcodes stay valid), and that version."""
    data = pickle.dumps(obj)
    ours = rcubic.__version__.encode()
    other = b"9" * len(ours)
    assert data.count(ours) == 1
    return data.replace(ours, other), other.decode()


def repickled(s, edit, monkeypatch):
    """A pickle of `s` whose state was changed by edit(state) before it was written."""
    state = s.__getstate__()
    edit(state)
    with monkeypatch.context() as m:
        m.setattr(type(s), "__getstate__", lambda self: state)
        return pickle.dumps(s)
