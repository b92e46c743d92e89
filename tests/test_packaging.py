"""The distribution ships every package and every data file; the README opens with its two commands."""

import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PYPROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())
SETUPTOOLS = PYPROJECT["tool"]["setuptools"]


def test_every_package_is_listed():
    on_disk = {".".join(p.parent.relative_to(ROOT).parts) for top in ("wheelbrake", "vehicle", "stability")
               for p in (ROOT / top).rglob("__init__.py")}
    data = {f"{package}.{'.'.join(d.relative_to(ROOT / folder).parts)}".rstrip(".")
            for package, folder in SETUPTOOLS["package-dir"].items()
            for d in [ROOT / folder, *(ROOT / folder).rglob("*")] if d.is_dir() and d.name != "__pycache__"}
    assert set(SETUPTOOLS["packages"]) == on_disk | data
    assert SETUPTOOLS["package-dir"] == {"wheelbrake.data.models": "models", "wheelbrake.data.scenarios": "scenarios"}


def test_every_data_file_matches_a_package_data_pattern():
    for package, folder in SETUPTOOLS["package-dir"].items():
        patterns = SETUPTOOLS["package-data"][package]
        for path in (ROOT / folder).rglob("*"):
            if path.is_file() and "__pycache__" not in path.parts and path.name != "__init__.py":
                relative = path.relative_to(ROOT / folder)
                assert any(relative.match(p) or Path("x", relative).match(p) for p in patterns), (package, relative)


def test_the_readme_opens_with_the_install_and_run_and_the_install_and_test_commands():
    commands = [line.strip() for line in (ROOT / "README.md").read_text().splitlines()[:12] if line.startswith("    ")]
    assert commands[0].startswith("python -m pip install . && wheelbrake run ")
    assert commands[1] == 'python -m pip install -e ".[test]" && python -m pytest -q'
    assert commands[1] in (ROOT / ".ci" / "run").read_text()
    assert PYPROJECT["project"]["scripts"] == {"wheelbrake": "wheelbrake.cli.main:command"}
