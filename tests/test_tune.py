"""
adaptive-ros-tune: a gain search on a Monte-Carlo set, reproducible and resumable.

Small searches on the one-link example (6 plants over 0.1 s per candidate). A seed gives the
same study; the best candidate's cost is what its gains cost when measured again; best.yaml
runs as an experiment of its own; a study resumes from its storage up to ``candidates``.
"""

import json

import numpy as np
import pytest
import yaml

from adaptive_ros.batch.campaign import run_chunk
from adaptive_ros.batch.tune import candidate
from adaptive_ros.batch.tune import cost
from adaptive_ros.batch.tune import load_tune
from adaptive_ros.config import load_experiment
from adaptive_ros.tools import tune as cli
from conftest import CONFIG

SPEC = {'experiment': f'{CONFIG}/one_link.yaml',
        'campaign': {'trials': 6, 'seed': 2, 'chunk': 3, 'duration': 0.1,
                     'draw': {'plant_simulator.parameters.m': {'uniform': [0.8, 1.2]}}},
        'search': {'adaptive_controller.Y': [0.3, 3.0], 'adaptive_controller.Z': [0.3, 3.0]},
        'cost': {'percentile': 95, 'effort_limit': 200.0},
        'sampler': 'tpe', 'candidates': 6, 'seed': 4}


def write(tmp_path, **changes) -> str:
    path = tmp_path / 'tune.yaml'
    path.write_text(yaml.safe_dump({**SPEC, **changes}))
    return str(path)


def run(tmp_path, name, **changes) -> dict:
    out = tmp_path / name
    assert cli.main([write(tmp_path, **changes), '--output', str(out), '--workers', '1']) == 0
    return json.loads((out / 'report.json').read_text())


@pytest.fixture(scope='module')
def study(tmp_path_factory):
    d = tmp_path_factory.mktemp('tune')
    return d, run(d, 'a')


def test_the_best_candidate_costs_what_its_gains_cost(study):
    d, report = study
    assert report['candidates'] == 6 and len(report['history']) == 6
    best = report['best']
    assert best['cost'] == min(h['cost'] for h in report['history'])
    spec = load_tune(str(d / 'tune.yaml'))
    again, _ = cost(spec, run_chunk(spec.campaign, 0, spec.campaign.total,
                                    candidate(spec, best['factors'])))
    assert again == best['cost']


def test_best_yaml_is_an_experiment_with_the_best_gains(study):
    d, report = study
    exp = load_experiment(report['best_yaml'])
    base = load_experiment(f'{CONFIG}/one_link.yaml')
    for name, factor in report['best']['factors'].items():
        param = name.split('.', 1)[1]
        np.testing.assert_allclose(exp.nodes['adaptive_controller'][param],
                                   np.array(base.nodes['adaptive_controller'][param]) * factor,
                                   rtol=1e-15)


def test_the_same_seed_gives_the_same_study(study):
    d, report = study
    again = run(d, 'b')
    assert again['history'] == report['history']
    assert again['best']['factors'] == report['best']['factors']


def test_a_study_resumes_from_its_storage(tmp_path):
    first = run(tmp_path, 'r', candidates=3)
    resumed = run(tmp_path, 'r', candidates=6)
    assert resumed['candidates'] == 6
    assert resumed['history'][:3] == first['history']


def test_cma_es_searches_too(tmp_path):
    report = run(tmp_path, 'c', sampler='cmaes')
    assert report['sampler'] == 'cmaes' and report['candidates'] == 6
    assert report['best']['cost'] < 1.0          # a feasible candidate was found
