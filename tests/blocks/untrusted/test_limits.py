"""blocks.untrusted.limits: the defaults, changed for the process by environment variables and for one call
by a dict; what is not a limit is refused naming it."""

import pytest

from blocks.untrusted.limits import DEFAULTS, ENVIRONMENT, Budget, LimitError, Limits, limits


def test_the_defaults_and_their_documented_values():
    assert DEFAULTS == Limits(unpacked=1 << 30, entries=10_000, ratio=200.0, xml=64 << 20, variables=100_000)
    import blocks.untrusted.limits as module

    for name, variable in ENVIRONMENT.items():
        assert f"``{name}``" in module.__doc__ and variable in module.__doc__


def test_environment_then_call_override(monkeypatch):
    monkeypatch.setenv("DIAGRAMS_MAX_UNPACKED", "4096")
    monkeypatch.setenv("DIAGRAMS_MAX_RATIO", "50.5")
    got = limits({"entries": 7})
    assert (got.unpacked, got.ratio, got.entries, got.xml) == (4096, 50.5, 7, DEFAULTS.xml)
    assert limits({"unpacked": 10}).unpacked == 10
    assert limits(Limits(xml=5)) == Limits(xml=5)
    budget = Budget({"entries": 3})
    assert Budget.of(budget) is budget and limits(budget).entries == 3


@pytest.mark.parametrize("given, why", [({"unpacked": -1}, r"limits\['unpacked'\] = -1 is not a limit"),
                                        ({"ratio": float("nan")}, "is not a limit"), ({"bytes": 1}, "has no 'bytes'"),
                                        ("1 GiB", "must be a dict")])
def test_what_is_not_a_limit_is_refused(given, why):
    with pytest.raises(LimitError, match=why):
        limits(given)


def test_a_bad_environment_variable_is_named(monkeypatch):
    monkeypatch.setenv("DIAGRAMS_MAX_XML", "lots")
    with pytest.raises(LimitError, match="DIAGRAMS_MAX_XML = 'lots' is not a limit"):
        limits()
