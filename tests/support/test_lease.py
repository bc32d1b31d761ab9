"""Loopback ports and DDS domain ids for one test, chosen free at run time.

Two test runs on one machine (two clones, two CI jobs) must never hand the same port or DDS
domain to two tests. A lease is an flock on a file under $MPOS_TEST_LEASE_DIR (default
/tmp/mpos-test-leases), held for as long as the lease object lives; the kernel drops it when
the process ends, however it ends, so nothing is ever left to clean up. A port block is leased
only when every port in it is also free to bind now.

Ranges (tests/support/test_lease.hpp takes the same ones):
- UDP ports 30000-32699, in blocks of 16: below Linux's ephemeral range (32768+), above the ports
  Cyclone DDS uses for domains 0-89 (7400 + 250 * domain + a few).
- DDS domains 1-49 (domain 0 is the default a real deployment uses).
"""
import fcntl
import os
import random
import socket

PORT_FIRST, PORT_END, PORT_BLOCK = 30000, 32700, 16
DOMAIN_FIRST, DOMAIN_END = 1, 50


class Lease:
    """Holds one flock; `value` is the first port of the block or the domain id."""

    def __init__(self, value, fd):
        self.value = value
        self._fd = fd

    def release(self):
        if self._fd is not None:
            os.close(self._fd)
            self._fd = None


def _lease_dir():
    path = os.environ.get("MPOS_TEST_LEASE_DIR", "/tmp/mpos-test-leases")
    os.makedirs(path, mode=0o1777, exist_ok=True)
    return path


def _try_lock(name):
    fd = os.open(os.path.join(_lease_dir(), name), os.O_RDWR | os.O_CREAT, 0o666)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        return fd
    except BlockingIOError:
        os.close(fd)
        return None


def _udp_free(port):
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    try:
        s.bind(("127.0.0.1", port))
        return True
    except OSError:
        return False
    finally:
        s.close()


def lease_ports(count=PORT_BLOCK):
    """`count` (at most 16) consecutive free UDP ports on loopback, from a block of 16 that no
    other test holds; raises if there is none."""
    if not 0 < count <= PORT_BLOCK:
        raise ValueError(f"a port lease is 1 to {PORT_BLOCK} ports, not {count}")
    blocks = list(range(PORT_FIRST, PORT_END - PORT_BLOCK + 1, PORT_BLOCK))
    random.shuffle(blocks)
    for first in blocks:
        fd = _try_lock(f"ports-{first}")
        if fd is None:
            continue
        if all(_udp_free(p) for p in range(first, first + count)):
            return Lease(first, fd)
        os.close(fd)
    raise RuntimeError(f"no block of {count} free UDP ports in {PORT_FIRST}-{PORT_END - 1}")


def lease_domain():
    """A DDS domain id no other test on this machine holds; raises if all are taken."""
    ids = list(range(DOMAIN_FIRST, DOMAIN_END))
    random.shuffle(ids)
    for domain in ids:
        fd = _try_lock(f"dds-domain-{domain}")
        if fd is not None:
            return Lease(domain, fd)
    raise RuntimeError(f"every DDS domain {DOMAIN_FIRST}-{DOMAIN_END - 1} is leased")
