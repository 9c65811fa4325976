"""Result.to_csv writes the bytes the csv module writes for the same rows (its float text is repr)."""

import csv
import io

import numpy as np
import pytest

import diagrams.results as results
from diagrams.results import Result, csv_rows

TRICKY = [np.nan, np.inf, -np.inf, -0.0, 0.0, 1e-300, 5e-324, 1e-4, np.nextafter(1e-4, 0.0), 1e16,
          np.nextafter(1e16, 0.0), 1e-5, 1.5e-5, -2.5e-7, 1e22, 3.0, 2.0**53, 123456789012345678.0, 0.1,
          1 / 3, -1.7976931348623157e308]


def reference(rows) -> bytes:
    """The csv module's text of ``rows`` (what to_csv wrote before csv_rows)."""
    f = io.StringIO(newline="")
    csv.writer(f).writerows(np.asarray(rows).tolist())
    return f.getvalue().encode()


@pytest.fixture(params=["orjson", "repr"])
def formatter(request, monkeypatch):
    """Both ways of formatting: with orjson (where installed) and with repr alone."""
    if request.param == "repr":
        monkeypatch.setattr(results, "orjson", None)
    elif results.orjson is None:
        pytest.skip("orjson is not installed")
    return request.param


def test_tricky_values_as_a_column_and_as_a_row(formatter):
    table = np.array(TRICKY)
    assert csv_rows(table.reshape(-1, 1)) == reference(table.reshape(-1, 1))
    assert csv_rows(table.reshape(1, -1)) == reference(table.reshape(1, -1))
    assert csv_rows(table.reshape(1, -1)).startswith(b"nan,inf,-inf,-0.0,0.0,1e-300,5e-324,0.0001,")


def test_random_doubles_of_every_magnitude(formatter):
    rng = np.random.default_rng(7)
    bits = rng.integers(0, 2**64, 20_000, dtype=np.uint64).view(np.float64).reshape(-1, 4)
    scaled = (rng.standard_normal(20_000) * 10.0 ** rng.integers(-8, 19, 20_000)).reshape(-1, 5)
    whole = np.arange(-6.0, 6.0).reshape(4, 3)
    for table in (bits, scaled, whole):
        assert csv_rows(table) == reference(table)


def test_no_rows_and_no_columns(formatter):
    assert csv_rows(np.zeros((0, 3))) == b""
    assert csv_rows(np.zeros((2, 0))) == reference(np.zeros((2, 0))) == b"\r\n\r\n"


def test_refuses_what_is_not_a_float_table():
    with pytest.raises(ValueError, match="csv_rows needs a 2-D float64 array, got a 1-D float64 one"):
        csv_rows(np.zeros(3))
    with pytest.raises(ValueError, match="got a 2-D int64 one"):
        csv_rows(np.zeros((2, 2), dtype=np.int64))


def test_to_csv_file_is_the_csv_modules_and_reads_back(tmp_path, formatter):
    time = np.array([0.0, 1e-5, 0.5])
    res = Result(time, {"a.y": np.array([[1.0], [np.nan], [-0.0]]), "b.q": np.array([[1e-300, 2.0], [3, 4], [1e20, -5]])})
    path = res.to_csv(tmp_path / "r.csv")
    head = io.StringIO(newline="")
    csv.writer(head).writerow(["time", "a.y", "b.q[1]", "b.q[2]"])
    table = np.column_stack([time, res["a.y"], res["b.q"]])
    assert path.read_bytes() == head.getvalue().encode() + reference(table)
    back = Result.read_csv(path)
    np.testing.assert_array_equal(back["b.q"], res["b.q"])
    np.testing.assert_array_equal(back.time, time)


def test_to_csv_of_an_empty_result_is_its_header(tmp_path):
    res = Result(np.zeros(0), {"a.y": np.zeros((0, 2))})
    assert res.to_csv(tmp_path / "e.csv").read_bytes() == b"time,a.y[1],a.y[2]\r\n"
