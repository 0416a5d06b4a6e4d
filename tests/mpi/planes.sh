#!/usr/bin/env bash
# Symmetry planes and periodic axes on several MPI ranks give the result of one process bit for
# bit (docs/mpi.md), as tests/mpi/ranks.sh checks without them: the final state, every
# checkpoint and snapshot dataset-identical (h5diff) on 1, 2 and 3 ranks, and a checkpoint of 3
# ranks restarted on 2 or on 1, for five scenes (tests/cli/data/mpi-*.toml): a quarter impact
# (planes x = 0 and y = 0 through the impact axis); ranks.sh's scene as a quarter (a dormant back
# plate, a retiring bumper, whose retired_bumper.h5 is byte-identical); the rigid-wall (Taylor)
# form (a rod's eighth: planes x, y and the wall z = 0, with friction); an oblique impact on a
# plate periodic in x and y; a slab periodic in x and y striking the wall z = 0 (periodic axes and
# a plane together). Bad input (particles behind a plane, outside the periodic box) exits 2.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.bash" "$@" # BIN, SRC, MPIEXEC, T, fail, Open MPI settings
mpi() { local n=$1; shift; "$MPIEXEC" -np "$n" -x OMP_NUM_THREADS=1 "$BIN/sphsolve" "$@" -q --threads 1; }
one() { "$BIN/sphsolve" "$@" -q --threads 2; }
command -v h5diff >/dev/null || fail "h5diff is missing (Debian package hdf5-tools)"
same_h5() {
  [[ -f $1 && -f $2 ]] || fail "missing $1 or $2"
  h5diff "$1" "$2" > "$T/h5diff.out" 2>&1 || { cat "$T/h5diff.out" >&2; fail "$2 differs from $1"; }
}
# The number of rows of the particle file $1.
rows() { h5dump -H -d /particles/x "$1" | awk '/DATASPACE/ {gsub(/[(),]/, " "); print $4; exit}'; }

for c in symmetry stages taylor periodic slab; do
  S=$T/$c.toml
  if [[ $c == stages ]]; then # ranks.sh's scene (dormant body, stage, pressure pair) as a quarter
    cp "$SRC/tests/cli/data/mpi-stages.toml" "$S"
    echo 'symmetry = ["x", "y"]' >> "$S" # its [run] table is the last
  else
    cp "$SRC/tests/cli/data/mpi-$c.toml" "$S"
  fi
  "$BIN/foamgen" "$S" -o "$T/$c.h5" >/dev/null 2>&1 || fail "foamgen $c"
  one "$S" "$T/$c.h5" -o "$T/${c}1" >/dev/null
  files=$(cd "$T/${c}1" && ls final.h5 checkpoint.h5 snap_*.h5)
  for n in 2 3; do
    mpi $n "$S" "$T/$c.h5" -o "$T/$c$n" > "$T/$c$n.out"
    [[ $(cd "$T/$c$n" && ls final.h5 checkpoint.h5 snap_*.h5) == "$files" ]] ||
      fail "$c: $n ranks wrote other files"
    for f in $files; do same_h5 "$T/${c}1/$f" "$T/$c$n/$f"; done
    for f in "$T/${c}1"/retired_*.h5; do
      [[ -f $f ]] || continue
      cmp -s "$f" "$T/$c$n/$(basename "$f")" || fail "$c: $n ranks: $(basename "$f") differs"
    done
    # Each rank held ghosts (the ranks really share the planes and the box's faces).
    awk '/ranks: communication/ { for (i = 1; i < NF; ++i) if ($(i + 1) == "ghosts") g = $i }
         END { exit !(g > 0) }' "$T/$c$n.out" || fail "$c: no ghosts on $n ranks"
  done
  # A checkpoint of 3 ranks halfway, restarted on 2 ranks (on one process for every other scene),
  # ends in the uninterrupted run's final state.
  steps=$(awk -F, 'END { print int($1 / 2) }' "$T/${c}1/diagnostics.csv")
  [[ $steps -ge 10 ]] || fail "$c: the reference run took fewer than 20 steps"
  mpi 3 "$S" "$T/$c.h5" -o "$T/r$c" --set run.max_steps=$steps >/dev/null
  if [[ $c == symmetry || $c == periodic || $c == stages ]]; then
    to=2
    mpi 2 "$S" -o "$T/r$c" --restart >/dev/null
  else
    to=1
    one "$S" -o "$T/r$c" --restart >/dev/null
  fi
  same_h5 "$T/${c}1/final.h5" "$T/r$c/final.h5"
  echo "$c: $(rows "$T/$c.h5") particles: identical on 1, 2, 3 ranks; checkpoint at step $steps restarted 3 -> $to"
done

# Bad input on several ranks exits 2 with the one-process message: particles on the wrong side of
# a plane (the whole plate and sphere, not the quarter), a particle outside the periodic box.
bad() { # what, expected message, sphsolve arguments...
  local what=$1 msg=$2 rc
  shift 2
  set +e
  "$MPIEXEC" -np 2 -x OMP_NUM_THREADS=1 "$BIN/sphsolve" "$@" -q --threads 1 >/dev/null 2>"$T/bad.err"
  rc=$?
  set -e
  [[ $rc -eq 2 ]] || fail "$what on 2 ranks gave exit $rc"
  grep -q "$msg" "$T/bad.err" || fail "$what: no '$msg' in: $(cat "$T/bad.err")"
}
grep -v '^symmetry' "$T/symmetry.toml" > "$T/whole.toml"
"$BIN/foamgen" "$T/whole.toml" -o "$T/whole.h5" >/dev/null 2>&1 || fail "foamgen whole"
bad "particles behind a plane" "not on the model's side of the symmetry plane" "$T/symmetry.toml" \
  "$T/whole.h5" -o "$T/bad1"
bad "a particle outside the box" "outside the periodic box" "$T/periodic.toml" "$T/periodic.h5" \
  -o "$T/bad2" --set 'run.periodic_max=["2 mm", "2.4 mm", "0 mm"]'
[[ ! -e $T/bad1/final.h5 && ! -e $T/bad2/final.h5 ]] || fail "a final state was written for bad input"
echo "mpi planes: all identical"
