# The maglev image: Debian 12 with the runtime packages the binaries link against, plus the
# project's built binaries (debug info stripped), shipped scenarios and QoS profile.
# Built by docker/build-image from an existing build/ (the context is a folder it assembles);
# BASE is debian:bookworm-slim, or the image docker/make-base-image made where no registry
# answers. The binaries are compiled with -march=native: run the image on the machine that
# built it (or one with the same CPU features).
ARG BASE=debian:bookworm-slim
FROM ${BASE}

# Runtime libraries of build/bin (from ldd, docker/build-image checks none is missing), gnuplot
# for `maglev-rec plot`, fast-discovery-server for runs with a discovery server.
ARG PACKAGES="libfastrtps2.9 libfastcdr1 libspdlog1.10 libfmt9 libprotobuf32 liblz4-1 libzstd1 \
    libssl3 libtinyxml2-9 libfoonathan-memory0.7.2 gnuplot-nox fastdds-tools"
RUN export DEBIAN_FRONTEND=noninteractive \
    && apt-get update -qq \
    && apt-get install -y -qq --no-install-recommends ${PACKAGES} >/dev/null \
    && apt-get clean \
    && rm -rf /var/lib/apt/lists/*

# Scenarios and QoS before the binaries: they change less often (layer cache).
COPY scenarios/ /opt/maglev/scenarios/
COPY share/ /opt/maglev/share/
COPY bin/ /opt/maglev/bin/

ARG VERSION=unknown
LABEL org.opencontainers.image.title="maglev" \
      org.opencontainers.image.description="Distributed co-simulation of magnetic-levitation rigs on Fast DDS" \
      org.opencontainers.image.version="${VERSION}"
ENV PATH=/opt/maglev/bin:/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin
# Relative paths in scenarios (a controller's design_file: out/...) and recordings resolve
# here; compose mounts the host's scenarios and out/ folders over these.
WORKDIR /opt/maglev
CMD ["bash"]
