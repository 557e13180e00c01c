"""Multi-fidelity: a kinematic screen, the top k re-flown on JSBSim, fidelity in the log."""

import json

import pytest

from ge.config import parse_config
from ge.fitnesses.recon import RolloutFitness
from ge.run import run_evolution

CONFIG = {
    "run": {"seed": 3, "population": 8, "generations": 1, "workers": 1, "progress": False},
    "grammar": {"file": "recon", "max_depth": 20},
    "init": {"method": "ptc2", "min_size": 12, "max_size": 30, "max_depth": 12},
    "selection": {"elitism": 2},
    "evaluation": {"episodes": 1, "seed": 100, "refine_top": 2},
    "fitness": {"kind": "rollout", "scenarios": ["scenario1"]},
}


@pytest.mark.slow  # about 8 s of JSBSim episodes
def test_the_top_two_are_refined_on_jsbsim_and_the_log_says_so(tmp_path):
    cfg = parse_config({**CONFIG, "run": {**CONFIG["run"], "out": str(tmp_path)}})
    result = run_evolution(cfg)
    records = [json.loads(x) for x in (tmp_path / "generations.jsonl").read_text().splitlines()]
    assert [r["refine_evaluations"] for r in records][0] == 2
    assert all(r["refined"] >= 2 and r["fidelity_best"] in ("kinematic", "jsbsim")
               for r in records)
    pop = result.state.population
    refined = {i.phenotype for i in pop if i.fitness.extra["fidelity"] == "jsbsim"}
    assert len(refined) == 2 and sum(i.fitness.extra["fidelity"] == "kinematic" for i in pop)
    seeds = cfg.evaluation.seeds(1)
    kinematic = RolloutFitness(scenarios=("scenario1",), max_steps=0)
    jsbsim = RolloutFitness(scenarios=("scenario1",), flight_model="jsbsim", max_steps=0)
    try:
        for ind in pop[:4]:
            judge, other = (jsbsim, kinematic) if ind.phenotype in refined else (kinematic, None)
            fit = judge(ind.phenotype, seeds)
            assert (ind.fitness.value, ind.fitness.extra["episodes"]) == (fit.value,
                                                                         fit.extra["episodes"])
            if other is not None:  # the two flight models fly differently (steps, outcome)
                assert other(ind.phenotype, seeds).extra["episodes"] != fit.extra["episodes"]
    finally:
        kinematic.close()
        jsbsim.close()
