# The Maggy rig in the loop (scenarios/maggy_rig.pbtxt; README "Attaching the rig"), one
# container per process: the rig bridge on the serial device, the LQR + Kalman controller, the
# recorder and the clock; before them, once, maglev-design writes the controller's design
# file. The recording and the summary land in the host's out/ folder:
#
#   docker-compose -f docker/compose.rig.yml up
#
# Rehearse first against maglev-rig-emulator on the host (docker/README.md):
#
#   build/bin/maglev-rig-emulator --link /tmp/maggy-rig &
#   MAGLEV_RIG_SCENARIO=maggy_rig_emulated.pbtxt MAGLEV_RIG_DEVICE=/tmp/maggy-rig \
#     MAGLEV_RIG_DESIGN_ARGS="--params V2 --sample-rate-hz 1000" docker-compose -f docker/compose.rig.yml up
#
# The rig's sample clock drives the run (real time). Settings: docker/.env and the variables
# below, all overridable from the environment.

x-maglev: &maglev
  image: ${MAGLEV_IMAGE:-maglev:latest}
  network_mode: host
  ipc: host
  pid: host         # docker/compose.yml says why
  init: true
  environment:
    TINI_SUBREAPER: "1"
  working_dir: /opt/maglev
  volumes:
    - ${MAGLEV_SCENARIOS:-../scenarios}:/opt/maglev/scenarios:ro
    - ${MAGLEV_OUT:-../out}:/opt/maglev/out
  restart: "no"
  # Every maglev-run checks the whole scenario, the controller's design file included.
  depends_on:
    design:
      condition: service_completed_successfully

# The others start once the bridge has: without its device, nothing else starts.
x-after-bridge: &after-bridge
  design:
    condition: service_completed_successfully
  bridge:
    condition: service_started

services:
  # The controller's design (the scenario's design_file, out/maggy_rig.design.json): a first
  # safe run has low gains (--r 300, README "Attaching the rig" step 3).
  design:
    <<: *maglev
    depends_on: []
    command: >-
      maglev-design ${MAGLEV_RIG_DESIGN_ARGS:---params V2 --sample-rate-hz 1000 --r 300}
      --out out/maggy_rig.design.json

  clock:
    <<: *maglev
    depends_on: *after-bridge
    command: >-
      maglev-run scenarios/${MAGLEV_RIG_SCENARIO:-maggy_rig.pbtxt} --here clock
      --session ${MAGLEV_SESSION} --record out/${MAGLEV_RIG_RECORDING:-rig.mcap}
      --summary-json out/${MAGLEV_RIG_SUMMARY:-rig.summary.json}
      ${MAGLEV_RUN_ARGS}

  # The serial device at the path the scenario names (device: "/dev/ttyACM0"), bind-mounted:
  # the device cgroup rules open USB CDC ACM (/dev/ttyACM*, the Teensy) and USB serial adapters
  # (/dev/ttyUSB*); a pseudo-terminal (the emulator) needs none. A missing device is an error
  # before the run starts (not an empty folder made in its place). `devices:` cannot carry a
  # pseudo-terminal: its copy of the node, outside devpts, opens with EIO.
  bridge:
    <<: *maglev
    volumes:
      - ${MAGLEV_SCENARIOS:-../scenarios}:/opt/maglev/scenarios:ro
      - ${MAGLEV_OUT:-../out}:/opt/maglev/out
      - type: bind
        source: ${MAGLEV_RIG_DEVICE:-/dev/ttyACM0}
        target: ${MAGLEV_RIG_DEVICE:-/dev/ttyACM0}
    device_cgroup_rules:
      - "c 166:* rwm"
      - "c 188:* rwm"
    command: >-
      maglev-run scenarios/${MAGLEV_RIG_SCENARIO:-maggy_rig.pbtxt} --here bridge
      --session ${MAGLEV_SESSION} --record out/${MAGLEV_RIG_RECORDING:-rig.mcap}
      ${MAGLEV_RUN_ARGS}

  controller:
    <<: *maglev
    depends_on: *after-bridge
    command: >-
      maglev-run scenarios/${MAGLEV_RIG_SCENARIO:-maggy_rig.pbtxt} --here controller
      --session ${MAGLEV_SESSION} --record out/${MAGLEV_RIG_RECORDING:-rig.mcap}
      ${MAGLEV_RUN_ARGS}

  recorder:
    <<: *maglev
    depends_on: *after-bridge
    command: >-
      maglev-run scenarios/${MAGLEV_RIG_SCENARIO:-maggy_rig.pbtxt} --here recorder
      --session ${MAGLEV_SESSION} --record out/${MAGLEV_RIG_RECORDING:-rig.mcap}
      ${MAGLEV_RUN_ARGS}
