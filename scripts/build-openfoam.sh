#!/usr/bin/env bash
# Builds the project's OpenFOAM code against Debian's OpenFOAM v1912 (notes/openfoam.md,
# "Building a user library" and "Critical"):
#   1. extracts third_party/openfoam_1912.200626.orig.tar.bz2 -> third_party/OpenFOAM-v1912
#   2. wmake's helper tools, lnInclude dirs of src/ and of the twoPhaseEulerFoam libraries
#   3. the project's own twoPhaseEulerFoam (v1912 source + -D__restrict__=, plus the overlay
#      openfoam/solver/twoPhaseEulerFoam/ if present) -> build/bin/twoPhaseEulerFoam
#   4. every openfoam/src/*/ (wmake libso -> build/lib) and openfoam/utilities/*/
#      (Allwmake if present, else wmake -> build/bin)
# Idempotent and non-interactive; a second run with nothing changed takes a few seconds
# (stamps and source hashes in build/stamps/, make's own dependency checks for the rest).
# Compiler output goes to build/logs/*.log; on failure the log's tail is printed.
# Prerequisite: scripts/setup-system.sh (packages + source tarball).
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# shellcheck source=openfoam-env.sh
source "$ROOT/scripts/openfoam-env.sh"

TARBALL="$ROOT/third_party/openfoam_1912.200626.orig.tar.bz2"
BUILD="$ROOT/build"
LOGS="$BUILD/logs"
STAMPS="$BUILD/stamps"
SOLVER_STOCK="$FOAM_SOLVERS/multiphase/twoPhaseEulerFoam"
# Overlay for project changes to the solver (may not exist); overridable for testing.
SOLVER_OVERLAY="${POWDERBENCH_SOLVER_OVERLAY:-$ROOT/openfoam/solver/twoPhaseEulerFoam}"
SOLVER_COPY="$BUILD/solver-src/twoPhaseEulerFoam"
mkdir -p "$LOGS" "$STAMPS" "$FOAM_USER_LIBBIN" "$FOAM_USER_APPBIN"

t_start=$(date +%s)
say() { echo "build-openfoam: $*"; }

# run LOGNAME CMD...: run CMD with output to build/logs/LOGNAME.log; on failure show the tail.
run() {
  local log="$LOGS/$1.log"; shift
  if ! "$@" >"$log" 2>&1; then
    say "FAILED: $* (log: $log)"
    tail -n 40 "$log" | sed 's/^/    /'
    exit 1
  fi
}

# Hash of all files under the given paths (ignoring generated dirs), plus this script.
tree_hash() {
  {
    for p in "$@"; do
      [ -e "$p" ] || { echo "absent $p"; continue; }
      (cd "$p" && find . -type f ! -path '*/lnInclude/*' ! -path '*/Make/linux64*' -print0 \
        | LC_ALL=C sort -z | xargs -0 -r sha256sum)
    done
    sha256sum < "${BASH_SOURCE[0]}"   # the Make/ rewriting below is part of the input
  } | sha256sum | cut -d' ' -f1
}

# ---------------------------------------------------------------------------------------
# 1. Extract the source tree (once).
if [ ! -f "$WM_PROJECT_DIR/.powderbench-extracted" ]; then
  [ -f "$TARBALL" ] || { say "missing $TARBALL: run scripts/setup-system.sh"; exit 1; }
  say "extracting $(basename "$TARBALL") -> ${WM_PROJECT_DIR#$ROOT/}"
  tmp="$ROOT/third_party/.extract.tmp"
  rm -rf "$tmp" "$WM_PROJECT_DIR"
  mkdir -p "$tmp"
  tar -xjf "$TARBALL" -C "$tmp" --strip-components=1
  mv "$tmp" "$WM_PROJECT_DIR"
  rm -f "$STAMPS"/tree-*            # everything generated in the old tree is gone
  touch "$WM_PROJECT_DIR/.powderbench-extracted"
fi

# 2a. wmake's helper tools (wmkdepend, lemon).
tools="$WM_PROJECT_DIR/platforms/tools/${WM_ARCH}${WM_COMPILER}"
if [ ! -x "$tools/wmkdepend" ] || [ ! -x "$tools/lemon" ]; then
  say "building wmake tools"
  run wmake-tools "$WM_DIR/src/Allmake"
fi

# 2b. lnInclude dirs (the tarball has none).
if [ ! -f "$STAMPS/tree-lnInclude" ] || [ ! -d "$FOAM_SRC/OpenFOAM/lnInclude" ]; then
  say "creating lnInclude dirs"
  run lnInclude-src wmakeLnIncludeAll -j "$WM_NCOMPPROCS" "$FOAM_SRC"
  for d in "$SOLVER_STOCK/twoPhaseSystem" "$SOLVER_STOCK/interfacialModels" \
           "$SOLVER_STOCK/phaseCompressibleTurbulenceModels" \
           "$FOAM_SRC/TurbulenceModels/phaseCompressible"; do
    run lnInclude-solver wmakeLnInclude -u "$d"
  done
  touch "$STAMPS/tree-lnInclude"
