"""An FMU that says two things is refused naming both (#27): an entry twice (the last one won, silently),
and variables on one value reference where the FMI standard does not allow it (an output then read the
input although the FMU said it did not depend on it); the aliases the standard allows still load.

FMI 2.0 (2.2.7): value references are unique per base type but for aliases; two variables that can both be
set cannot be aliases, and aliases must behave as if they were not. FMI 3.0: value references are unique
(an alias is an <Alias> element). Reproduced first: every FMU below loaded.
"""


import pytest

from fmus import FmuBlock, FmuError
from tests.hostile_archives import entries_of, integrator_fmu, model_description, rewritten, stored, tree


@pytest.fixture
def fmu3(tmp_path_factory):
    return integrator_fmu(tmp_path_factory, "3.0")


def test_a_second_model_description_is_refused_naming_it(fmu, tmp_path, tmp):
    other = model_description(fmu).replace('modelName="Integrator"', 'modelName="Impostor"')
    path = rewritten(fmu, tmp_path / "two.fmu", extra=[stored("modelDescription.xml", other.encode())])
    with pytest.raises(FmuError, match=r"'two.fmu': entry 'modelDescription.xml' appears again, holding other bytes: "
                                       r"an archive that says two things"):
        FmuBlock(path)
    assert tree(tmp) == set()


def test_a_second_library_and_names_equal_but_for_case_are_refused(fmu, tmp_path, tmp):
    library = next(e for e in entries_of(fmu) if e.name.endswith(".so"))
    path = rewritten(fmu, tmp_path / "libs.fmu", extra=[stored(library.name, b"\x7fELF another")])
    with pytest.raises(FmuError, match=rf"entry {library.name!r} appears again"):
        FmuBlock(path)
    other = model_description(fmu).replace('modelName="Integrator"', 'modelName="Impostor"')
    case = rewritten(fmu, tmp_path / "case.fmu", extra=[stored("ModelDescription.xml", other.encode())])
    with pytest.raises(FmuError, match=r"entry 'ModelDescription.xml' appears as 'modelDescription.xml' too, "
                                       r"holding other bytes"):
        FmuBlock(case)
    same = rewritten(fmu, tmp_path / "same.fmu", extra=[stored(library.name, library.payload)])
    FmuBlock(same).close()  # the same library twice says one thing (the Reference FMUs' extra/ is there twice)
    assert tree(tmp) == set()


Y = ('<ScalarVariable name="y" valueReference="{vr}" causality="output" variability="continuous" '
     'initial="calculated"><Real/></ScalarVariable>\n')


def _with_y(fmu, vr: int, deps: str | None):
    md = model_description(fmu).replace("  </ModelVariables>", "    " + Y.format(vr=vr) + "  </ModelVariables>")
    unknown = '<Unknown index="5"/>' if deps is None else f'<Unknown index="5" dependencies="{deps}"/>'
    old = '<Unknown index="3" dependencies="3"/>'
    return md.replace(old, f"{old}\n      {unknown}")


def test_an_output_on_the_inputs_reference_that_says_it_does_not_depend_on_it_is_refused(fmu, tmp_path, tmp):
    path = rewritten(fmu, tmp_path / "alias.fmu", _with_y(fmu, vr=1, deps=""))
    with pytest.raises(FmuError, match=r"'alias.fmu': variables 'y' \(output\) and 'u' \(input\) share the Real value "
                                       r"reference 1: the output is the input, but its ModelStructure dependencies do "
                                       r"not list it") as err:
        FmuBlock(path, validate=False)
    assert "\n" not in str(err.value)
    ok = FmuBlock(rewritten(fmu, tmp_path / "ok.fmu", _with_y(fmu, vr=1, deps="2")), validate=False)
    assert ok.output_port("y").depends_on == ("u",)  # an alias the standard allows: y is u, and says so
    default = FmuBlock(rewritten(fmu, tmp_path / "all.fmu", _with_y(fmu, vr=1, deps=None)), validate=False)
    assert default.output_port("y").depends_on is None  # no list: it depends on every input
    ok.close()
    default.close()
    assert tree(tmp) == set()


