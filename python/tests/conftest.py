"""Shared fixtures: the CLI binary the tests compare against, and a helper to run it."""

from __future__ import annotations

import os
import pathlib
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def cli():
    """The `linesample` CLI: $LINESAMPLE_CLI, else target/release/linesample, built with
    cargo if missing."""
    path = os.environ.get("LINESAMPLE_CLI")
    if path:
        p = pathlib.Path(path)
    else:
        p = REPO / "target" / "release" / "linesample"
        if not p.is_file():
            subprocess.run(
                ["cargo", "build", "--release", "--locked", "-p", "linesample-cli"],
                cwd=REPO,
                check=True,
            )
    assert p.is_file(), f"the CLI {p} is missing"
    return p


@pytest.fixture
def run_cli(cli):
    """Runs the CLI with arguments; returns the CompletedProcess (text)."""

    def run(*args, check=True):
        r = subprocess.run([str(cli), *map(str, args)], capture_output=True, text=True)
        if check and r.returncode != 0:
            raise AssertionError(f"linesample {' '.join(map(str, args))} failed:\n{r.stderr}")
        return r

    return run


def cli_error(run_cli, *args):
    """The CLI's error message for a refused command (stderr's `error: ` line)."""
    r = run_cli(*args, check=False)
    assert r.returncode != 0, f"the CLI accepted {args}"
    lines = [l for l in r.stderr.splitlines() if l.startswith("error: ")]
    assert lines, r.stderr
    return lines[-1][len("error: "):]