fi

# ---------------------------------------------------------------------------------------
# 3. The project's twoPhaseEulerFoam: copy (+ overlay), rewrite Make/, build.
# Copy files from directory $1 into $2, touching only files whose content differs (so make
# rebuilds only what changed); with $3 = prune, delete files in $2 absent from $1.
sync_tree() {
  local src=$1 dst=$2 mode=${3:-} f
  mkdir -p "$dst"
  (cd "$src" && find . -type f ! -path '*/lnInclude/*' ! -path '*/Make/linux64*') |
  while IFS= read -r f; do
    if ! cmp -s "$src/$f" "$dst/$f"; then
      mkdir -p "$dst/$(dirname "$f")"
      cp "$src/$f" "$dst/$f"
    fi
  done
  if [ "$mode" = prune ]; then
    (cd "$dst" && find . -type f ! -path '*/lnInclude/*' ! -path '*/Make/linux64*') |
    while IFS= read -r f; do
      [ -e "$src/$f" ] || rm -f "$dst/$f"
    done
  fi
}

solver_hash=$(tree_hash "$SOLVER_STOCK" "$SOLVER_OVERLAY")
if [ "$(cat "$STAMPS/solver-src.sha256" 2>/dev/null)" != "$solver_hash" ] \
   || [ ! -f "$SOLVER_COPY/Make/options" ]; then
  say "preparing solver source in ${SOLVER_COPY#$ROOT/}"
  stage="$BUILD/solver-src/.stage"
  rm -rf "$stage"
  sync_tree "$SOLVER_STOCK" "$stage"
  if [ -d "$SOLVER_OVERLAY" ]; then
    say "  applying overlay ${SOLVER_OVERLAY#$ROOT/}"
    sync_tree "$SOLVER_OVERLAY" "$stage"
  fi
  # Make/files: our executable goes to build/bin.
  sed -i -e 's|^\( *EXE *=\).*|\1 $(FOAM_USER_APPBIN)/twoPhaseEulerFoam|' "$stage/Make/files"
  # Make/options: -D__restrict__= (the fix), Debian's libraries from $(FOAM_LIBBIN).
  opts="$stage/Make/options"
  grep -q -- '-D__restrict__=' "$opts" || sed -i -e 's|^\( *EXE_INC *= *\\\)$|\1\n    -D__restrict__= \\|' "$opts"
  grep -q -- '-L$(FOAM_LIBBIN)' "$opts" || sed -i -e 's|^\( *EXE_LIBS *= *\\\)$|\1\n    -L$(FOAM_LIBBIN) \\|' "$opts"
  grep -q -- '-D__restrict__=' "$opts" && grep -q -- '-L$(FOAM_LIBBIN)' "$opts" \
    || { say "could not rewrite $opts"; cat "$opts"; exit 1; }
  sync_tree "$stage" "$SOLVER_COPY" prune
  rm -rf "$stage"
  for d in twoPhaseSystem interfacialModels phaseCompressibleTurbulenceModels; do
    run lnInclude-solver-copy wmakeLnInclude -u "$SOLVER_COPY/$d"
  done
  echo "$solver_hash" > "$STAMPS/solver-src.sha256"
fi

say "wmake twoPhaseEulerFoam -> build/bin/twoPhaseEulerFoam (about 1 min when it compiles)"
run twoPhaseEulerFoam wmake "$SOLVER_COPY"

# ---------------------------------------------------------------------------------------
# 4. Project libraries and utilities.
shopt -s nullglob
# the engine's library first: the calibration's mu(I) closure links against it
libs=("$ROOT/openfoam/src/powderbenchGranular")
for d in "$ROOT"/openfoam/src/*/; do
  [ "${d%/}" = "${libs[0]}" ] || libs+=("${d%/}")
done
for d in "${libs[@]}"; do
  [ -d "$d/Make" ] || continue
  say "wmake libso ${d#$ROOT/}"
  run "lib-$(basename "$d")" wmake libso "$d"
done
for d in "$ROOT"/openfoam/utilities/*/; do
  d=${d%/}; [ -d "$d/Make" ] || continue
  if [ -x "$d/Allwmake" ]; then
    say "Allwmake ${d#$ROOT/}"
    run "app-$(basename "$d")" "$d/Allwmake"
  else
    say "wmake ${d#$ROOT/}"
    run "app-$(basename "$d")" wmake "$d"
  fi
done

say "done in $(( $(date +%s) - t_start )) s (binaries: build/bin, libraries: build/lib;" \
    "run them after: source scripts/openfoam-run-env.sh)"