def test_two_variables_that_can_both_be_set_cannot_be_aliases(fmu, tmp_path, tmp):
    two_inputs = model_description(fmu).replace(
        "  </ModelVariables>", '    <ScalarVariable name="v" valueReference="1" causality="input" '
        'variability="continuous"><Real start="0"/></ScalarVariable>\n  </ModelVariables>')
    with pytest.raises(FmuError, match=r"variables 'u' \(input\) and 'v' \(input\) share the Real value reference 1 "
                                       r"and can both be set with fmi2SetReal"):
        FmuBlock(rewritten(fmu, tmp_path / "inputs.fmu", two_inputs), validate=False)
    x_on_u = model_description(fmu).replace('name="x" valueReference="2"', 'name="x" valueReference="1"')  # x has a start value
    with pytest.raises(FmuError, match=r"variables 'u' \(input\) and 'x' \(output\) share the Real value reference 1 "
                                       r"and can both be set"):
        FmuBlock(rewritten(fmu, tmp_path / "x.fmu", x_on_u), validate=False)
    time_on_u = model_description(fmu).replace('name="time" valueReference="0"', 'name="time" valueReference="1"')
    with pytest.raises(FmuError, match=r"the independent variable cannot be an alias of a variable that can be set"):
        FmuBlock(rewritten(fmu, tmp_path / "t.fmu", time_on_u), validate=False)
    assert tree(tmp) == set()


def test_the_aliases_tools_write_still_load(fmu, tmp_path, tmp):
    """OpenModelica's: a parameter and locals on one reference, an output and a local on one."""
    md = model_description(fmu).replace("  </ModelVariables>", (
        '    <ScalarVariable name="k" valueReference="7" causality="parameter" variability="fixed"><Real start="2"/>'
        '</ScalarVariable>\n'
        '    <ScalarVariable name="k_alias" valueReference="7" variability="fixed" initial="calculated"><Real/>'
        '</ScalarVariable>\n'
        '    <ScalarVariable name="x_alias" valueReference="2" variability="continuous" initial="calculated"><Real/>'
        '</ScalarVariable>\n'
        '    <ScalarVariable name="flag" valueReference="1" causality="local" variability="discrete" '
        'initial="calculated"><Boolean/></ScalarVariable>\n  </ModelVariables>'))  # Boolean 1 is not Real 1
    blk = FmuBlock(rewritten(fmu, tmp_path / "om.fmu", md), validate=False, observe=["x_alias"])
    blk.start(0.0)
    blk.do_step(0.0, 0.5, ([2.0],))
    assert blk.compute_outputs(0.5, None, None) == ([pytest.approx(1.0)], [pytest.approx(1.0)])
    blk.close()


def test_constants_in_an_alias_set_follow_the_standard_with_validate(fmu, tmp_path, tmp):
    md = model_description(fmu).replace("  </ModelVariables>", (
        '    <ScalarVariable name="c" valueReference="2" causality="local" variability="constant"><Real start="1"/>'
        '</ScalarVariable>\n  </ModelVariables>'))
    path = rewritten(fmu, tmp_path / "const.fmu", md)
    with pytest.raises(FmuError, match=r"breaks a rule of the FMI standard: .*a constant can only be an alias of "
                                       r"constants"):
        FmuBlock(path)


def test_fmi3_value_references_are_unique(fmu3, tmp_path, tmp):
    md = model_description(fmu3)
    x = '<Float64 name="x" valueReference="2" causality="output" variability="continuous" initial="exact" start="0"/>'
    assert x in md
    shared = md.replace(x, x + '\n    <Float64 name="w" valueReference="1" causality="local" variability="continuous" '
                                'initial="calculated"/>')
    with pytest.raises(FmuError, match=r"variables 'u' \(input\) and 'w' \(local\) share value reference 1; FMI 3.0 "
                                       r"value references are unique \(an alias is an <Alias> element"):
        FmuBlock(rewritten(fmu3, tmp_path / "shared3.fmu", shared), validate=False)
    alias = md.replace(x, x[:-2] + '><Alias name="x_too"/></Float64>')
    blk = FmuBlock(rewritten(fmu3, tmp_path / "alias3.fmu", alias))  # valid, and allowed: the alias is an output too
    assert [p.name for p in blk.outputs] == ["x", "x_too"]
    blk.close()
    assert tree(tmp) == set()


def test_a_name_given_to_two_variables_is_refused(fmu, tmp_path, tmp):
    twice = model_description(fmu).replace('name="x" valueReference="2"', 'name="u" valueReference="2"')
    with pytest.raises(FmuError, match=r"two variables are named 'u' \(value references 1 and 2\)"):
        FmuBlock(rewritten(fmu, tmp_path / "twice.fmu", twice), validate=False)
    assert tree(tmp) == set()
