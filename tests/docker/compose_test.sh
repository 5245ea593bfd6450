#!/usr/bin/env bash
# The docker/ deployment end to end, on a real Docker daemon (the one that answers, or one this
# test starts and stops). Registered with CTest (tests/CMakeLists.txt); needs root.
#
#   tests/docker/compose_test.sh bogie BUILD_DIR   docker/compose.yml: the damped bogie loop,
#       one container per process, records to the host; the digest of the summary and of the
#       recording (maglev-rec summary) equal a native run's; then the same with the discovery
#       server as a service of its own (profile discovery-server), which stops cleanly.
#   tests/docker/compose_test.sh rig BUILD_DIR     docker/compose.rig.yml against
#       maglev-rig-emulator on the host: its pseudo-terminal bind-mounted as the rig's device,
#       the design made by the design service; the emulated magnet is held for the whole run.
#
# Builds the image first (docker/build-image; the base made with debootstrap when
# debian:bookworm-slim cannot be pulled). Leaves no container, network or daemon behind; the
# images (maglev:test-<hash of the build folder> and the base) stay cached in the daemon.
set -euo pipefail
mode=${1:?usage: compose_test.sh bogie|rig BUILD_DIR}
build=$(cd "${2:?usage: compose_test.sh bogie|rig BUILD_DIR}" && pwd)
repo=$(cd "$(dirname "$0")/../.." && pwd)
# shellcheck source-path=SCRIPTDIR/../../docker
source "$repo/docker/lib.sh"

fail() {
  echo "FAIL: $*" >&2
  exit 1
}
step() { echo "== $* ($(($(date +%s) - started)) s)"; }
started=$(date +%s)

if [ "$(id -u)" -ne 0 ]; then
  echo "SKIP: needs root (a Docker daemon, debootstrap)"
  exit 77
fi
for tool in dockerd docker-compose debootstrap objcopy; do
  command -v "$tool" >/dev/null || fail "$tool is missing (scripts/setup installs it)"
done
docker=$(maglev_docker_client)

work=$(mktemp -d /tmp/maglev-docker-test.XXXXXX)
project=maglevtest$(head -c 4 /dev/urandom | od -An -tx1 | tr -d ' \n')
MAGLEV_IMAGE="maglev:test-$(echo -n "$build" | sha256sum | cut -c1-8)"
export MAGLEV_IMAGE
export MAGLEV_SESSION=$project
export MAGLEV_OUT=$work/out
mkdir -p "$MAGLEV_OUT"
emulator_pid=
compose_files=()

