"""The mission generator: seeded, valid, spanning the schema, and solvable by the oracle."""

from __future__ import annotations

import copy
import math
import tomllib
from collections import Counter
from concurrent.futures import ProcessPoolExecutor
from importlib import resources
from pathlib import Path

import gymnasium as gym
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import recon_env  # noqa: F401  (registers Recon-v0)
from recon_env import generator
from recon_env.fuel import fuel_need
from recon_env.generator import (
    AIR_TEMPLATES,
    GROUND_TEMPLATES,
    Strata,
    draw_dict,
    generate,
    list_presets,
    load_distribution,
    parse_distribution,
    template_of,
)
from recon_env.oracle import fly
from recon_env.scenario import ScenarioError, load_scenario, parse_scenario

ORACLE_SHARE = 0.7  # the oracle must solve at least this share of every preset's draws


def preset_dict(name: str = "default") -> dict:
    text = (resources.files("recon_env") / "distributions" / f"{name}.toml").read_text()
    return tomllib.loads(text)


def test_presets():
    assert {"easy", "default", "hard", "broad"} <= set(list_presets())


def test_broad_preset_follows_its_rule():
    """broad.toml's header: the hull of the three presets' ranges, widened by half its width
    on each side and cut to the file format's bounds; probabilities their mean; templates
    equally likely."""
    presets = [load_distribution(n) for n in ("easy", "default", "hard")]
    broad = load_distribution("broad")
    for table, fields in generator.RANGES.items():
        for field, (least, greatest) in fields.items():
            lo = min(d.range(table, field)[0] for d in presets)
            hi = max(d.range(table, field)[1] for d in presets)
            want = (max(least, lo - (hi - lo) / 2), min(greatest, hi + (hi - lo) / 2))
            assert broad.range(table, field) == pytest.approx(want), (table, field)
    for table, fields in broad.scalars.items():
        for field, value in fields.items():
            mean = sum(d.scalars[table][field] for d in presets) / len(presets)
            assert value == pytest.approx(mean), (table, field)
    assert all(set(w.values()) == {1.0} for w in broad.templates.values())


def test_same_number_same_scenario_and_numbers_differ():
    a, b = generate("default", 12), generate("default", 12)
    assert a == b and a.kind.startswith("default:")
    assert generate("default", 13) != a


def test_names_work_wherever_a_scenario_is_accepted():
    assert load_scenario("gen:hard~4") == generate("hard", 4)
    env = gym.make("Recon-v0", scenario="gen:default~3")
    obs, _ = env.reset(seed=0)
    env.step(env.action_space.sample())
    assert env.unwrapped.scenario.name == "gen:default~3"


@pytest.mark.parametrize("name", ["gen:default", "gen:default~x", "gen:~3", "gen:nosuch~1",
                                  "gen:default~-1"])
def test_bad_generated_names_are_scenario_errors(name):
    with pytest.raises(ScenarioError, match="gen:|nosuch"):
        load_scenario(name)


def test_printed_draw_loads_to_the_same_scenario(tmp_path, capsys):
    assert generator.main(["hard", "21"]) == 0
    path = tmp_path / "draw.toml"
    path.write_text(capsys.readouterr().out)
    assert load_scenario(path) == generate("hard", 21)


