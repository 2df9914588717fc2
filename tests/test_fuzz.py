"""The fuzzing suite, bounded for CI (issue 15, point 4): a few thousand
generated and mutated programs, data files and command lines; every outcome
is success, a located Script error or a usage error (tests/fuzzing.py says
exactly what is checked). ``tools/fuzz.py`` runs the same cases for as long
as asked."""

import pytest
from hypothesis import HealthCheck, Phase, given, settings

import fuzzing
import fuzzing_fast

SETTINGS = dict(deadline=None, database=None, derandomize=True,
                phases=[Phase.generate, Phase.shrink],
                suppress_health_check=list(HealthCheck))


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    return tmp_path_factory.mktemp("fuzz")


def holds(case, folder):
    problem = fuzzing.check(case, fuzzing.run_case(case, folder / "case"))
    assert problem is None, f"{problem}\n--- program:\n{case.program}\n--- argv: {case.argv}"


@settings(max_examples=700, **SETTINGS)
@given(case=fuzzing.structured_programs())
def test_structured_programs(case, folder):
    holds(case, folder)


@settings(max_examples=700, **SETTINGS)
@given(case=fuzzing.mutated_samples())
def test_mutated_samples(case, folder):
    holds(case, folder)


@settings(max_examples=700, **SETTINGS)
@given(case=fuzzing.mutated_data())
def test_mutated_data_files(case, folder):
    holds(case, folder)


@settings(max_examples=500, **SETTINGS)
@given(case=fuzzing.mutated_options())
def test_mutated_command_lines(case, folder):
    holds(case, folder)


@settings(max_examples=150, **SETTINGS)
@given(case=fuzzing.grammar_programs())
def test_programs_from_the_grammar(case, folder):
    holds(case, folder)


def test_the_invariant_catches_what_it_must():
    case = fuzzing.Case("x = 1;")
    assert fuzzing.check(case, (0, "", "", [])) is None
    assert fuzzing.check(case, (1, "", "p.s:1:2: error: bad\n    x\n    ^\n", [])) is None
    assert fuzzing.check(case, (2, "", "script: usage error: no\n", [])) is None
    assert fuzzing.check(case, (1, "", "p.s: error: no position\n", []))
    assert fuzzing.check(case, (1, "", "Traceback (most recent call last):\n", []))
    assert fuzzing.check(case, (1, "", "p.s:1:1: error: internal error: KeyError\n", []))
    assert fuzzing.check(case, (0, "", "x <event kid#2 t=0>\n", []))
    assert fuzzing.check(case, (0, "", "", ["overflow encountered"]))
    assert fuzzing.check(case, ("crash", "", "boom", []))
    assert fuzzing.check(case, (143, "", "", []))


def test_the_fast_engine_draws_the_same_kinds_of_case(folder):
    gen = fuzzing_fast.RandomCases(seed=3)
    outcomes = set()
    for i in range(200):
        kind = gen.kinds[i % len(gen.kinds)]
        case = gen.case(kind)
        result = fuzzing.run_case(case, folder / "fast")
        problem = fuzzing.check(case, result)
        assert problem is None, f"{problem}\n--- {kind}:\n{case.program}\n{case.argv}"
        outcomes.add(result[0])
    assert outcomes == {0, 1, 2}                 # successes, Script errors, usage errors
