# One image for every TRAVEL process (the command picks which). Two ways to build it:
#
# 1. Anywhere, from source (a registry's debian:12; setup.sh builds and fetches the GloVe vectors):
#      docker build -f deploy/container/Dockerfile -t travel-cpp .
# 2. From a host build on Debian 12 (same ABI), with no registry: what the test deploy.containers
#    does here (tests/deploy/containers.sh), in about a minute:
#      deploy/container/make_base_image.sh localhost/travel-base:bookworm   # debootstrap, cached
#      deploy/container/build_image.sh build localhost/travel-cpp:latest    # this file, prebuilt
#    build_image.sh stages build/bin, configs/ and the GloVe vectors and runs
#      podman build --build-arg BASE=localhost/travel-base:bookworm --build-arg BINARIES=prebuilt
#
# Either way the image holds the executables in /usr/local/bin, configs/*.yaml in /etc/travel/,
# the word vectors in /opt/travel/cache and a `travel` user (uid 10001) that runs them.
ARG BASE=debian:12
ARG BINARIES=from-source

# The executables, built in the image from this repository (way 1).
FROM ${BASE} AS from-source
ENV DEBIAN_FRONTEND=noninteractive TRAVEL_CACHE_DIR=/opt/travel/cache
WORKDIR /opt/travel/src
COPY . .
RUN rm -rf build data/demo \
 && bash setup.sh \
 && install -d /opt/travel/bin /opt/travel/configs \
 && install -m 0755 build/bin/travel build/bin/travel-* /opt/travel/bin/ \
 && cp configs/*.yaml /opt/travel/configs/

# The executables from a host build (way 2): the context is build_image.sh's staging folder,
# bin/ (the executables and travel-image-codec.so), configs/ and cache/glove-6B-100d.bin.
FROM scratch AS prebuilt
COPY bin/ /opt/travel/bin/
COPY configs/ /opt/travel/configs/
COPY cache/ /opt/travel/cache/

FROM ${BINARIES} AS binaries

# Debian's runtime libraries of the executables, and the user that runs them (build_image.sh
# keeps this stage as localhost/travel-runtime:bookworm, so that a rebuild only copies files).
FROM ${BASE} AS runtime
ENV DEBIAN_FRONTEND=noninteractive TRAVEL_CACHE_DIR=/opt/travel/cache LANG=C.UTF-8 \
    PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin
RUN apt-get update \
 && apt-get install -y --no-install-recommends \
      libzmq5 libprotobuf32 libyaml-cpp0.7 libspdlog1.10 libfmt9 libcurl4 libsqlite3-0 libcpp-httplib0.11 \
      libopencv-core406 libopencv-imgproc406 libopencv-imgcodecs406 wordnet ca-certificates \
 && rm -rf /var/lib/apt/lists/* \
 && useradd --system --uid 10001 --user-group --home-dir /opt/travel --shell /usr/sbin/nologin travel \
 && install -d -m 0755 /etc/travel /data \
 && install -d -m 0755 -o travel -g travel /opt/travel/cache /reports
# The image: the runtime and the executables.
FROM runtime
COPY --from=binaries /opt/travel/bin/ /usr/local/bin/
COPY --from=binaries /opt/travel/configs/ /etc/travel/
COPY --from=binaries --chown=10001:10001 /opt/travel/cache/ /opt/travel/cache/
USER travel
WORKDIR /opt/travel
# No default process: the compose file, a Deployment or `podman run travel-cpp travel-grounding ...` names it.
CMD ["travel", "--help"]
