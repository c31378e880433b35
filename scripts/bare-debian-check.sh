#!/usr/bin/env bash
# Proves that `make setup` and `make test` work on a bare Debian 12: builds a minimal
# bookworm root with debootstrap (variant minbase), clones the checkout in (tracked files
# only, as a fresh clone has them), installs only `make` there, then runs `make setup`
# and `make test` inside it and prints the time of each and the suite's pass line.
#
# Needs: root, debootstrap, network to the host's Debian mirrors (the root's apt sources
# are the host's, scripts/apt-sources.sh) and PyPI (the host's extra CA certificates and
# /etc/pip.conf are copied in, for registries behind a proxy), about 6 GB of disk and, on
# 2 cores, about 10 min for the set-up and 15 min for the suite.
#   scripts/bare-debian-check.sh [ROOT_DIR]      (default: a fresh folder below /tmp)
set -euo pipefail
REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
ROOT=${1:-$(mktemp -d /tmp/bare-debian.XXXXXX)}
SUITE=bookworm
# the host's mirrors, from its apt configuration (scripts/apt-sources.sh): the root reaches
# Debian the way this machine does (a local mirror, a proxy); DEBIAN_MIRROR overrides
# the main archive's
# shellcheck source=apt-sources.sh
. "$REPO/scripts/apt-sources.sh"
MIRROR=${DEBIAN_MIRROR:-$(apt_uri "$SUITE")}

[ "$(id -u)" = 0 ] || { echo "bare-debian-check: needs root (debootstrap, chroot)"; exit 2; }
[ -n "$MIRROR" ] || { echo "bare-debian-check: the host's apt sources (/etc/apt/sources.list," \
  "sources.list.d/*.list, *.sources) have no deb entry for $SUITE; set DEBIAN_MIRROR"; exit 2; }
command -v debootstrap >/dev/null || { echo "bare-debian-check: apt-get install debootstrap"; exit 2; }

t0=$(date +%s)
if [ ! -x "$ROOT/bin/bash" ]; then
  echo "bare-debian-check: debootstrap bookworm (minbase) into $ROOT"
  debootstrap --variant=minbase "$SUITE" "$ROOT" "$MIRROR" >"$ROOT.debootstrap.log" 2>&1 \
    || { tail -20 "$ROOT.debootstrap.log"; exit 1; }
fi
apt_root_sources "$SUITE" "${DEBIAN_MIRROR:-}" >"$ROOT/etc/apt/sources.list"
# the keyrings those entries name, where the root lacks them (a mirror with its own key)
for key in $(apt_entries | awk -F '\t' '$4 != "-" { print $4 }' | sort -u); do
  if [ -f "$key" ] && [ ! -e "$ROOT$key" ]; then
    mkdir -p "$ROOT$(dirname "$key")" && cp "$key" "$ROOT$key"
  fi
done
echo "bare-debian-check: the root's apt sources, from the host's:"
sed 's/^/  /' "$ROOT/etc/apt/sources.list"
cp /etc/resolv.conf "$ROOT/etc/resolv.conf"
# this machine's network trust: where the registries are reached through a proxy with its
# own certificate authority, the root needs it too (ca-certificates, installed by
# `make setup`, adds it to the root's bundle); pip's site configuration likewise
if compgen -G "/usr/local/share/ca-certificates/*.crt" >/dev/null; then
  mkdir -p "$ROOT/usr/local/share/ca-certificates"
  cp /usr/local/share/ca-certificates/*.crt "$ROOT/usr/local/share/ca-certificates/"
fi
[ -f /etc/pip.conf ] && cp /etc/pip.conf "$ROOT/etc/pip.conf"

# the checkout as a fresh clone has it (the runs' provenance reads its commit): tracked
# files only, no build, no venv, no results
rm -rf "$ROOT/pb"
git clone -q "$REPO" "$ROOT/pb"

# /sys and /dev with what is mounted below them (slurmd needs /sys/fs/cgroup, MPI /dev/shm)
mountpoint -q "$ROOT/proc" || mount --bind /proc "$ROOT/proc"
for fs in sys dev; do
  mountpoint -q "$ROOT/$fs" || { mount --rbind "/$fs" "$ROOT/$fs" && mount --make-rslave "$ROOT/$fs"; }
done
cleanup() { for fs in dev sys proc; do umount -R -l "$ROOT/$fs" 2>/dev/null || true; done; }
trap cleanup EXIT

inside() { chroot "$ROOT" /usr/bin/env -i HOME=/root PATH=/usr/sbin:/usr/bin:/sbin:/bin LANG=C.UTF-8 bash -c "$1"; }
inside "apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq make >/dev/null"
# a root reused from an earlier check already has ca-certificates: refresh its bundle
inside "command -v update-ca-certificates >/dev/null && update-ca-certificates >/dev/null || true"
t1=$(date +%s)
echo "bare-debian-check: root ready with make only in $((t1 - t0)) s"

inside "cd /pb && make setup" >"$ROOT.setup.log" 2>&1 || { tail -30 "$ROOT.setup.log"; exit 1; }
t2=$(date +%s)
echo "bare-debian-check: make setup passed in $((t2 - t1)) s"

set +e
inside "cd /pb && make test" >"$ROOT.test.log" 2>&1
rc=$?
set -e
t3=$(date +%s)
echo "bare-debian-check: make test ended with exit code $rc in $((t3 - t2)) s: $(grep -E '[0-9]+ (passed|failed)' "$ROOT.test.log" | tail -1)"
echo "bare-debian-check: logs $ROOT.setup.log, $ROOT.test.log"
exit $rc
