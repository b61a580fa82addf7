import pytest

from robarch.baseline import build_order
from robarch.errors import InputError

from .conftest import make_design


def _three(order=None, joints=(("a", "b", None), ("b", "c", None))):
    return make_design([("c", "screwed", "PG1500"), ("b", "screwed", "PG1500"), ("a", "screwed", "PG1500")],
                       list(joints), [("g", "PG1500")], order)


def test_fixed_order_is_used_as_given():
    d = make_design([("a", "screwed", "PG1500"), ("b", "screwed", "PG1500")], [], [("g", "PG1500")], ["b", "a"])
    assert build_order(d) == ("b", "a")


def test_topological_order_follows_joints_not_declaration():
    assert build_order(_three()) == ("a", "b", "c")


def test_topological_ties_go_to_the_beam_declared_first(chain):
    assert build_order(chain) == ("a", "b", "c", "d", "e", "k")


def test_fixed_order_breaking_a_joint_is_located():
    with pytest.raises(InputError) as exc:
        build_order(_three(order=["a", "c", "b"]))
    assert [str(p) for p in exc.value.problems] == [
        "assembly_order[1]: expected 'b' before 'c' (joints[1]), found it later"]


def test_fixed_order_missing_a_beam():
    with pytest.raises(InputError, match="expected every beam exactly once, found missing c"):
        build_order(_three(order=["a", "b"]))


def test_cycle_is_an_error():
    with pytest.raises(InputError, match="without a cycle"):
        build_order(_three(joints=(("a", "b", None), ("b", "c", None), ("c", "a", None))))
