"""The benchmark's baseline computes the same numbers (timings are printed, never asserted)."""

import pytest

from adaptive_ros.tools.bench import EXAMPLES, bench_offline, bench_step


@pytest.mark.parametrize('name', EXAMPLES)
def test_step_equals_the_paper_direct_baseline(name):
    r = bench_step(name, n=300)
    assert r['max_rel_effort_difference'] <= 1e-12
    assert r['median_us'] > 0 and r['baseline_median_us'] > 0


@pytest.mark.parametrize('name', EXAMPLES)
def test_offline_loop_equals_the_loop_on_the_baseline(name):
    r = bench_offline(name, steps=500)
    assert r['max_effort_difference'] <= 1e-9
