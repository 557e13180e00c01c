"""The Santa Fe ant simulator: Koza's known solution, hand cases, bad input."""

import pytest

from ge.fitnesses.santafe import (
    AntProgramError,
    SantaFeFitness,
    TrailError,
    load_trail,
    measure,
    parse_program,
    simulate,
)

KOZA = ("if_food_ahead(move, left if_food_ahead(move, right) right left right "
        "if_food_ahead(move, left) move)")


def test_the_shipped_trail():
    trail = load_trail()
    assert (trail.width, trail.height, trail.start, trail.pellets) == (32, 32, (0, 0), 89)


def test_kozas_solution_eats_every_pellet():
    trail = load_trail()
    result = simulate(KOZA, trail, 615)
    assert result.eaten == 89
    # Our step count (every left/right/move is one step, the food test is free): the last
    # pellet goes at step 538; with one step fewer the ant is still short of it.
    assert result.last_food_step == result.steps == 538
    assert simulate(KOZA, trail, 537).eaten == 88
    fit = SantaFeFitness()(KOZA)
    assert fit.value == 89 and fit.extra["success_rate"] == 1.0
    assert (fit.extra["complexity"], fit.extra["depth"]) == (13, 3) == measure(parse_program(KOZA))


def test_hand_cases():
    trail = load_trail()
    assert simulate("move", trail, 615).eaten == 3  # the three pellets east of the start
    assert simulate("move", trail, 2).eaten == 2
    r = simulate("left right", trail, 615)
    assert (r.eaten, r.steps) == (0, 615)
    # right turns south: column 0 has no food below the start
    assert simulate("right move move move", trail, 4).eaten == 0


@pytest.mark.parametrize("text", ["", "jump", "if_food_ahead(move)", "if_food_ahead(, move)",
                                  "move)", "if_food_ahead(move, left"])
def test_bad_programs_raise(text):
    with pytest.raises(AntProgramError):
        parse_program(text)


@pytest.mark.parametrize(
    ("text", "needle"),
    [("S#\n#\n", ":2: row has 1 cells"), ("S#x\n", ":1: unexpected 'x'"), ("##\n", "no start"),
     ("SS\n", "second start"), ("\n", "empty trail")],
)
def test_bad_trails_raise(tmp_path, text, needle):
    path = tmp_path / "t.txt"
    path.write_text(text)
    with pytest.raises(TrailError, match=needle):
        load_trail(path)
