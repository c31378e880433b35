"""What validation says of scene data: the problems a SceneError carries, or the one."""
import pytest

from powderbench.scenes import SceneError, parse_scene


def problems_of(data):
    with pytest.raises(SceneError) as info:
        parse_scene(data)
    return info.value.problems


def only_problem(data):
    problems = problems_of(data)
    assert len(problems) == 1, [str(p) for p in problems]
    return problems[0]
