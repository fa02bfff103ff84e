"""A DDS domain of this test process's own, for the Python tests: the same
lock files as tests/dds/dds_test_util.hpp's TestDomain(), so no two running
tests share a domain (the lock is held until the process exits)."""
import fcntl
import os

_held = []


def test_domain():
    start = os.getpid() % 200
    for k in range(200):
        d = 1 + (start + k) % 200
        f = open(f"/tmp/tactex-test-domain-{d}.lock", "a")
        try:
            fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            f.close()
            continue
        _held.append(f)
        return d
    return 1 + start
