# Shared start of the MPI tests (sourced with the test's arguments, after the test's own `set`):
# BIN (the tools, $1), SRC (the source tree, $2), MPIEXEC ($3), a scratch directory T removed on
# exit, fail MESSAGE, and Open MPI's settings for this machine: as root, more ranks than cores,
# waiting ranks giving the core away.
BIN=${1:?bin dir}
SRC=${2:?source dir}
MPIEXEC=${3:?mpiexec}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
export OMPI_MCA_mpi_yield_when_idle=1
