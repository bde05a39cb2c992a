"""Library files are checked like user files: errors name the packaged file and the entry."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest

from brakewave.errors import ScenarioError
from brakewave.io import library


@pytest.fixture
def fake_library(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Iterator[Path]:
    """A library directory of our own, in place of the packaged one."""
    (tmp_path / "cases").mkdir()
    monkeypatch.setattr(library, "_library_dir", lambda: tmp_path)
    library.vehicle_library.cache_clear()
    library.coupling_library.cache_clear()
    yield tmp_path
    library.vehicle_library.cache_clear()
    library.coupling_library.cache_clear()


def test_uncited_entry(fake_library: Path) -> None:
    (fake_library / "vehicles.toml").write_text('[v]\ndescription = "d"\nmass = "1 t"\n')
    with pytest.raises(ScenarioError) as info:
        library.load_vehicle("v")
    assert "<brakewave>/library/vehicles.toml" in str(info.value)
    assert info.value.field == "v.source"


def test_invalid_entry_names_the_packaged_file(fake_library: Path) -> None:
    (fake_library / "vehicles.toml").write_text(
        '[v]\ndescription = "d"\nsource = "s"\nmass = "-1 t"\n'
    )
    with pytest.raises(ScenarioError) as info:
        library.load_vehicle("v")
    assert str(info.value).startswith("<brakewave>/library/vehicles.toml, field 'v.mass'")
    assert "> 0 kg" in str(info.value)


def test_broken_library_toml(fake_library: Path) -> None:
    (fake_library / "couplings.toml").write_text("[c\n")
    with pytest.raises(ScenarioError, match=r"couplings\.toml: invalid TOML"):
        library.load_coupling("c")


def test_no_cases(fake_library: Path) -> None:
    assert library.list_cases() == []
