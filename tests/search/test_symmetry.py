from pathlib import Path

import pytest

from robarch.pddl import ground, parse_domain_file, parse_problem_file
from robarch.search import Status, solve, validate_plan
from robarch.search.compiled import Compiled
from robarch.search.symmetry import find_symmetries, retrace

DATA = Path(__file__).parent / "data"
PDDL = Path(__file__).parents[1] / "pddl" / "data"


def _load(folder, d, p):
    dom = parse_domain_file(folder / d)
    prob = parse_problem_file(folder / p, domain=dom)
    return dom, prob, ground(dom, prob)


@pytest.fixture(scope="module")
def gripper():
    return _load(DATA, "gripper_domain.pddl", "gripper_problem.pddl")


def test_interchangeable_objects_are_found(gripper):
    _, _, t = gripper
    sym = find_symmetries(t)
    assert sym.classes == (("b1", "b2", "b3", "b4"), ("left", "right"))
    assert sym.order == 24 * 2


def test_a_goal_that_names_an_object_breaks_its_symmetry(gripper):
    d, _, _ = gripper
    text = (DATA / "gripper_problem.pddl").read_text().replace("(at b4 roomb)", "(at b4 rooma)")
    from robarch.pddl import parse_problem

    t = ground(d, parse_problem(text, "p.pddl", domain=d))
    assert find_symmetries(t).classes == (("b1", "b2", "b3"), ("left", "right"))


def test_objects_of_different_static_types_are_not_symmetric():
    # the E05 clamp problem: two CL3 and two CL3M clamps; a CL3 never swaps with a CL3M
    _, _, t = _load(PDDL, "clamps_domain.pddl", "cantibox_left_e05.pddl")
    classes = find_symmetries(t).classes
    clamps = [cl for cl in classes if any(x.startswith("c") for x in cl)]
    assert clamps and all(len(cl) == 2 for cl in clamps)
    types = {f for f in t.static if f[0] == "clamp_of_type"}
    for cl in clamps:
        assert len({next(ty for (_, (c, ty)) in types if c == x) for x in cl}) == 1


def test_canonical_form_is_the_same_on_a_whole_orbit(gripper):
    _, _, t = gripper
    c = Compiled(t)
    sym = find_symmetries(t, c)
    s = c.init
    for o in c.applicable(s):
        if t.operators[o].name == "pick":
            s1 = c.apply(s, o)
            images = {p(s1) for p in sym.elements} | {s1}
            assert len(images) > 1
            assert {sym.canon(x) for x in images} == {sym.canon(s1)}
            break
    else:
        raise AssertionError("no pick applicable")


def test_optimal_search_with_symmetry_expands_fewer_states_for_the_same_cost(gripper):
    d, p, t = gripper
    plain = solve(t, optimal=True, symmetry=False)
    reduced = solve(t, optimal=True)
    assert plain.status is reduced.status is Status.SOLVED_OPTIMALLY
    assert reduced.plan.cost == plain.plan.cost
    assert reduced.statistics.expanded < plain.statistics.expanded / 2
    assert "symmetry(48)" in reduced.configuration
    assert validate_plan((d, p), reduced.plan).valid


def test_retrace_rejects_a_path_that_leaves_the_orbits(gripper):
    _, _, t = gripper
    c = Compiled(t)
    sym = find_symmetries(t, c)
    with pytest.raises(AssertionError):
        retrace(c, sym, [sym.canon(c.init), sym.canon(c.init) ^ 1])
