"""The Executor: function(model, *args) where the runs are, in order, in this process or in workers."""

import os

import pytest

import modelgen
from modelgen.execute import Executor


def _where(model, k: int) -> tuple[int, str, int]:
    return k, model.name, os.getpid()


@pytest.mark.parametrize("workers", [1, 2])
def test_gather_returns_every_call_in_order_and_workers_hold_the_model(workers):
    spur = modelgen.load_model(model="spur")
    with Executor(spur, workers, None) as executor:
        done = executor.gather(_where, [(k,) for k in range(6)])
    assert [(k, name) for k, name, _ in done] == [(k, "spur") for k in range(6)]
    in_this_process = {pid for *_, pid in done} == {os.getpid()}
    assert in_this_process == (workers == 1)
