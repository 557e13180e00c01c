"""The generic Gymnasium fitness plugin (kind "gym") and the shipped examples/ on it."""

import json
import pickle
import subprocess
import sys
from pathlib import Path

import pytest

import bt
from ge.cli import main
from ge.config import load_config
from ge.errors import ConfigError
from ge.evaluation import SerialExecutor
from ge.executors.pool import PoolExecutor
from ge.fitnesses.gym import STRUCTURE, UNSEEN, GymFitness, load_vocabulary
from ge.grammar import load_grammar
from ge.plugins import build_fitness
from ge.run import run_evolution

EXAMPLES = Path(__file__).parents[2] / "examples"
CARTPOLE = EXAMPLES / "cartpole" / "cartpole.toml"
MOUNTAINCAR = EXAMPLES / "mountaincar" / "mountaincar.toml"
SMALL = ("run.population=12", "run.generations=2", "evaluation.episodes=2",
         "evaluation.validation_episodes=3", "fitness.test_episodes=3")
BALANCER = ("fallback(sequence(pole_velocity_above_0_5, push_right), "
            "sequence(inverter(pole_velocity_above_minus_0_5), push_left), "
            "sequence(pole_angle_above_0, push_right), push_left)")


def small(config: Path, out: Path, *more: str):
    return load_config(config, SMALL + more).with_overrides(out=str(out), workers=1,
                                                            progress=False)


def deterministic(result) -> str:
    history = [{k: v for k, v in h.items() if k != "wall_time"} for h in result.state.history]
    summary = {k: v for k, v in result.summary.items() if k not in ("wall_time", "config")}
    return json.dumps([history, summary], sort_keys=True)


@pytest.mark.parametrize("config", [CARTPOLE, MOUNTAINCAR], ids=["cartpole", "mountaincar"])
def test_a_small_example_run_ends_with_the_unseen_return_and_repeats_exactly(config, tmp_path):
    first = run_evolution(small(config, tmp_path / "a"))
    tree = first.summary["tree"]
    assert list(tree)[-1] == UNSEEN
    flown = tree.get("trimmed", tree["pruned"])
    fitness = build_fitness(small(config, tmp_path / "c"))
    assert float(tree[UNSEEN]) == pytest.approx(fitness(flown, fitness.test_seeds).value,
                                                abs=0.005)
    assert fitness.test_seeds == (10000, 10001, 10002)
    assert deterministic(first) == deterministic(run_evolution(small(config, tmp_path / "b")))


def test_the_cli_prints_the_unseen_return_after_the_tree(tmp_path, capsys):
    folder = CARTPOLE.parent
    text = CARTPOLE.read_text()
    for old, new in [("population = 150", "population = 10"), ("episodes = 5", "episodes = 2"),
                     ("validation_episodes = 20", "validation_episodes = 3"),
                     ("test_episodes = 20", "test_episodes = 3"),
                     ('"cartpole.bnf"', f'"{folder / "cartpole.bnf"}"'),
                     ('"vocabulary.py"', f'"{folder / "vocabulary.py"}"')]:
        assert old in text
        text = text.replace(old, new)
    config = tmp_path / "cartpole.toml"
    config.write_text(text)
    code = main(["evolve", "--config", str(config), "--out", str(tmp_path / "run"),
                 "--workers", "1", "--generations", "1", "--quiet"])
    lines = capsys.readouterr().out.splitlines()
    assert code == 0
    at = next(i for i, line in enumerate(lines) if line.startswith(f"{UNSEEN}: "))
    float(lines[at].split(": ")[1])
    assert all(line.split(":")[0] in ("log", "plot", "summary") for line in lines[at + 1:])


def test_fitness_is_the_mean_return_with_tree_extras_and_a_threshold_success():
    fit = GymFitness("CartPole-v1", str(EXAMPLES / "cartpole" / "vocabulary.py"),
                     success_return=475)
    good, bad = fit(BALANCER, (5, 6)), fit("push_left", (5, 6))
    assert good.value == 500.0 and good.extra["success_rate"] == 1.0
    assert [e["outcome"] for e in good.extra["episodes"]] == ["success", "success"]
    assert bad.value < 20 and bad.extra["success_rate"] == 0.0
    assert {e["outcome"] for e in bad.extra["episodes"]} == {"terminated"}
    tree = bt.parse(BALANCER)
    assert (good.extra["complexity"], good.extra["depth"]) == (bt.complexity(tree),
                                                               bt.depth(tree))
    assert [e["seed"] for e in bad.extra["episodes"]] == [5, 6]


def test_the_vocabularys_success_function_decides_success():
    fit = GymFitness("MountainCar-v0", "vocabulary.py", str(EXAMPLES / "mountaincar"))
    rocking = "fallback(sequence(velocity_below_0, push_left), push_right)"
    up, stuck = fit(rocking, (1, 2)), fit("coast", (1, 2))
    assert up.extra["success_rate"] == 1.0 and -200 < up.value
    assert stuck.value == -200.0 and {e["outcome"] for e in stuck.extra["episodes"]} == \
        {"truncated"}


def test_max_steps_cuts_episodes():
    fit = GymFitness("CartPole-v1", str(EXAMPLES / "cartpole" / "vocabulary.py"), max_steps=50)
    assert fit(BALANCER, (0,)).value == 50.0


def test_the_fitness_pickles_into_a_process_pool_without_its_env():
    fit = GymFitness("CartPole-v1", "vocabulary.py", str(EXAMPLES / "cartpole"))
    tasks = [(BALANCER, (1, 2)), ("push_right", (3,)), ("fallback(fly, push_left)", (1,))]
    serial = SerialExecutor(fit).map(tasks)
    clone = pickle.loads(pickle.dumps(fit))
    assert clone._env is None and clone._loaded is None and fit._env is not None
    with PoolExecutor(fit, 2) as pool:
        pooled = pool.map(tasks)
    assert pooled[:2] == serial[:2] and serial[0].value == 500.0
    assert pooled[2].failed and "fly" in pooled[2].extra["error"]


