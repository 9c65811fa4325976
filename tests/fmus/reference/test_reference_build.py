"""The Reference FMU builder's cache (diagrams.bench.reference_build), on a fake source tree with the CMake
build replaced by a stand-in that writes small files: what is taken from the cache, what is built again,
what is refused. The real build is the ``reference_fmus`` fixture's."""

import json
import os
import stat

import pytest

from diagrams.bench import reference_build as rb


@pytest.fixture()
def fake(tmp_path, monkeypatch):
    """A source tree of two models, a cache folder, and a stand-in for CMake that counts its builds."""
    src = tmp_path / "src"
    for model, versions in (("Dahlquist", "23"), ("Clocks", "3")):
        (src / model).mkdir(parents=True)
        (src / model / "model.c").write_text(f"/* {model} */\n")
        for v in versions:
            (src / model / f"FMI{v}.xml").write_text("<fmiModelDescription/>\n")
    (src / "CMakeLists.txt").write_text("project (Reference-FMUs)\n")
    calls = []

    def stand_in(cmake, sources, work, out, version):
        calls.append(version)
        (out / version).mkdir(parents=True)
        names = rb.models(sources, version)
        for name in names:
            (out / version / f"{name}.fmu").write_bytes(f"{name} {version}".encode())
        return names

    monkeypatch.setattr(rb, "_build_version", stand_in)
    monkeypatch.setattr(rb, "find_cmake", lambda: ("cmake", "cmake version 0.0"))
    cache = tmp_path / "cache"
    cache.mkdir()
    return src, cache, calls


def test_a_build_is_kept_and_taken_from_the_cache_the_next_time(fake):
    src, cache, calls = fake
    first = rb.build(src, cache)
    assert first.fresh and sorted(calls) == ["2.0", "3.0"]
    assert sorted(first.fmus) == [("Clocks", "3.0"), ("Dahlquist", "2.0"), ("Dahlquist", "3.0")]
    again = rb.build(src, cache)
    assert not again.fresh and len(calls) == 2 and again.fmus == first.fmus
    assert [p.name for p in cache.iterdir()] == [first.folder.name]  # no temporary folder left behind


def test_a_changed_source_is_a_new_build(fake):
    src, cache, calls = fake
    a = rb.build(src, cache)
    (src / "Dahlquist" / "model.c").write_text("/* changed */\n")
    b = rb.build(src, cache)
    assert b.fresh and b.folder != a.folder and len(calls) == 4


def test_a_half_finished_build_is_not_taken_as_done(fake):
    """A build interrupted before its rename leaves only a ``.partial-`` folder: the next run builds."""
    src, cache, calls = fake
    key = rb._digest(src, "cmake version 0.0")
    partial = cache / f"{key}.partial-123" / "fmus" / "2.0"
    partial.mkdir(parents=True)
    (partial / "Dahlquist.fmu").write_bytes(b"half")
    built = rb.build(src, cache)
    assert built.fresh and built.folder == cache / key and len(calls) == 2


@pytest.mark.parametrize("damage", ["bytes", "manifest", "missing"])
def test_a_damaged_build_is_built_again(fake, damage):
    src, cache, calls = fake
    first = rb.build(src, cache)
    fmu = first.path("Dahlquist", "2.0")
    if damage == "bytes":
        fmu.write_bytes(b"tampered")
    elif damage == "manifest":
        (first.folder / "manifest.json").write_text("{not json")
    else:
        fmu.unlink()
    again = rb.build(src, cache)
    assert again.fresh and len(calls) == 4
    assert again.path("Dahlquist", "2.0").read_bytes() == b"Dahlquist 2.0"


def test_a_manifest_naming_a_file_outside_its_folder_is_not_trusted(fake):
    src, cache, calls = fake
    first = rb.build(src, cache)
    manifest = json.loads((first.folder / "manifest.json").read_text())
    manifest["fmus"]["2.0/../../evil.fmu"] = "0" * 64
    (first.folder / "manifest.json").write_text(json.dumps(manifest))
    assert rb._read(first.folder, src, "cmake version 0.0") is None


