"""The commands' tests share the physics tests' body model and private cache."""

from tests.cache import private_cache  # noqa: F401  (a fresh cache folder for these tests)
from tests.physics.conftest import body  # noqa: F401