@pytest.mark.parametrize("name", ["cartpole", "mountaincar"])
def test_example_grammars_speak_their_vocabulary_of_at_most_30_lines(name):
    folder = EXAMPLES / name
    vocabulary, _ = load_vocabulary("vocabulary.py", folder)
    words = load_grammar(folder / f"{name}.bnf").terminal_words() - STRUCTURE
    assert words == set(vocabulary.conditions) | set(vocabulary.actions)
    assert len((folder / "vocabulary.py").read_text().splitlines()) <= 30


def _config(tmp_path: Path, fitness: str, evaluation: str = "episodes = 2") -> Path:
    grammar = tmp_path / "g.bnf"
    grammar.write_text((EXAMPLES / "cartpole" / "cartpole.bnf").read_text())
    (tmp_path / "vocabulary.py").write_text(
        (EXAMPLES / "cartpole" / "vocabulary.py").read_text())
    path = tmp_path / "run.toml"
    path.write_text(f'[run]\npopulation = 4\ngenerations = 3\n[grammar]\nfile = "g.bnf"\n'
                    f'[evaluation]\n{evaluation}\n[fitness]\nkind = "gym"\n{fitness}\n')
    return path


OK = 'env_id = "CartPole-v1"\nvocabulary = "vocabulary.py"'


@pytest.mark.parametrize(("fitness", "evaluation", "key"), [
    (OK + "\nepisodes = 3", "episodes = 2", "unknown key 'episodes'"),
    ('vocabulary = "vocabulary.py"', "episodes = 2", "[fitness] env_id"),
    ('env_id = "CartPole-v1"', "episodes = 2", "[fitness] vocabulary"),
    ('env_id = "CartPole-v1"\nvocabulary = "nowhere.py"', "episodes = 2",
     "[fitness] vocabulary"),
    (OK, "episodes = 0", "[evaluation] episodes"),
    (OK + "\nmax_steps = -1", "episodes = 2", "[fitness] max_steps"),
    (OK + "\nsuccess_return = inf", "episodes = 2", "[fitness] success_return"),
    (OK + '\nenv_kwargs = "big"', "episodes = 2", "[fitness] env_kwargs"),
    (OK + "\ntest_seed = 5", "episodes = 2\nrotate_seeds = true", "[fitness] test_seed"),
    (OK + "\ntest_seed = 905", "episodes = 2\nvalidation_episodes = 10\nvalidation_seed = 900",
     "[fitness] test_seed"),
])
def test_bad_settings_fail_at_load_naming_the_key(tmp_path, fitness, evaluation, key):
    with pytest.raises(ConfigError) as err:
        load_config(_config(tmp_path, fitness, evaluation))
    assert key in str(err.value) and str(tmp_path / "run.toml") in str(err.value)


def test_test_seeds_next_to_the_training_seeds_are_fine(tmp_path):
    cfg = load_config(_config(tmp_path, OK + "\ntest_seed = 8\ntest_episodes = 2",
                              "episodes = 2\nrotate_seeds = true"))  # trains on 0-7
    assert build_fitness(cfg).test_seeds == (8, 9)


@pytest.mark.parametrize(("fitness", "vocabulary", "key"), [
    ('env_id = "NoSuchEnv-v0"\nvocabulary = "vocabulary.py"', None, "[fitness] env_id"),
    (OK + "\nenv_kwargs = { gravity = 1 }", None, "[fitness] env_kwargs"),
    ('env_id = "CartPole-v1"\nvocabulary = "no_such_module:vocab"', None,
     "[fitness] vocabulary: cannot load"),
    (OK, "conditions = {}\n", "[fitness] vocabulary: cannot load"),
    (OK, "raise RuntimeError('broken')\n", "RuntimeError: broken"),
    (OK, "conditions = {'far': lambda obs: obs[9] > 0}\nactions = {'push_left': 0}\n",
     "condition 'far' fails"),
    (OK, "conditions = {}\nactions = {'push_left': 0, 'jump': 5}\n", "action 'jump' = 5"),
    (OK, "conditions = {}\nactions = {'push_left': 0, 'push_right': 1}\n",
     "[grammar] file: leaves the vocabulary does not know: cart_position_above_0"),
    (OK + "\nsuccess_return = 400",
     "import pathlib, runpy\nbase = runpy.run_path(str(pathlib.Path(__file__).with_name("
     "'base.py')))\nconditions, actions = base['conditions'], base['actions']\n"
     "def success(episode):\n    return True\n",
     "[fitness] success_return"),
])
def test_a_bad_env_or_vocabulary_fails_before_generation_0_naming_the_key(
        tmp_path, fitness, vocabulary, key):
    cfg_path = _config(tmp_path, fitness)
    (tmp_path / "base.py").write_text((tmp_path / "vocabulary.py").read_text())
    if vocabulary is not None:
        (tmp_path / "vocabulary.py").write_text(vocabulary)
    cfg = load_config(cfg_path)
    with pytest.raises(ConfigError) as err:
        build_fitness(cfg)
    message = str(err.value)
    assert key in message and str(cfg_path) in message and "\n" not in message


def test_the_plugin_imports_no_recon():
    code = "import sys, ge.fitnesses.gym; print(sorted(m for m in sys.modules " \
           "if m.split('.')[0] == 'recon_env' or m == 'ge.fitnesses.recon'))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    assert out.strip() == "[]"
