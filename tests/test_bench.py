"""The benchmark's baseline computes the same numbers (timings are printed, never asserted)."""

import pytest

from adaptive_ros.tools.bench import bench_offline
from adaptive_ros.tools.bench import bench_step
from adaptive_ros.tools.bench import EXAMPLES


@pytest.mark.parametrize('name', EXAMPLES)
def test_step_equals_the_paper_direct_baseline(name):
    # From the same random parameters (every law moves the effort from the first step), the fast
    # step and the paper-direct one give the same efforts and parameters: measured 2e-16 to 1e-15
    # relative over 300 steps.
    r = bench_step(name, n=300, random_start=True)
    assert r['max_rel_effort_difference'] <= 1e-12
    assert r['max_rel_parameter_difference'] <= 1e-12


@pytest.mark.parametrize('name', EXAMPLES)
def test_offline_loop_equals_the_loop_on_the_baseline(name):
    r = bench_offline(name, steps=500)
    assert r['max_effort_difference'] <= 1e-9
