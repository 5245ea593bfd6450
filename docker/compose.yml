# The damped bogie loop (scenarios/bogie_damped.pbtxt) as one container per process: the lockstep
# clock, plant, gap sensors, controller, coil amplifier and recorder (Debian's docker-compose
# 1.29; docker/README.md). `docker-compose up` runs it to the end; the recording and the
# summary land in the host's out/ folder:
#
#   docker/build-image && docker-compose -f docker/compose.yml up
#
# Settings come from docker/.env (the scenario, the session nonce every process of the run
# shares, the file names, extra maglev-run options); variables in the environment override it.
# One host runs a subset with `docker-compose up clock recorder ...` (several hosts: README).
#
# Host networking and host IPC: the default `local` transport is shared memory (the host's
# /dev/shm) plus UDP on 127.0.0.1, which then spans the containers as it spans processes.
# Host PID namespace: Fast DDS builds a participant's GUID from its PID and 16 random bits;
# in private namespaces every container's process has the same small PID.

x-maglev: &maglev
  image: ${MAGLEV_IMAGE:-maglev:latest}
  network_mode: host
  ipc: host
  pid: host
  # docker-init as PID 1 forwards signals (Ctrl-C, docker-compose stop) to the process.
  init: true
  environment:
    TINI_SUBREAPER: "1"   # it is not PID 1 in the host's PID namespace: reap as a subreaper
  working_dir: /opt/maglev
  volumes:
    - ${MAGLEV_SCENARIOS:-../scenarios}:/opt/maglev/scenarios:ro
    - ${MAGLEV_OUT:-../out}:/opt/maglev/out
  restart: "no"

services:
  # The clock's host prints the run summary (docker-compose logs clock) and writes it as JSON.
  clock:
    <<: *maglev
    command: >-
      maglev-run scenarios/${MAGLEV_SCENARIO} --here clock --session ${MAGLEV_SESSION}
      --record out/${MAGLEV_RECORDING} --summary-json out/${MAGLEV_SUMMARY} ${MAGLEV_RUN_ARGS}
  plant:
    <<: *maglev
    command: >-
      maglev-run scenarios/${MAGLEV_SCENARIO} --here plant --session ${MAGLEV_SESSION}
      --record out/${MAGLEV_RECORDING} ${MAGLEV_RUN_ARGS}
  sensors:
    <<: *maglev
    command: >-
      maglev-run scenarios/${MAGLEV_SCENARIO} --here sensors --session ${MAGLEV_SESSION}
      --record out/${MAGLEV_RECORDING} ${MAGLEV_RUN_ARGS}
  controller:
    <<: *maglev
    command: >-
      maglev-run scenarios/${MAGLEV_SCENARIO} --here controller --session ${MAGLEV_SESSION}
      --record out/${MAGLEV_RECORDING} ${MAGLEV_RUN_ARGS}
  amplifier:
    <<: *maglev
    command: >-
      maglev-run scenarios/${MAGLEV_SCENARIO} --here amplifier --session ${MAGLEV_SESSION}
      --record out/${MAGLEV_RECORDING} ${MAGLEV_RUN_ARGS}
  recorder:
    <<: *maglev
    command: >-
      maglev-run scenarios/${MAGLEV_SCENARIO} --here recorder --session ${MAGLEV_SESSION}
      --record out/${MAGLEV_RECORDING} ${MAGLEV_RUN_ARGS}

  # Only with a discovery server (profile `discovery-server`, or named on the command line): a
  # scenario whose deployment block names it with `start: false` (docker/README.md), so that
  # no maglev-run starts one of its own. It outlives runs: start it first with `up -d`.
  # fast-discovery-server 2.9.1 stops cleanly on SIGINT only.
  discovery-server:
    <<: *maglev
    profiles: [discovery-server]
    command: >-
      fast-discovery-server -i ${MAGLEV_DISCOVERY_SERVER_ID:-0}
      -l ${MAGLEV_DISCOVERY_SERVER_ADDRESS:-127.0.0.1} -p ${MAGLEV_DISCOVERY_SERVER_PORT:-11811}
    stop_signal: SIGINT
