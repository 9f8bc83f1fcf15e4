"""A lay that cannot exist is refused when the file is built, naming the keys: a pipe that
floats, a top tension that cannot hold the suspended pipe, a pipe stretched past reason."""
import pytest
from conftest import problem_data

from offshore_ocp.devices import build_problem
from offshore_ocp.io.config import parse_config


@pytest.mark.parametrize("block, key, value, message", [
    ("pipe", "steel_density", 1000.0, r"^pipe: the pipe floats \(submerged weight -\d+ N/m\)"),
    ("pipe", "outer_diameter", 2.0, r"^pipe: the pipe floats"),
    ("pipeline", "top_tension_kN", 1.0, r"^pipeline\.top_tension_kN: 1 kN cannot hold the suspended pipe: it must "
                                        r"exceed the submerged weight times the height, 17\d kN"),
    ("pipe", "youngs_modulus", 1e9, r"^pipeline\.top_tension_kN: 1300 kN stretches the pipe by 7\.\d %"),
])
def test_an_impossible_lay_is_refused_with_its_keys(block, key, value, message):
    data = problem_data("reel_lay.yaml")
    data[block][key] = value
    with pytest.raises(ValueError, match=message):
        build_problem(parse_config(data))


def test_the_reference_lay_passes_the_checks():
    assert build_problem(parse_config(problem_data("reel_lay.yaml"))).intervals > 0