def test_a_build_another_process_finished_first_is_taken(fake, monkeypatch):
    """Two builds at once: the rename of the second fails on the first's folder, which it then uses."""
    src, cache, calls = fake
    real_rename = os.rename

    def race(a, b):
        if str(a).endswith("fmus"):  # the other process puts the same build in place just before us
            real_rename(a, b)
            raise OSError(39, "Directory not empty")
        return real_rename(a, b)

    monkeypatch.setattr(rb.os, "rename", race)
    built = rb.build(src, cache)
    assert not built.fresh and built.path("Dahlquist", "3.0").read_bytes() == b"Dahlquist 3.0"
    assert [p.name for p in cache.iterdir()] == [built.folder.name]


def test_a_cache_others_may_write_to_is_refused(tmp_path, monkeypatch):
    shared = tmp_path / "open"
    shared.mkdir()
    shared.chmod(0o777)
    monkeypatch.setenv(rb.CACHE_ENV, str(shared))
    with pytest.raises(rb.BuildError, match=r"may be written by others \(mode drwxrwxrwx\)"):
        rb.cache_root()
    shared.chmod(0o755)
    assert rb.cache_root() == shared and not stat.S_IMODE(shared.stat().st_mode) & 0o022


def test_sources_are_found_from_the_environment_or_beside_an_ancestor(tmp_path, monkeypatch):
    monkeypatch.setenv(rb.SOURCES_ENV, str(tmp_path / "nowhere"))
    with pytest.raises(rb.Unavailable, match=r"\$REFERENCE_FMUS = .*nowhere' has no CMakeLists.txt"):
        rb.find_sources()
    monkeypatch.delenv(rb.SOURCES_ENV)
    deep = tmp_path / "a" / "b" / "clone"
    deep.mkdir(parents=True)
    data = tmp_path / "a" / "shared" / "external-fmus"
    data.mkdir(parents=True)
    (data / "README.md").write_text("x")
    monkeypatch.setattr(rb, "_REPO", deep)
    monkeypatch.chdir(deep)
    assert rb.find_shared("external-fmus", "NO_SUCH_VARIABLE", "README.md") == data.resolve()
    with pytest.raises(rb.Unavailable, match=r"no nothing-here: set \$NO_SUCH_VARIABLE"):
        rb.find_shared("nothing-here", "NO_SUCH_VARIABLE", "README.md")


def test_a_clone_elsewhere_finds_the_data_beside_the_repository_it_was_cloned_from(tmp_path, monkeypatch):
    origin = tmp_path / "work" / "main"  # CI clones the checkout into a folder of its own
    origin.mkdir(parents=True)
    data = tmp_path / "work" / "shared" / "external-fmus"
    data.mkdir(parents=True)
    (data / "README.md").write_text("x")
    clone = tmp_path / "ci" / "main"
    (clone / ".git").mkdir(parents=True)
    (clone / ".git" / "config").write_text(f'[remote "origin"]\n\turl = {origin}\n\tfetch = +refs/heads/*\n')
    monkeypatch.setattr(rb, "_REPO", clone)
    monkeypatch.chdir(clone)
    assert rb.find_shared("external-fmus", "NO_SUCH_VARIABLE", "README.md") == data.resolve()
    (clone / ".git" / "config").write_text('[remote "origin"]\n\turl = https://example.org/x.git\n')
    with pytest.raises(rb.Unavailable):
        rb.find_shared("external-fmus", "NO_SUCH_VARIABLE", "README.md")


def test_models_are_the_folders_with_the_versions_model_description(fake):
    src, _, _ = fake
    assert rb.models(src, "2.0") == ["Dahlquist"]
    assert rb.models(src, "3.0") == ["Clocks", "Dahlquist"]


def test_without_cmake_the_reason_is_given(monkeypatch):
    import builtins

    real_import = builtins.__import__

    def no_cmake(name, *args, **kw):
        if name == "cmake":
            raise ImportError("no cmake package")
        return real_import(name, *args, **kw)

    monkeypatch.setattr(builtins, "__import__", no_cmake)
    monkeypatch.setattr(rb.shutil, "which", lambda name: None)
    with pytest.raises(rb.Unavailable, match=r"^no CMake to build the Reference FMUs: pip install cmake"):
        rb.find_cmake()
