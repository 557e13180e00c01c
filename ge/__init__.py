"""ge: grammatical evolution (grammar, mapping, initialisation, operators, selection, engine).

The core knows nothing of trees or envs: a fitness is any callable
``(phenotype, seeds) -> Fitness | float``. The fitness plugins (``ge.fitnesses``, found through
:mod:`ge.plugins` by the config's ``[fitness] kind``) are the bridge to ``bt`` and the envs.
Quick start::

    python -m ge evolve --config ge/configs/quickstart.toml

In Python::

    from ge import Evolution, load_config
    from ge.fitnesses.santafe import SantaFeFitness
    state = Evolution(load_config("santafe"), SantaFeFitness()).run()
    print(state.best.phenotype, state.best.fitness.value)
"""

from ge.config import RunConfig, load_config, parse_config
from ge.engine import Evolution, Individual, RunState
from ge.errors import ConfigError, GEError, GrammarError, InitialisationError, PhenotypeParseError
from ge.evaluation import Executor, SerialExecutor
from ge.executors.pool import PoolExecutor
from ge.fitness import Fitness, FitnessFunction
from ge.grammar import Grammar, load_grammar, parse_grammar
from ge.initialisation import Initialiser, InitSpec
from ge.mapper import Mapper, MapResult
from ge.run import run_evolution

__all__ = [
    "ConfigError",
    "Evolution",
    "Executor",
    "Fitness",
    "FitnessFunction",
    "GEError",
    "Grammar",
    "GrammarError",
    "Individual",
    "InitSpec",
    "InitialisationError",
    "Initialiser",
    "MapResult",
    "Mapper",
    "PhenotypeParseError",
    "PoolExecutor",
    "RunConfig",
    "RunState",
    "SerialExecutor",
    "load_config",
    "load_grammar",
    "parse_config",
    "parse_grammar",
    "run_evolution",
]
