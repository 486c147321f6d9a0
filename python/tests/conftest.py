"""Shared fixtures of the sailtraj pytest suite: the paper's target orbit, made once."""
import os
import pathlib

import pytest

import sailtraj


@pytest.fixture(scope="session")
def sso():
    return sailtraj.sso()


@pytest.fixture(scope="session")
def source_dir():
    return pathlib.Path(os.environ.get("SAILTRAJ_SOURCE_DIR",
                                       pathlib.Path(__file__).resolve().parents[2]))
