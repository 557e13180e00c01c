"""The experiment reports' evolved picks ship as trees that fly by name, equal to the reports'."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

import bt
import recon_env
from baselines import list_trees, load_tree, tree_path
from baselines.compare import load_entry

REPO = Path(__file__).resolve().parents[2]
EXPERIMENTS = ("experiment1", "experiment2", "experiment3")
# what baselines.report writes above the picked tree: "Best evolved (RUN, steps; ...):" and the
# tree in a fenced block
QUOTE = re.compile(r"^Best evolved \((?P<run>ge-seed(?P<seed>\d+)),[^\n]*\n\n```\n(?P<tree>.*?)```",
                   re.S | re.M)


def header(text: str) -> str:
    return "\n".join(line for line in text.splitlines() if line.startswith("#"))


@pytest.mark.parametrize("experiment", EXPERIMENTS)
def test_shipped_pick_is_the_tree_its_report_evaluated(experiment):
    name = f"evolved_{experiment}"
    assert name in list_trees()
    text = load_tree(name)
    vocab = recon_env.vocabulary()
    tree = bt.parse(text, vocab, source=name)  # binds: every leaf is in the recon vocabulary
    doc = (REPO / "docs" / "experiments" / f"{experiment}.md").read_text(encoding="utf-8")
    quote = QUOTE.search(doc)
    assert quote, f"{experiment}.md quotes no evolved tree"
    assert bt.to_text(tree) == bt.to_text(bt.parse(quote["tree"], vocab))
    # the header says where it came from, and agrees with the report on which run that was
    head = header(text)
    assert f"GE run {quote['run']}," in head and f"run seed {quote['seed']}." in head
    assert f"--seed {quote['seed']} " in head and f"--config {experiment}" in head
    assert f"{bt.complexity(tree)} nodes, depth {bt.depth(tree)}." in head
    assert re.search(r"Commits: evolved for [0-9a-f]{7}", head)
    for config in re.findall(r"baselines/configs/\S+\.toml", head):
        assert (REPO / config).is_file(), config
    # in the report's table the run's row has the same size
    assert f"| {quote['run']} (evolved) | " in doc
    assert re.search(rf"\| {quote['run']} \(evolved\) \|[^\n]*\| {bt.complexity(tree)} "
                     rf"\| {bt.depth(tree)} \|", doc)


def test_evolved_trees_load_by_name_like_the_baseline():
    entry = load_entry("evolved_experiment3")
    assert entry.name == "evolved_experiment3" and not entry.ppo
    assert entry.text == tree_path("evolved_experiment3").read_text(encoding="utf-8")
    assert load_entry("baseline").name == "baseline"


GENERATOR_PICKS = [name for name in list_trees() if name.startswith("evolved_generator")]


def test_generator_picks_are_found():
    assert {"evolved_generator", "evolved_generator_broad"} <= set(GENERATOR_PICKS)


@pytest.mark.parametrize("name", GENERATOR_PICKS)
def test_generator_pick_header_names_its_config_size_and_log(name):
    """A designated pick of issue 23 says which config and run made it, its size, and the log of
    docs/generalisation.md that designated it; that log names the shipped file."""
    text = load_tree(name)
    tree = bt.parse(text, recon_env.vocabulary(), source=name)
    head = header(text)
    config = re.search(r"Config: (baselines/configs/(\S+)\.toml); run seed (\d+)\.", head)
    assert config and (REPO / config[1]).is_file()
    assert f"configuration {config[2]} " in head.replace("\n# ", " ")
    assert f"--config {config[1]}" in head
    assert f"/seed{config[3]}/best.txt" in head
    assert f"{bt.complexity(tree)} nodes, depth {bt.depth(tree)}." in head
    log = re.search(r"log (\d+)\)", head)
    assert log, "the header names no log of docs/generalisation.md"
    doc = (REPO / "docs" / "generalisation.md").read_text(encoding="utf-8")
    section = doc.split(f"\n**{log[1]}. ", 1)[1].split("\n**", 1)[0]  # up to its suite flight
    assert f"`baselines/trees/{name}.bt`" in section and f"seed {config[3]}'s" in section