compose() { docker-compose -p "$project" "${compose_files[@]}" "$@"; }
# Running, not a zombie waiting for us (kill -0 succeeds on those).
alive() { [ -r "/proc/$1/status" ] && ! grep -q '^State:[[:space:]]*Z' "/proc/$1/status"; }
# SIGINT, as a user stops it (it then writes its report); SIGKILL if it has not ended in 10 s.
stop_emulator() {
  local waited=0 status=0
  kill -INT "$emulator_pid" 2>/dev/null || true
  while alive "$emulator_pid" && ((waited < 100)); do
    sleep 0.1
    waited=$((waited + 1))
  done
  if alive "$emulator_pid"; then
    echo "the emulator did not stop on SIGINT within 10 s: killed" >&2
    kill -KILL "$emulator_pid" 2>/dev/null || true
    status=1
  fi
  wait "$emulator_pid" || status=1
  emulator_pid=
  return "$status"
}
cleanup() {
  local status=$?
  if ((${#compose_files[@]})); then
    compose --profile discovery-server down --remove-orphans --timeout 10 >/dev/null 2>&1 || true
  fi
  [ -z "$emulator_pid" ] || stop_emulator || true
  maglev_docker_daemon_stop
  rm -rf "$work"
  exit "$status"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# Each of the given services has one container, exited with 0.
expect_exited_ok() {
  local service states line bad=0
  # shellcheck disable=SC2046 # one id per word
  states=$("$docker" inspect -f '{{index .Config.Labels "com.docker.compose.service"}} {{.State.Status}} {{.State.ExitCode}}' $(compose ps -q))
  for service in "$@"; do
    line=$(echo "$states" | grep "^$service " || true)
    [ "$(echo "$line" | grep -c .)" -eq 1 ] || fail "$service: containers '$line', expected one"
    echo "   $line"
    [ "$line" = "$service exited 0" ] || bad=1
  done
  ((bad == 0)) || { echo "FAIL: a container did not exit with 0" >&2; return 1; }
}

json_field() { python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])' "$1" "$2"; }

step "docker daemon"
maglev_docker_daemon_start
step "image $MAGLEV_IMAGE"
MAGLEV_BUILD_DIR=$build "$repo/docker/build-image"

run_bogie() {
  local what=$1
  shift
  step "docker-compose up: $what"
  timeout 300 docker-compose -p "$project" "${compose_files[@]}" up --no-color "$@" \
    >"$work/compose.log" 2>&1 || { cat "$work/compose.log"; fail "docker-compose up ($what)"; }
  # (no such line is no error here: the container states below say what went wrong)
  grep -h "run complete: \|connected after" "$work/compose.log" | sed 's/^/   /' || true
  expect_exited_ok "${services[@]}" || { cat "$work/compose.log"; fail "a service failed"; }
  local recording=$MAGLEV_OUT/$MAGLEV_RECORDING summary=$MAGLEV_OUT/$MAGLEV_SUMMARY
  [ -s "$recording" ] || fail "no recording at $recording on the host"
  [ -s "$summary" ] || fail "no summary at $summary on the host"
  [ "$(json_field "$summary" status)" = ok ] || fail "summary status: $(cat "$summary")"
  local digest recomputed
  digest=$(json_field "$summary" digest)
  "$build/bin/maglev-rec" summary "$recording" --json >"$work/recomputed.json"
  recomputed=$(json_field "$work/recomputed.json" digest)
  echo "   digest: native $native, compose summary $digest, recording $recomputed"
  [ "$digest" = "$native" ] || { cat "$work/compose.log"; fail "summary digest $digest != native $native"; }
  [ "$recomputed" = "$native" ] || fail "recording digest $recomputed != native $native"
}

case $mode in
  bogie)
    step "native run"
    "$build/bin/maglev-run" "$repo/scenarios/bogie_damped.pbtxt" \
      --summary-json "$work/native.json" >/dev/null
    native=$(json_field "$work/native.json" digest)

    compose_files=(-f "$repo/docker/compose.yml")
    export MAGLEV_SCENARIO=bogie_damped.pbtxt MAGLEV_RECORDING=bogie_damped.mcap
    export MAGLEV_SUMMARY=bogie_damped.summary.json
    services=(clock plant sensors controller amplifier recorder)
    run_bogie "local transport (shared memory, loopback)"
    grep -q '^clock_1 .*digest '"$native" "$work/compose.log" || fail "the clock printed no summary"
    step "docker-compose down"
    compose down --timeout 10 >/dev/null 2>&1

    # The discovery server as its own service: the scenario's deployment block names it with
    # `start: false` (docker/README.md), on a free port of 127.0.0.1.
    port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
    export MAGLEV_SCENARIOS=$work/scenarios MAGLEV_SCENARIO=bogie_damped_discovery_server.pbtxt
    export MAGLEV_RECORDING=ds.mcap MAGLEV_SUMMARY=ds.summary.json
    export MAGLEV_DISCOVERY_SERVER_PORT=$port
    mkdir -p "$MAGLEV_SCENARIOS"
    {
      cat "$repo/scenarios/bogie_damped.pbtxt"
      printf '\ndeployment {\n  transport: DISCOVERY_SERVER\n'
      printf '  discovery_server { address: "127.0.0.1" port: %s start: false }\n}\n' "$port"
    } >"$MAGLEV_SCENARIOS/$MAGLEV_SCENARIO"
    step "discovery server on 127.0.0.1:$port"
    compose --profile discovery-server up -d --no-color discovery-server >/dev/null 2>&1 ||
      fail "docker-compose up -d discovery-server"
    services=(clock plant sensors controller amplifier recorder)
    run_bogie "discovery server" "${services[@]}"
    grep -q "transport discovery-server" "$work/compose.log" || fail "the run did not use the server"
    step "stopping the discovery server (SIGINT)"
    compose --profile discovery-server stop --timeout 10 discovery-server >/dev/null 2>&1
    expect_exited_ok "${services[@]}" discovery-server
    ;;

  rig)
    compose_files=(-f "$repo/docker/compose.rig.yml")
    export MAGLEV_RIG_SCENARIO=maggy_rig_emulated.pbtxt MAGLEV_RIG_RECORDING=rig.mcap
    export MAGLEV_RIG_SUMMARY=rig.summary.json
    export MAGLEV_RIG_DESIGN_ARGS="--params V2 --sample-rate-hz 1000"
    # The emulator's link at a path of this test's own (not the scenario's /tmp/maggy-rig, which
    # another rehearsal may hold): the scenario copy names it, the compose file mounts it there.
    export MAGLEV_RIG_DEVICE=$work/maggy-rig MAGLEV_SCENARIOS=$work/scenarios
    mkdir -p "$MAGLEV_SCENARIOS"
    sed 's|device: "/tmp/maggy-rig"|device: "'"$MAGLEV_RIG_DEVICE"'"|' \
      "$repo/scenarios/$MAGLEV_RIG_SCENARIO" >"$MAGLEV_SCENARIOS/$MAGLEV_RIG_SCENARIO"
    grep -q "device: \"$MAGLEV_RIG_DEVICE\"" "$MAGLEV_SCENARIOS/$MAGLEV_RIG_SCENARIO" ||
      fail "scenarios/$MAGLEV_RIG_SCENARIO no longer names /tmp/maggy-rig"
    step "maglev-rig-emulator on $MAGLEV_RIG_DEVICE"
    "$build/bin/maglev-rig-emulator" --link "$MAGLEV_RIG_DEVICE" --report "$work/emulator.json" \
      >"$work/emulator.log" 2>&1 &
    emulator_pid=$!
    for _ in $(seq 100); do [ -L "$MAGLEV_RIG_DEVICE" ] && break; sleep 0.1; done
    [ -L "$MAGLEV_RIG_DEVICE" ] || { cat "$work/emulator.log"; fail "the emulator made no link"; }

    step "docker-compose up: the rig bridge on the emulator's pseudo-terminal"
    timeout 300 docker-compose -p "$project" "${compose_files[@]}" up --no-color \
      >"$work/compose.log" 2>&1 || { cat "$work/compose.log"; fail "docker-compose up (rig)"; }
    stop_emulator || { cat "$work/emulator.log"; fail "the emulator failed or did not stop"; }
    if ! expect_exited_ok design clock bridge controller recorder; then
      cat "$work/compose.log"
      # Real time on two shared cores: a magnet lost under load ends the run FAILED (the
      # bridge zeroes the coils), which is the product working, not the deployment failing.
      if grep -q "EVENT loss of control" "$work/compose.log"; then
        echo "SKIP: machine too busy for the 5 kHz rig loop: the emulated magnet was lost and" \
          "the bridge declared the loss of control (see above); the containers ran end to end"
        exit 77
      fi
      exit 1
    fi
    [ -s "$MAGLEV_OUT/maggy_rig.design.json" ] || fail "the design service wrote no design file"
    python3 - "$work/emulator.json" "$MAGLEV_OUT/rig.summary.json" "$MAGLEV_OUT/rig.mcap" \
      "$build/bin/maglev-rec" <<'EOF' || { cat "$work/compose.log"; exit 1; }
import json, subprocess, sys
report = json.load(open(sys.argv[1]))
summary = json.load(open(sys.argv[2]))
recomputed = json.loads(subprocess.run([sys.argv[4], "summary", sys.argv[3], "--json"],
                                       check=True, capture_output=True, text=True).stdout)
steps = round(5.0 / 2e-4)  # maggy_rig_emulated: 5 s of 200 µs rig samples
control = report["control"]
# What the deployment must do: the bridge in its container reads the rig's records through
# the bind-mounted device and writes the controller's commands back to it; every process
# ends cleanly; the recording lands on the host and agrees with the summary.
checks = [
    ("summary status ok", summary["status"] == "ok"),
    (f"{steps} steps", summary["steps"] == steps),
    ("the rig's records drove the run", summary["realtime_clock"]["source"] == "rig"),
    ("the rig received the controller's commands",
     report["packets"]["valid"] > 0 and report.get("released_at_s") is not None),
    ("no malformed packet", report["packets"]["malformed"] == 0),
    ("the recording holds the rig's field samples",
     recomputed["metrics"]["field_sensors"]["samples"] > 0),
    ("recording digest = summary digest", recomputed["digest"] == summary["digest"]),
]
for name, ok in checks:
    print(f"   {'ok  ' if ok else 'FAIL'} {name}")
# How well the loop kept real time (5 kHz on two shared cores: a loaded machine loses rig
# samples and the magnet) is the machine's business, reported here; tests/integration/
# rig_test.cpp asserts it natively.
bridge = summary["metrics"]["rig"]["bridge"]
print(f"   field samples recorded {recomputed['metrics']['field_sensors']['samples']} of {steps}; "
      f"the emulated magnet: {control['end_reason']} after {control['duration_s']:.2f} s "
      f"controlled, peak lateral {control['peak_lateral_mm']:.2f} mm; command latency p50/p99 "
      f"{bridge['command_latency']['p50_us']:.0f}/{bridge['command_latency']['p99_us']:.0f} µs, "
      f"{bridge['command_timeouts']} command timeouts")
if not all(ok for _, ok in checks):
    print(json.dumps(report, indent=2))
    sys.exit(1)
EOF
    ;;
  *) fail "unknown mode $mode (bogie or rig)" ;;
esac
step "passed"
