"""Export targets come from the tables applications register (entry-point group fmus.exportables)."""

from importlib.metadata import EntryPoint

import pytest

from fmus.export import registry

TABLE = {"mine.plant": ("blocks.robots.models:unicycle", "a plant of my own")}


@pytest.fixture
def points(monkeypatch):
    def install(*values):
        found = [EntryPoint(f"p{i}", value, registry.GROUP) for i, value in enumerate(values)]
        monkeypatch.setattr(registry, "entry_points", lambda group: found if group == registry.GROUP else [])
        registry.exportables.cache_clear()
    yield install
    registry.exportables.cache_clear()


def test_the_names_are_those_the_registered_tables_give(points):
    points("tests.fmus.export.test_export_registry:TABLE")
    assert registry.exportables() == TABLE
    assert registry.load("mine.plant").name == "unicycle"


def test_a_table_that_cannot_be_loaded_is_left_out_with_one_warning(points):
    points("no.such.module:TABLE", "tests.fmus.export.test_export_registry:TABLE")
    with pytest.warns(UserWarning, match=r"export targets 'no.such.module:TABLE' \(fmus.exportables\): "
                                         r"ModuleNotFoundError"):
        assert list(registry.exportables()) == ["mine.plant"]


def test_this_projects_application_registers_the_thesis_targets():
    assert {"unicycle", "thesis.ch2.closed_loop", "thesis.ch4.closed_loop"} <= set(registry.exportables())
