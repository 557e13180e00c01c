"""recon_env: the Recon-v0 airborne-reconnaissance environment (Gymnasium).

``import recon_env`` registers ``Recon-v0``; ``gymnasium.make("recon_env:Recon-v0")`` works
without importing it first. ``recon_env.parallel_env(...)`` is the PettingZoo team version.
The hot modules may run compiled (see ``setup.py``); ``RECON_PURE_PYTHON=1`` forces their
Python sources (:mod:`recon_env._pure`).
"""

from gymnasium.envs.registration import register, registry

from recon_env import _pure

with _pure.source_first():  # every compiled module is first imported here (see _pure)
    from recon_env.env import InvalidActionError, ReconEnv
    from recon_env.mission import MissionRecord
    from recon_env.parallel import ReconParallelEnv, aec_env, parallel_env
    from recon_env.scenario import Scenario, ScenarioError, list_scenarios, load_scenario
    from recon_env.tacview import TacviewParallelRecorder, TacviewRecorder
    from recon_env.vocabulary import RedVocabulary, Vocabulary, red_vocabulary, vocabulary
    from recon_env.world import World

if "Recon-v0" not in registry:
    register(id="Recon-v0", entry_point="recon_env.env:ReconEnv")

__all__ = [
    "InvalidActionError", "MissionRecord", "ReconEnv", "ReconParallelEnv", "RedVocabulary",
    "Scenario", "ScenarioError", "TacviewParallelRecorder", "TacviewRecorder", "Vocabulary",
    "World", "aec_env", "list_scenarios", "load_scenario", "parallel_env", "red_vocabulary",
    "vocabulary",
]
