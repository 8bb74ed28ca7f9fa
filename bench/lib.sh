# Helpers shared by the side-by-side benchmark scripts (sourced, not run).
#
#   need_packages PKG...        apt-get install the Debian packages that are missing
#   $(mpi_prefix NP) CMD...     CMD on NP MPI ranks (NP=1: CMD alone, no launcher)
#   launch NP CMD...            CMD on NP ranks through LAUNCHER (mpirun or srun)
#   timed PREFIX CMD...         run CMD, output to PREFIX.log; sets WALL_S (wall seconds),
#                               OWN_CPU_S (user+system of CMD and its children) and
#                               OTHER_CPU_S (CPU seconds the rest of the machine used meanwhile)
#   wait_quiet                  with QUIET_WAIT_S > 0: wait (at most that long) until the rest
#                               of the machine uses less than QUIET_CORES (0.3) cores
#   ratio A B                   A / B (awk: the engines print exponents, which bc cannot read)
#   record CSV FIELDS...        append one comma-separated row
#   machine_note                one line on the machine and its load
BENCH_DIR="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
REPO_DIR="$(cd "$BENCH_DIR/.." && pwd)"
# Open MPI refuses to run as root unless told; containers often run as root.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1

need_packages() {
  local missing=() p
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "[setup] installing missing Debian packages: ${missing[*]}"
  local sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo apt-get update -q && DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q "${missing[@]}" \
    || { echo "[setup] apt-get install ${missing[*]} failed" >&2; exit 1; }
}

# MPI_BIND (core): Open MPI's --bind-to. Pinning each rank to a core is the peers' best case on
# a quiet machine; on a machine shared with other work, "none" lets the kernel move a rank off
# a busy core instead of stalling its partner.
mpi_prefix() {
  [ "$1" -eq 1 ] || echo "mpirun --allow-run-as-root -np $1 --bind-to ${MPI_BIND:-core}"
}

# A command on NP ranks through LAUNCHER (mpirun: Open MPI's, see mpi_prefix; srun: Slurm's,
# THREADS cores per task, inside an allocation), for the weak-scaling ladders.
launch() {
  local np=$1; shift
  case ${LAUNCHER:-mpirun} in
    srun) srun -n "$np" -c "${THREADS:-1}" "$@" ;;
    mpirun) $(mpi_prefix "$np") "$@" ;;
    *) echo "LAUNCHER must be mpirun or srun, not '$LAUNCHER'" >&2; exit 2 ;;
  esac
}

# Busy CPU ticks of the whole machine (user+nice+system+irq+softirq over all cores).
busy_ticks() { awk '/^cpu /{print $2 + $3 + $4 + $7 + $8}' /proc/stat; }

wait_quiet() {
  local waited=0 t0 t1 busy
  [ "${QUIET_WAIT_S:-0}" -gt 0 ] || return 0
  while [ "$waited" -lt "$QUIET_WAIT_S" ]; do
    t0=$(busy_ticks); sleep 2; t1=$(busy_ticks)
    busy=$(echo "($t1 - $t0) / $(getconf CLK_TCK) / 2" | bc -l)
    [ "$(echo "$busy < ${QUIET_CORES:-0.3}" | bc -l)" = 1 ] && return 0
    sleep 3; waited=$((waited + 5))
  done
  echo "  [quiet] the machine stayed busy for ${QUIET_WAIT_S} s; running anyway" >&2
}

timed() {
  local prefix=$1; shift
  local t0 t1 rc user sys
  wait_quiet
  t0=$(busy_ticks)
  /usr/bin/time -f '%e %U %S' -o "$prefix.time" "$@" > "$prefix.log" 2>&1
  rc=$?
  t1=$(busy_ticks)
  read -r WALL_S user sys < <(tail -1 "$prefix.time")
  OWN_CPU_S=$(echo "$user + $sys" | bc -l)
  OTHER_CPU_S=$(echo "o = ($t1 - $t0) / $(getconf CLK_TCK) - $OWN_CPU_S; if (o < 0) o = 0; o" | bc -l)
  OTHER_CPU_S=$(printf '%.2f' "$OTHER_CPU_S")
  if [ $rc -ne 0 ]; then
    echo "  FAILED (exit $rc): $* -- see $prefix.log" >&2
    tail -5 "$prefix.log" >&2
  fi
  return $rc
}

ratio() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.9g", a / b }'; }

record() {
  local csv=$1; shift
  local IFS=,
  echo "$*" >> "$csv"
}

machine_note() {
  local cpu
  cpu=$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')
  echo "# $(date -u +%Y-%m-%dT%H:%M:%SZ) $(uname -n), $cpu, $(nproc) cores," \
    "load average $(cut -d' ' -f1-3 /proc/loadavg)"
}
