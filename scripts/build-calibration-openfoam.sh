#!/usr/bin/env bash
# Builds the calibration chute's fvOption and closure (powderbench/calibration/openfoam/)
# into build/lib, like scripts/build-openfoam.sh builds the engine's library. Kept apart
# from it: the continuum engine's code hash covers openfoam/ and that script, and the
# chute's source term makes no engine result. Needs scripts/build-openfoam.sh first
# (the extracted v1912 tree and its lnInclude dirs). Idempotent.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# shellcheck source=openfoam-env.sh
source "$ROOT/scripts/openfoam-env.sh"
mkdir -p "$ROOT/build/logs" "$FOAM_USER_LIBBIN"
# the chute's slope force, the mu(I) closure on the whole particle pressure (it links
# against the engine's library, so scripts/build-openfoam.sh must have run) and the
# Sinclair-Jackson radial model with a consistent g0prime
for name in pbSlopeForce pbMuITotalPressure pbCappedRadial; do
  SRC="$ROOT/powderbench/calibration/openfoam/$name"
  LOG="$ROOT/build/logs/$name.log"
  if ! (cd "$SRC" && wmake libso) >"$LOG" 2>&1; then
    echo "build-calibration-openfoam: $name FAILED (log: $LOG)"
    tail -n 40 "$LOG" | sed 's/^/    /'
    exit 1
  fi
  rm -rf "$SRC/Make/linux64"* "$SRC/lnInclude"   # wmake's objects stay out of the package
  echo "build-calibration-openfoam: $(basename "$FOAM_USER_LIBBIN")/lib$name.so"
done
