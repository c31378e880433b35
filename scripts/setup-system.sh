#!/usr/bin/env bash
# Installs the Debian packages powderbench needs: OpenFOAM v1912, LIGGGHTS 3.8.0 and the
# OpenFOAM source package (headers + wmake; the binary packages ship neither).
# Idempotent and non-interactive: a second run only checks what is there.
set -euo pipefail

SRC_DIR=${POWDERBENCH_THIRD_PARTY:-$(cd "$(dirname "$0")/.." && pwd)/third_party}
# g++ and make build wmake's tools, the solver and the user library: a bare Debian 12
# has neither (the packaged OpenFOAM does not pull a compiler in)
# Slurm (22.05), munge, slurmdbd and MariaDB (its job accounting, so that sacct answers):
# `--executor slurm` and its tests on a single-node Slurm (scripts/local-slurm.sh);
# chromium: the tests open the HTML reports in a real browser; git: every run records
# the commit it ran (run.json provenance); strace: the test that the input manifest holds
# every file the solvers open
packages=(openfoam libopenfoam liggghts openmpi-bin bzip2 dpkg-dev g++ make git
          slurmctld slurmd slurm-client munge slurmdbd mariadb-server chromium strace)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

sudo_cmd=""
[ "$(id -u)" = 0 ] || sudo_cmd="sudo"

if [ ${#missing[@]} -gt 0 ] || [ ! -f "$SRC_DIR"/openfoam_1912.200626.orig.tar.bz2 ]; then
  # deb-src entry: same mirror and keyring as the binary entry (notes/openfoam.md), both
  # read from the host's apt sources (scripts/apt-sources.sh), whichever format they are in
  # shellcheck source=apt-sources.sh
  . "$(dirname "${BASH_SOURCE[0]}")/apt-sources.sh"
  if [ -z "$(apt_uri bookworm deb-src)" ]; then
    entry=$(apt_src_entry bookworm main) || { echo "setup-system: the apt sources" \
      "(/etc/apt/sources.list, sources.list.d/*.list, *.sources) have no deb entry for bookworm"; exit 1; }
    printf '%s\n' "$entry" | $sudo_cmd tee /etc/apt/sources.list.d/powderbench-src.sources >/dev/null
  fi
  $sudo_cmd apt-get update -qq
fi

if [ ${#missing[@]} -gt 0 ]; then
  echo "setup-system: installing ${missing[*]}"
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

if [ ! -f "$SRC_DIR"/openfoam_1912.200626.orig.tar.bz2 ]; then
  mkdir -p "$SRC_DIR"
  (cd "$SRC_DIR" && apt-get source --download-only openfoam)
fi
echo "setup-system: OpenFOAM, LIGGGHTS, Slurm and the OpenFOAM source are in place"
