"""The process pool survives workers that die or hang; results match the serial executor's."""

import signal

import pytest
from faulty import Faulty

from ge.config import parse_config
from ge.engine import Evolution
from ge.evaluation import SerialExecutor
from ge.executors.pool import PoolExecutor
from ge.fitnesses.santafe import SantaFeFitness

TASKS = [(p, ()) for p in ("move", "left", "if_food_ahead(move, right)", "right move", "move")]
TINY = {"run": {"seed": 4, "population": 24, "generations": 3},
        "grammar": {"file": "santafe"}, "init": {"max_size": 20, "max_depth": 8},
        "fitness": {"kind": "santafe"}}


@pytest.fixture(scope="module")
def expected():
    return SerialExecutor(SantaFeFitness()).map(TASKS)


@pytest.mark.parametrize("does, code", [("kill", -signal.SIGKILL), ("segfault", -signal.SIGSEGV)])
def test_a_task_whose_worker_always_dies_is_scored_worst_after_its_retries(expected, does, code):
    with PoolExecutor(Faulty(does, "left"), 2, retries=1, batch=2) as pool:
        results = pool.map(TASKS)
        assert pool.replaced == 2  # the first try and one retry
        again = pool.map(TASKS[:1])  # the replaced workers serve on
    assert results[1].failed and f"exit code {code}" in results[1].extra["error"]
    assert "2 attempts" in results[1].extra["error"]
    assert [r for i, r in enumerate(results) if i != 1] == [expected[i] for i in (0, 2, 3, 4)]
    assert again == expected[:1]


def test_a_worker_killed_once_is_replaced_and_its_task_retried(expected, tmp_path):
    with PoolExecutor(Faulty("kill", "left", once=str(tmp_path)), 2, retries=1) as pool:
        assert pool.map(TASKS) == expected
        assert pool.replaced == 1


def test_a_task_past_its_time_limit_is_stopped_and_scored_worst(expected):
    fitness = Faulty("hang", "right move")
    with PoolExecutor(fitness, 2, time_limit=lambda task: 1.0) as pool:
        results = pool.map(TASKS)
        assert pool.replaced == 1
    assert results[3].failed and results[3].extra["timeout"] is True
    assert "time limit (1 s)" in results[3].extra["error"]
    assert results[:3] + results[4:] == expected[:3] + expected[4:]


def test_an_evolution_whose_fitness_kills_its_workers_runs_to_the_end_as_if_it_raised():
    cfg = parse_config(TINY)
    serial = Evolution(cfg, Faulty("raise", 9), SerialExecutor(Faulty("raise", 9))).run()
    with PoolExecutor(Faulty("kill", 9), 2, retries=0) as pool:
        pooled = Evolution(cfg, Faulty("kill", 9), pool).run()
        assert pool.replaced > 0
    assert sum(h["errors"] for h in pooled.history) == pool.replaced
    assert [i.genome for i in pooled.population] == [i.genome for i in serial.population]
    assert [h["best"] for h in pooled.history] == [h["best"] for h in serial.history]
