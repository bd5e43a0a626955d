"""Comparing reports number for number."""

import math

# Fields that measure the machine, not the model.
WALL_FIELDS = {"wall_time_s", "build_s", "timing", "quasi_tables_s"}

# Relative tolerance of a number against the command's. The package and the command link the
# same compiled library, so they agree to the bit in one build; the tolerance only allows for a
# package and a command built with different optimisation, and is far below any model change.
REL = 1e-9


def assert_same(a, b, path="report"):
    """Asserts that two decoded JSON reports hold the same keys and numbers (wall times aside)."""
    if isinstance(a, dict):
        assert isinstance(b, dict), f"{path}: {b!r} is not an object"
        assert set(a) == set(b), f"{path}: keys {sorted(set(a) ^ set(b))} differ"
        for k in a:
            if k not in WALL_FIELDS:
                assert_same(a[k], b[k], f"{path}.{k}")
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), f"{path}: lengths differ"
        for i, (x, y) in enumerate(zip(a, b)):
            assert_same(x, y, f"{path}[{i}]")
    elif isinstance(a, float) or isinstance(b, float):
        assert isinstance(a, (int, float)) and isinstance(b, (int, float)), path
        if math.isnan(a) or math.isnan(b):
            assert math.isnan(a) and math.isnan(b), f"{path}: {a} != {b}"
        else:
            assert math.isclose(a, b, rel_tol=REL, abs_tol=1e-12), f"{path}: {a} != {b}"
    else:
        assert a == b, f"{path}: {a!r} != {b!r}"
