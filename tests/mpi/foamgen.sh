#!/usr/bin/env bash
# foamgen --stream on several MPI ranks (docs/mpi.md, "foamgen at scale"): each rank makes a
# range of the slabs, the alpha solve and the counts are collective, the ranks write their rows
# in turn. The file is the one-process in-memory foamgen's (h5diff: no difference) on 2 and 3
# ranks, for a quarter model with a solved alpha and an hcp scene of bodies cutting each other,
# with slabs small enough that every rank gets several, cutting through pores; the report is the
# one-process streamed one. Bad input exits 2 on every rank with nothing written, and foamgen
# without --stream refuses several ranks. Args: $1 = bin dir, $2 = source dir, $3 = mpiexec.
set -u
source "$(dirname "${BASH_SOURCE[0]}")/lib.bash" "$@" # BIN, SRC, MPIEXEC, T, fail, Open MPI settings
D=$SRC/tests/cli/data
mpi() { local n=$1; shift; "$MPIEXEC" -np "$n" -x OMP_NUM_THREADS=1 "$BIN/foamgen" "$@" -q --threads 1; }
for s in stream-quarter stream-cuts; do
  "$BIN/foamgen" "$D/$s.toml" -q -o "$T/$s/mem.h5" 2>/dev/null || fail "$s in memory"
  "$BIN/foamgen" "$D/$s.toml" -q -o "$T/$s/one.h5" --stream 2>/dev/null || fail "$s streamed"
  for n in 2 3; do
    mpi $n "$D/$s.toml" -o "$T/$s/r$n.h5" --stream --slab-sites 3000 2>/dev/null ||
      fail "$s on $n ranks"
    h5diff "$T/$s/mem.h5" "$T/$s/r$n.h5" > "$T/diff" 2>&1 ||
      { head -20 "$T/diff"; fail "$s on $n ranks differs from one process"; }
    diff <(grep -v time_s "$T/$s/one.foam.json") <(grep -v time_s "$T/$s/r$n.foam.json") ||
      fail "$s: the report on $n ranks differs"
    ls "$T/$s" | grep -q tmp && fail "$s on $n ranks: a temporary left: $(ls "$T/$s")"
  done
  echo "$s: 2 and 3 ranks = one process"
done
mpi 2 "$D/stream-quarter.toml" -o "$T/bad/p.h5" --stream --set discretization.lattice=glass \
  --set run.symmetry=[] > "$T/err" 2>&1
rc=$?
[ $rc = 2 ] || { cat "$T/err"; fail "glass on 2 ranks: exit $rc, not 2"; }
grep -q 'lattice = "glass"' "$T/err" || { cat "$T/err"; fail "glass on 2 ranks not named"; }
[ ! -e "$T/bad" ] || fail "files left after bad input on 2 ranks: $(ls "$T/bad")"
mpi 2 "$D/stream-cuts.toml" -o "$T/bad/p.h5" > "$T/err" 2>&1
rc=$?
[ $rc = 2 ] || { cat "$T/err"; fail "2 ranks without --stream: exit $rc, not 2"; }
grep -q "only --stream splits the work" "$T/err" || { cat "$T/err"; fail "no --stream not named"; }
[ ! -e "$T/bad" ] || fail "files left after foamgen without --stream on 2 ranks"
echo "OK"
