"""The GE configs shipped in baselines/configs validate, and their fitness plugin accepts them."""

from pathlib import Path

import pytest

from ge.config import load_config
from ge.plugins import check_fitness

CONFIGS = sorted((Path(__file__).resolve().parents[2] / "baselines" / "configs").glob("ge_*.toml"))


def test_the_shipped_configs_are_found():
    assert len(CONFIGS) >= 10


@pytest.mark.parametrize("path", CONFIGS, ids=lambda p: p.name)
def test_shipped_ge_config_validates_and_its_plugin_accepts_it(path):
    cfg = load_config(path)
    check_fitness(cfg)
    assert Path(cfg.grammar.file).exists()
