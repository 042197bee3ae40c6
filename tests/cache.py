"""A private cache folder for a test package's session (`INTERACT_CACHE_DIR`, restored afterwards):
its SDF grids, convex pieces and masses are built fresh, never read from an earlier run. A
conftest imports `private_cache` to use it."""

import os

import pytest


@pytest.fixture(scope="session", autouse=True)
def private_cache(tmp_path_factory):
    old = os.environ.get("INTERACT_CACHE_DIR")
    root = tmp_path_factory.mktemp("interact_cache")
    os.environ["INTERACT_CACHE_DIR"] = str(root)
    yield root
    if old is None:
        os.environ.pop("INTERACT_CACHE_DIR", None)
    else:
        os.environ["INTERACT_CACHE_DIR"] = old
