#!/usr/bin/env bash
# Builds the calibration chute's fvOption (powderbench/calibration/openfoam/pbSlopeForce)
# into build/lib, like scripts/build-openfoam.sh builds the engine's library. Kept apart
# from it: the continuum engine's code hash covers openfoam/ and that script, and the
# chute's source term makes no engine result. Needs scripts/build-openfoam.sh first
# (the extracted v1912 tree and its lnInclude dirs). Idempotent.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# shellcheck source=openfoam-env.sh
source "$ROOT/scripts/openfoam-env.sh"
SRC="$ROOT/powderbench/calibration/openfoam/pbSlopeForce"
LOG="$ROOT/build/logs/pbSlopeForce.log"
mkdir -p "$ROOT/build/logs" "$FOAM_USER_LIBBIN"
if ! (cd "$SRC" && wmake libso) >"$LOG" 2>&1; then
  echo "build-calibration-openfoam: FAILED (log: $LOG)"
  tail -n 40 "$LOG" | sed 's/^/    /'
  exit 1
fi
rm -rf "$SRC/Make/linux64"* "$SRC/lnInclude"   # wmake's objects stay out of the package
echo "build-calibration-openfoam: $(basename "$FOAM_USER_LIBBIN")/libpbSlopeForce.so"
