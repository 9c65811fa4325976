"""Session fixtures shared by every test folder: ``exported_fmus``, the FMUs exported from this project's
plants, each built once per session.

``exported_fmus``: a :class:`ExportCache`; ``exported_fmus.get({key: export options})`` returns
{key: path}, building in parallel only the FMUs not built yet in this session. Two requests with the
same content (same plant, parameters, version, interfaces, experiment, internal step) share one build:
the cache key is the FMU's content token.
"""

from __future__ import annotations

import datetime as dt
import shutil
import threading
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

from fmus.export import export_fmu, fmu_files
from tests.hostile_archives import fmu, tmp  # noqa: F401 - fixtures: a small ME FMU, a private temporary folder

_STAMP = dt.datetime(2000, 1, 1, tzinfo=dt.timezone.utc)
_OPTIONS = ("fmi_version", "interfaces", "start_time", "stop_time", "step_size", "tolerance", "internal_step")


class ExportCache:
    """Exported FMUs (with the binary) built at most once each, in ``root``."""

    def __init__(self, root: Path, workers: int = 2):
        self.root, self.workers = root, workers
        self._built: dict[str, Path] = {}  # content token -> the first path built
        self._lock = threading.Lock()

    @staticmethod
    def _token(job: dict) -> str:
        options = {k: v for k, v in job.items() if k in _OPTIONS}
        md = fmu_files(job["plant"], timestamp=_STAMP, **options)["modelDescription.xml"].decode()
        attribute = 'guid="' if 'guid="' in md else 'instantiationToken="'
        return md.split(attribute, 1)[1].split('"', 1)[0]

    def get(self, jobs: dict) -> dict:
        """{key: path of the FMU} for ``jobs`` = {key: dict(plant=..., name=..., **export_fmu options)}."""
        tokens = {key: self._token(job) for key, job in jobs.items()}
        todo = {}
        for key, token in tokens.items():
            if token not in self._built and token not in todo:
                todo[token] = jobs[key]

        def build(token, job):
            folder = self.root / token.strip("{}")
            folder.mkdir(parents=True, exist_ok=True)
            options = {k: v for k, v in job.items() if k not in ("name", "plant")}
            return token, export_fmu(job["plant"], folder / f"{job['name']}.fmu", work_dir=folder, **options)

        with ThreadPoolExecutor(max_workers=self.workers) as pool:
            for token, path in pool.map(lambda item: build(*item), todo.items()):
                self._built[token] = path
        out = {}
        for key, token in tokens.items():
            built = self._built[token]
            wanted = built.with_name(f"{jobs[key]['name']}.fmu")
            with self._lock:
                if not wanted.exists():
                    shutil.copyfile(built, wanted)
            out[key] = wanted
        return out


@pytest.fixture(scope="session")
def exported_fmus(tmp_path_factory):
    """The session's :class:`ExportCache` of exported FMUs."""
    return ExportCache(tmp_path_factory.mktemp("exported"))
