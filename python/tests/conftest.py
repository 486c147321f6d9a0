"""Shared fixtures of the sailtraj pytest suite: the paper's target orbit, made once, and a
real Dask LocalCluster of two worker processes (one per test module that asks for it)."""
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


@pytest.fixture(scope="module")
def cluster():
    from sailtraj import study as st
    c = st.embedded_cluster(2)
    yield c
    c.close()


@pytest.fixture(scope="module")
def client(cluster):
    from distributed import Client
    with Client(cluster) as c:
        yield c
