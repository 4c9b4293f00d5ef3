"""The Dask recipe of docs/scaleout.md, run: fits of 200 trajectories mapped in partitions over
a distributed.LocalCluster of 2 worker processes, the splines gathered on the client (pickled
across the process boundary) and checked bit for bit against serial fits. Skipped only where
distributed is not installed (python3-distributed; scripts/install-deps installs it)."""

import os

import numpy as np
import pytest

import rcubic
from conftest import random_walk
from test_pickle import assert_same_bits

distributed = pytest.importorskip(
    "distributed", reason="the Dask test needs distributed (Debian: python3-distributed)")


# Debian 12's tornado warns about distributed's event loop set-up (not this test's concern).
@pytest.mark.filterwarnings("ignore:make_current is deprecated:DeprecationWarning")
def test_fits_mapped_over_a_local_cluster_are_the_serial_fits_bit_for_bit():
    # Small trajectories: the cluster's start dominates the test's time.
    trajectories = [random_walk(6, 0.4, seed, 0.5) for seed in range(200)]
    trajectories = [(t, keys.as_matrix()) for t, keys in trajectories]
    partitions = [trajectories[i:i + 50] for i in range(0, len(trajectories), 50)]
    with distributed.LocalCluster(n_workers=2, processes=True, threads_per_worker=1,
                                  dashboard_address=":0") as cluster, \
            distributed.Client(cluster) as client:
        worker_pids = set(client.run(os.getpid).values())
        futures = client.map(rcubic.fit_splines, partitions)
        gathered = [s for part in client.gather(futures) for s in part]
    assert len(worker_pids) == 2 and os.getpid() not in worker_pids
    assert len(gathered) == len(trajectories)
    for s, (t, keys) in zip(gathered, trajectories):
        assert type(s) is rcubic.RotationSpline
        assert s.iterations == 0  # unpickled on the client: rebuilt, not solved
        assert_same_bits(s, rcubic.RotationSpline(t, keys))
