#!/usr/bin/env bash
# A real one-node Slurm cluster on this machine (munged, slurmctld, slurmd from Debian's
# packages; a generated slurm.conf on 127.0.0.1 with free ports, process tracking without
# cgroups, state, spool and logs in a temporary directory), then scripts/slurm/slurm_submit.sh:
#   1. a small sweep as 3 shard tasks + the merge job: OUT/merged equals an unsharded run's
#      episodes.csv and summary.csv byte for byte;
#   2. the same with task 1 killed mid-run (scancel --signal=KILL) and requeued (scontrol
#      requeue): the merged files are still identical, no shard holds a row twice, and task 1's
#      log shows its second start.
# Every daemon it started is stopped by pid on exit, also on failure. Skips (exit 77) where the
# daemons cannot start: not root, packages missing, daemons that do not come up.
# usage: slurm_test.sh CAMX SOURCE_DIR
set -uo pipefail
camx=${1:?usage: slurm_test.sh CAMX SOURCE_DIR}
src=${2:?usage: slurm_test.sh CAMX SOURCE_DIR}
timeout_s=${CAMX_SLURM_TEST_TIMEOUT:-300}

skip() { echo "SKIP: $*"; exit 77; }
fail() { echo "FAIL: $*"; show_logs; exit 1; }

[ "$(id -u)" -eq 0 ] || skip "slurmd must run as root to start jobs (run the tests as root)"
for c in munged slurmctld slurmd sbatch squeue scontrol scancel sinfo; do
  command -v "$c" >/dev/null || skip "$c not found (scripts/setup.sh installs munge, slurmctld, slurmd, slurm-client)"
done

# a Slurm job running these tests must not leak its own cluster's variables into ours
while read -r v; do unset "$v"; done < <(compgen -e | grep '^SLURM_' || true)

tmp=$(mktemp -d /tmp/camx-slurm.XXXXXX)
chmod 755 "$tmp"  # munged wants its socket directory searchable by all
pids=()

show_logs() {
  for f in "$tmp"/*.log "$tmp"/*.out "$tmp"/run*/logs/*.out; do
    [ -f "$f" ] && { echo "--- $f (last 15 lines)"; tail -n 15 "$f"; }
  done
}

cleanup() {
  if [ -n "${SLURM_CONF:-}" ] && [ -f "$SLURM_CONF" ]; then
    scancel --quiet --full --user=root 2>/dev/null || true
    for _ in $(seq 1 20); do
      [ -z "$(squeue -h 2>/dev/null)" ] && break
      sleep 0.5
    done
    # job steps (slurmstepd) outlive slurmd: ask for their pids before slurmd goes
    scontrol listpids 2>/dev/null | awk 'NR > 1 { print $1 }' | xargs -r kill -9 2>/dev/null
  fi
  for ((k = ${#pids[@]} - 1; k >= 0; --k)); do kill "${pids[k]}" 2>/dev/null; done
  for p in "${pids[@]}"; do
    for _ in $(seq 1 20); do kill -0 "$p" 2>/dev/null || break; sleep 0.25; done
    kill -9 "$p" 2>/dev/null
  done
  rm -rf "$tmp"
}
trap cleanup EXIT

free_port() {  # a TCP port on 127.0.0.1 nothing listens on
  local p
  for _ in $(seq 1 200); do
    p=$((20000 + RANDOM % 40000))
    if ! (exec 3<>"/dev/tcp/127.0.0.1/$p") 2>/dev/null; then echo "$p"; return; fi
  done
  return 1
}

echo "slurm test: starting munged"
head -c 1024 /dev/urandom > "$tmp/munge.key"
chmod 400 "$tmp/munge.key"
munged -F --key-file="$tmp/munge.key" --socket="$tmp/munge.sock" --pid-file="$tmp/munged.pid" \
  --log-file="$tmp/munged.log" --seed-file="$tmp/munged.seed" > "$tmp/munged.out" 2>&1 &
pids+=($!)
for _ in $(seq 1 40); do [ -S "$tmp/munge.sock" ] && break; sleep 0.25; done
[ -S "$tmp/munge.sock" ] || { show_logs; skip "munged did not start"; }

ctld_port=$(free_port) && d_port=$(free_port) || skip "no free TCP port on 127.0.0.1"
[ "$ctld_port" != "$d_port" ] || d_port=$((ctld_port + 1))
host=$(hostname -s)
mkdir -p "$tmp/state" "$tmp/spool"
cat > "$tmp/slurm.conf" <<CONF
ClusterName=camxtest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$d_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$tmp/munge.sock
CredType=cred/munge
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
MpiDefault=none
SwitchType=switch/none
ReturnToService=2
MailProg=/bin/true
NodeName=camxnode NodeAddr=127.0.0.1 NodeHostname=$host CPUs=2 RealMemory=1000 State=UNKNOWN
PartitionName=camx Nodes=camxnode Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$tmp/slurm.conf"

echo "slurm test: starting slurmctld (port $ctld_port) and slurmd (port $d_port)"
slurmctld -D -f "$SLURM_CONF" > "$tmp/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" -N camxnode > "$tmp/slurmd.out" 2>&1 &
pids+=($!)
up=""
for _ in $(seq 1 60); do
  if [ "$(sinfo -h -n camxnode -o %T 2>/dev/null)" = "idle" ]; then up=1; break; fi
  sleep 0.5
done
[ -n "$up" ] || { show_logs; skip "slurmctld/slurmd did not bring up a node (logs above)"; }
echo "slurm test: cluster up (node camxnode idle)"

sweep="$tmp/sweep.yaml"
cat > "$sweep" <<YAML
env: car
setting: mixed
methods: [cam, greedy]
model: $src/scenarios/models/car.safetensors
grid:
  agents: [64, 128]
cases: 20
seed: 3
max_steps: 256
candidates: 1000
YAML
echo "slurm test: the unsharded run"
"$camx" sweep "$sweep" --out "$tmp/ref" --quiet || fail "the unsharded sweep failed"
total=$(($(wc -l < "$tmp/ref/episodes.csv") - 1))

job_state() { scontrol show job "$1" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | head -n 1; }

wait_job() {  # until job $1 has ended; prints its final state
  local s
  for _ in $(seq 1 $((timeout_s * 2))); do
    s=$(job_state "$1")
    case "$s" in COMPLETED|FAILED|CANCELLED|TIMEOUT|NODE_FAIL|OUT_OF_MEMORY|BOOT_FAIL|DEADLINE)
      echo "$s"; return 0 ;;
    esac
    sleep 0.5
  done
  echo "TIMEOUT_WAITING"
}

submit() {  # submit $1 => sets array and merge job ids
  local text
  text=$(CAMX="$camx" bash "$src/scripts/slurm/slurm_submit.sh" "$sweep" "$1" 3 --cpus-per-task=1 2>&1) ||
    fail "slurm_submit.sh failed: $text"
  echo "$text"
  array=$(sed -n 's/.*shard tasks: job \([0-9]*\).*/\1/p' <<< "$text")
  merge=$(sed -n 's/.*merge: job \([0-9]*\).*/\1/p' <<< "$text")
  [ -n "$array" ] && [ -n "$merge" ] || fail "no job ids in: $text"
}

