# shellcheck shell=bash
# Shared by the docker/ scripts (sourced, not run).
MAGLEV_DOCKER_DIR=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)

# Debian's docker client (/usr/bin/docker, 20.10 with docker.io), not another one that may
# shadow it on PATH; DOCKER overrides.
maglev_docker_client() {
  if [ -n "${DOCKER:-}" ]; then
    echo "$DOCKER"
  elif [ -x /usr/bin/docker ]; then
    echo /usr/bin/docker
  else
    command -v docker || { echo "docker: no docker client (apt-get install docker.io)" >&2; return 1; }
  fi
}

# The first mirror URI of this machine's apt sources that serves SUITE (one-line and deb822
# formats), or nothing.
maglev_apt_mirror() {
  { maglev_apt_mirrors "$1"; } | head -n1
}
maglev_apt_mirrors() {
  local suite=$1 files=()
  for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list; do [ -f "$f" ] && files+=("$f"); done
  if ((${#files[@]})); then
    awk -v want="$suite" '
      $1 == "deb" { i = 2; if ($i ~ /^\[/) { while ($i !~ /\]$/ && i < NF) i++; i++ }
                    if ($(i + 1) == want) { print $i; exit } }' "${files[@]}"
  fi
  files=()
  for f in /etc/apt/sources.list.d/*.sources; do [ -f "$f" ] && files+=("$f"); done
  if ((${#files[@]})); then
    awk -v want="$suite" 'BEGIN { RS = ""; FS = "\n" }
      { uris = ""; suites = ""; deb = 0
        for (i = 1; i <= NF; i++) {
          line = $i
          if (line ~ /^URIs:/) { sub(/^URIs:[ \t]*/, "", line); uris = line }
          if (line ~ /^Suites:/) { sub(/^Suites:[ \t]*/, "", line); suites = line }
          if (line ~ /^Types:/ && line ~ /[ \t]deb([ \t]|$)/) deb = 1
        }
        n = split(suites, s, /[ \t]+/)
        for (j = 1; j <= n; j++)
          if (deb && s[j] == want) { split(uris, u, /[ \t]+/); print u[1]; exit } }' "${files[@]}"
  fi
}

# A Docker daemon for the tests: the one that answers, or one started here with
# docker/daemon.json (no bridge network, no iptables rules: only host networking is used), on
# the default socket and data root (images stay cached there). Sets MAGLEV_DOCKERD_PID when it started one;
# maglev_docker_daemon_stop stops that one only.
MAGLEV_DOCKERD_PID=
MAGLEV_DOCKERD_DIR=
maglev_docker_daemon_start() {
  local docker
  docker=$(maglev_docker_client) || return 1
  if "$docker" info >/dev/null 2>&1; then
    echo "docker: using the running daemon ($("$docker" version -f '{{.Server.Version}}'))"
    return 0
  fi
  command -v dockerd >/dev/null || { echo "docker: no dockerd (apt-get install docker.io)" >&2; return 1; }
  MAGLEV_DOCKERD_DIR=$(mktemp -d /tmp/maglev-dockerd.XXXXXX)
  dockerd --config-file "$MAGLEV_DOCKER_DIR/daemon.json" \
    >"$MAGLEV_DOCKERD_DIR/dockerd.log" 2>&1 &
  MAGLEV_DOCKERD_PID=$!
  local waited=0
  until "$docker" info >/dev/null 2>&1; do
    if ! kill -0 "$MAGLEV_DOCKERD_PID" 2>/dev/null; then
      echo "docker: dockerd exited:" >&2
      cat "$MAGLEV_DOCKERD_DIR/dockerd.log" >&2
      MAGLEV_DOCKERD_PID=
      return 1
    fi
    if ((waited >= 120)); then
      echo "docker: dockerd did not answer within 60 s:" >&2
      tail -n 20 "$MAGLEV_DOCKERD_DIR/dockerd.log" >&2
      maglev_docker_daemon_stop
      return 1
    fi
    sleep 0.5
    waited=$((waited + 1))
  done
  echo "docker: started dockerd (pid $MAGLEV_DOCKERD_PID, $("$docker" version -f '{{.Server.Version}}'))"
}

maglev_docker_daemon_stop() {
  if [ -n "$MAGLEV_DOCKERD_PID" ]; then
    local containerd
    containerd=$(cat /var/run/docker/containerd/containerd.pid 2>/dev/null || true)
    if [ -n "$containerd" ] && [ "$(ps -o ppid= -p "$containerd" 2>/dev/null | tr -d ' ')" != "$MAGLEV_DOCKERD_PID" ]; then
      containerd=  # not ours
    fi
    kill -TERM "$MAGLEV_DOCKERD_PID" 2>/dev/null || true
    local waited=0
    while kill -0 "$MAGLEV_DOCKERD_PID" 2>/dev/null && ((waited < 60)); do
      sleep 0.5
      waited=$((waited + 1))
    done
    if kill -0 "$MAGLEV_DOCKERD_PID" 2>/dev/null; then
      echo "docker: dockerd did not stop within 30 s; killing it and its containerd" >&2
      kill -KILL "$MAGLEV_DOCKERD_PID" 2>/dev/null || true
      # The containerd it started (a stopped dockerd stops it; a killed one does not).
      [ -z "$containerd" ] || kill -TERM "$containerd" 2>/dev/null || true
    fi
    wait "$MAGLEV_DOCKERD_PID" 2>/dev/null || true
    echo "docker: stopped dockerd (pid $MAGLEV_DOCKERD_PID)"
    MAGLEV_DOCKERD_PID=
  fi
  [ -z "$MAGLEV_DOCKERD_DIR" ] || rm -rf "$MAGLEV_DOCKERD_DIR"
  MAGLEV_DOCKERD_DIR=
}
