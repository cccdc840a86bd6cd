"""
A sweep on a Dask cluster
=========================

`sweep(..., scheduler="tcp://host:port")` sends the speeds to a Dask cluster instead of local
processes; each worker rebuilds the model from its recipe (the generated files and the values),
and the Dataset equals the local sweep's. A `LocalCluster` stands in for a real one here.
"""

import numpy as np
from distributed import LocalCluster

import modelgen

spur = modelgen.load_model(model="spur")
speeds = np.linspace(0.5, 1.5, 64)
with LocalCluster(
    n_workers=2, threads_per_worker=1, processes=False, protocol="tcp", dashboard_address=None
) as cluster:
    remote = modelgen.sweep(spur, speeds, 0.1, record_periods=8, scheduler=cluster.scheduler_address)
local = modelgen.sweep(spur, speeds, 0.1, record_periods=8)
print("equal to the local sweep:", bool((remote["poincare"] == local["poincare"]).all()))