same_as_unsharded() {  # $1: the submission's OUT
  for f in episodes.csv summary.csv; do
    cmp -s "$1/merged/$f" "$tmp/ref/$f" || fail "$1/merged/$f differs from the unsharded run's"
  done
  local n=0
  for i in 1 2 3; do
    local rows
    rows=$(tail -n +2 "$1/shard-$i/episodes.csv")
    [ -z "$(sort <<< "$rows" | uniq -d)" ] || fail "shard $i holds a row twice"
    n=$((n + $(wc -l <<< "$rows")))
  done
  [ "$n" -eq "$total" ] || fail "the shards hold $n rows, the sweep has $total episodes"
}

echo "slurm test: 1. three shard tasks and the merge"
submit "$tmp/run1"
s=$(wait_job "$merge")
[ "$s" = COMPLETED ] || fail "the merge job ended $s"
same_as_unsharded "$tmp/run1"
echo "slurm test: 1. merged = unsharded, byte for byte"

echo "slurm test: 2. task 1 killed mid-run and requeued"
submit "$tmp/run2"
rows1=0
for _ in $(seq 1 $((timeout_s * 10))); do
  if [ "$(job_state "${array}_1")" = RUNNING ] && [ -f "$tmp/run2/shard-1/episodes.csv" ]; then
    rows1=$(($(wc -l < "$tmp/run2/shard-1/episodes.csv") - 1))
    [ "$rows1" -ge 1 ] && break
  fi
  sleep 0.1
done
[ "$rows1" -ge 1 ] || fail "task 1 never wrote a row"
scancel --signal=KILL "${array}_1" || fail "scancel --signal=KILL ${array}_1 failed"
for _ in $(seq 1 300); do
  case "$(job_state "${array}_1")" in RUNNING|COMPLETING) sleep 0.1 ;; *) break ;; esac
done
killed_at=$(($(wc -l < "$tmp/run2/shard-1/episodes.csv") - 1))
share=$(( (total + 2) / 3 ))
[ "$killed_at" -lt "$share" ] ||
  fail "task 1 had finished its $share episodes before the kill landed (the sweep is too small)"
echo "slurm test: 2. killed ${array}_1 ($(job_state "${array}_1")) with $killed_at of $share rows"
scontrol requeue "${array}_1" || fail "scontrol requeue ${array}_1 failed"
# a requeued job waits ~2 minutes before it is eligible again; start it now
scontrol update JobId="${array}_1" StartTime=now || fail "cannot release ${array}_1"
s=$(wait_job "$merge")
[ "$s" = COMPLETED ] || fail "the merge job ended $s after the requeue"
grep -q "start 1 of this task" "$tmp/run2/logs/shard-1.out" ||
  fail "task 1's log shows no second start"
same_as_unsharded "$tmp/run2"
echo "slurm test: 2. after kill and requeue, merged = unsharded, byte for byte, no row twice"
echo "slurm test: passed"
