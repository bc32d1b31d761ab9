# Loopback ports and DDS domain ids for one shell test, chosen free at run time: the same leases,
# lock files and ranges as tests/support/test_lease.py (read its header). Source this file, then
#   lease_ports N    sets LEASED_PORT, the first of N (at most 16) free UDP ports on 127.0.0.1
#   lease_domain     sets LEASED_DOMAIN, a DDS domain id no other test holds
# Each lease is an flock on an open descriptor of this shell, dropped when the shell exits.

lease_dir=${MPOS_TEST_LEASE_DIR:-/tmp/mpos-test-leases}

_lease_lock() {  # _lease_lock NAME: 0 with the lock held on a new descriptor, 1 if taken
  local fd
  mkdir -p "$lease_dir" && chmod 1777 "$lease_dir" 2>/dev/null
  exec {fd}>>"$lease_dir/$1"
  if flock -n "$fd"; then
    return 0
  fi
  exec {fd}>&-
  return 1
}

_udp_free() {  # _udp_free FIRST COUNT: 0 when every port can be bound on loopback now
  python3 - "$1" "$2" <<'PY'
import socket, sys
first, count = int(sys.argv[1]), int(sys.argv[2])
for port in range(first, first + count):
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    try:
        s.bind(("127.0.0.1", port))
    except OSError:
        sys.exit(1)
    finally:
        s.close()
PY
}

lease_ports() {
  local count=$1 first
  for first in $(seq 30000 16 32672 | shuf); do
    if _lease_lock "ports-$first"; then
      if _udp_free "$first" "$count"; then
        LEASED_PORT=$first
        return 0
      fi
    fi
  done
  echo "lease_ports: no block of $count free UDP ports in 30000-32699" >&2
  return 1
}

lease_domain() {
  local domain
  for domain in $(seq 1 49 | shuf); do
    if _lease_lock "dds-domain-$domain"; then
      LEASED_DOMAIN=$domain
      return 0
    fi
  done
  echo "lease_domain: every DDS domain 1-49 is leased" >&2
  return 1
}