def test_cli_error_is_one_line_and_exit_2(capsys):
    assert generator.main(["nosuch", "1"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "nosuch" in err


def test_draws_span_the_schema():
    draws = [generate("default", k) for k in range(300)]
    kinds = Counter(s.kind.split(":")[1] for s in draws)
    grounds = {k.split("+")[0] for k in kinds}
    airs = {k.split("+")[1] for k in kinds}
    assert grounds == set(GROUND_TEMPLATES) and airs == set(AIR_TEMPLATES)

    def spread(values, lo_share=0.3):
        values = sorted(values)
        return values[-1] - values[0] > lo_share * values[-1]

    assert spread([s.search_area.radius for s in draws])
    assert spread([s.sensor.detect_range for s in draws])
    assert spread([s.sensor.field_of_view for s in draws], 0.2)
    assert spread([s.comms.range for s in draws])
    assert spread([fuel_need(s).margin for s in draws[:60]], 0.2)
    assert {len(s.route.waypoints) for s in draws} == {1, 2, 3}
    assert any(s.agent.east or s.agent.north for s in draws)  # airborne starts
    assert any(not s.search_area.randomize_target for s in draws)
    kills = {t.kill.model for s in draws for t in s.ground_threats}
    assert kills == {"exposure", "probability"}


def test_fuel_margin_follows_the_distribution():
    lo, hi = load_distribution("hard").range("fuel", "margin")
    for k in range(40):
        margin = fuel_need(generate("hard", k)).margin
        assert lo - 0.01 <= margin <= hi + 0.01


# sha256 of the TOML of draws 0, 1, 2, 1,000,000 and 2,000,000 of every built-in preset, taken
# before bingo_burn_factor existed: a new optional field must leave old draws as they were.
PRESET_DRAWS_SHA256 = "ff55aad30932123ce10b0be44f0d19fc80d76d8e6801ccd2b17180e376a92fc0"


def test_the_built_in_presets_draw_what_they_drew_before():
    import hashlib

    import tomli_w

    digest = hashlib.sha256()
    for preset in list_presets():
        dist = load_distribution(preset)
        for k in (0, 1, 2, 1_000_000, 2_000_000):
            digest.update(tomli_w.dumps(draw_dict(dist, k)).encode())
    assert digest.hexdigest() == PRESET_DRAWS_SHA256


def test_bingo_burn_factor_sets_the_bingo_burn_from_the_route_altitude_and_nothing_else():
    from recon_env.fuel import level_burn_kg_s

    data = preset_dict()
    data["limits"]["bingo_burn_factor"] = 1.05
    fitted = parse_distribution(data, "fitted.toml")
    plain = load_distribution("default")
    for k in range(20):
        a, b = draw_dict(plain, k), draw_dict(fitted, k)
        burn = b["limits"].pop("cruise_burn_kg_s")
        assert a == b and "cruise_burn_kg_s" not in a["limits"]
        altitude, speed = a["route"]["waypoints"][-1][2], a["agent"]["cruise_speed_mps"]
        assert burn == pytest.approx(1.05 * level_burn_kg_s(altitude, speed), abs=1e-4)
        assert parse_scenario({**b, "limits": {**b["limits"], "cruise_burn_kg_s": burn}},
                              "x").limits.cruise_burn_kg_s == burn


def test_belt_has_a_gap_and_guarded_target_is_inside_its_ring():
    belts = guards = 0
    for k in range(400):
        s = generate("hard", k)
        if s.kind.startswith("hard:belt_gap"):
            belts += 1
            assert 3 <= len(s.ground_threats) <= 5
        if s.kind.startswith("hard:guarded_target"):
            guards += 1
            g, area = s.ground_threats[0], s.search_area
            assert not area.randomize_target
            assert math.hypot(g.east - area.target_east,
                              g.north - area.target_north) <= g.engagement_radius
    assert belts > 20 and guards > 20


@pytest.mark.parametrize("field,value,match", [
    (("fuel", "margin"), [2.0, 1.0], "fuel.margin"),
    (("sensor", "detect_range_m"), "far", "sensor.detect_range_m"),
    (("ground", "templates"), {"none": 0.0}, "ground.templates"),
    (("ground", "templates"), {"moat": 1.0}, "moat"),
    (("start", "at_base"), 1.5, "start.at_base"),
    (("limits", "bingo_burn_factor"), 3.0, "limits.bingo_burn_factor"),
])
def test_bad_distribution_names_the_field(field, value, match):
    data = preset_dict()
    data[field[0]][field[1]] = value
    with pytest.raises(ScenarioError, match=match):
        parse_distribution(data, "my.toml")


def test_non_utf8_distribution_file(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_bytes(b"name = \"\xff\"\n")
    with pytest.raises(ScenarioError, match="bad.toml: not UTF-8"):
        load_distribution(path)


def test_template_of_reads_a_draws_kind_and_passes_other_tags_through():
    assert template_of("default:guarded_target+patrol_over_area") == "guarded_target"
    assert template_of("my/file:none+crossing_patrols", "air") == "crossing_patrols"
    assert template_of("hand-written") == "hand-written"
    assert template_of("") == ""


@pytest.mark.parametrize("table", ["ground", "air"])
def test_strata_hold_each_template_equally_often_in_any_block(table):
    dist = load_distribution("default")
    strata = Strata(dist, table)
    weighted = [n for n, w in dist.templates[table].items() if w > 0]
    assert set(strata.names) == set(weighted)
    n = len(strata.names)
    draws = [strata.draw(k) for k in range(12 * n)]
    assert len(set(draws)) == len(draws)  # no draw twice
    for start in range(0, 12 * n - 6 * n + 1, 7):  # any block of 6 n consecutive indices
        block = Counter(template_of(draw_dict(dist, d)["kind"], table)
                        for d in draws[start:start + 6 * n])
        assert block == dict.fromkeys(strata.names, 6)
    for name in strata.names:  # within a template, the distribution's own draws in order
        mine = draws[strata.names.index(name)::n]
        plain = [k for k in range(max(draws) + 1)
                 if template_of(draw_dict(dist, k)["kind"], table) == name]
        assert mine == plain[:len(mine)]
    assert Strata(dist, table).draw(5 * n - 1) == draws[5 * n - 1]  # the same, asked afresh
    assert 0.5 < strata.expected(12 * n - 1) / max(draws[-n:]) < 2.0
    assert strata.expected(12 * n - 1) == Strata(dist, table).expected(12 * n - 1)  # not drawn


def test_strata_of_an_unknown_table_are_refused():
    with pytest.raises(ValueError, match="table"):
        Strata(load_distribution("default"), "sea")


def _mutations():
    fields = [(t, f) for t, fs in generator.RANGES.items() for f in fs]
    fields += [(t, f) for t, fs in generator.SCALARS.items() for f in fs]
    values = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-10**9, 10**9),
                       st.lists(st.floats(allow_nan=True), max_size=3), st.text(max_size=3),
                       st.booleans(), st.none())
    return st.lists(st.tuples(st.sampled_from(fields), values), min_size=1, max_size=4)


@settings(max_examples=150, deadline=None)
@given(_mutations(), st.integers(0, 50))
def test_any_distribution_file_gives_a_scenario_or_a_scenario_error(changes, number):
    data = copy.deepcopy(preset_dict("default"))
    for (table, field), value in changes:
        if value is None:
            data[table].pop(field, None)
        else:
            data[table][field] = value
    try:
        dist = parse_distribution(data, "my.toml")
    except ScenarioError:
        return
    try:
        scenario = generate(dist, number)
    except ScenarioError:
        return
    assert parse_scenario(generator.draw_dict(dist, number), "again") == scenario


def _oracle_successes(preset: str, numbers: range) -> int:
    return sum(fly(f"gen:{preset}~{k}", k).outcome == "success" for k in numbers)


def oracle_share(preset: str, draws: int) -> float:
    halves = [range(0, draws // 2), range(draws // 2, draws)]
    with ProcessPoolExecutor(2) as pool:
        return sum(pool.map(_oracle_successes, [preset] * 2, halves)) / draws


@pytest.mark.parametrize("preset", ["easy", "default", "hard", "broad"])
def test_oracle_solves_most_draws_of_each_preset(preset):
    share = oracle_share(preset, 2000)
    assert share >= ORACLE_SHARE, f"{preset}: the oracle solved {share:.3f} of 2000 draws"


TRAINING_FILES = sorted((Path(__file__).resolve().parents[2] / "baselines" / "distributions")
                        .glob("*.toml"))


@pytest.mark.parametrize("path", TRAINING_FILES, ids=lambda p: p.stem)
def test_oracle_solves_most_draws_of_each_distribution_file_configs_train_on(path):
    share = oracle_share(str(path), 400)
    assert share >= ORACLE_SHARE, f"{path.name}: the oracle solved {share:.3f} of 400 draws"


@pytest.mark.slow
@pytest.mark.parametrize("preset", ["easy", "default", "hard", "broad"])
def test_oracle_solves_most_of_10000_draws(preset):
    share = oracle_share(preset, 10000)
    assert share >= ORACLE_SHARE, f"{preset}: the oracle solved {share:.3f} of 10000 draws"
