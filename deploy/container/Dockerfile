# One image for every TRAVEL process (the command picks which), built from this repository:
#   docker build -f deploy/container/Dockerfile -t travel-cpp .
# setup.sh installs the Debian packages, builds, fetches the GloVe vectors (npm) and makes the
# demo world, exactly as on a bare Debian 12 host. Not built here (no container engine): CI
# checks the Kubernetes manifests that use it by parsing them (tests/deploy/check_deploy.py).
FROM debian:12
ENV DEBIAN_FRONTEND=noninteractive TRAVEL_CACHE_DIR=/opt/travel/cache
WORKDIR /opt/travel/src
COPY . .
RUN rm -rf build data/demo \
 && bash setup.sh \
 && install -m 0755 build/bin/travel build/bin/travel-* /usr/local/bin/ \
 && install -d -m 0755 /etc/travel /data /reports \
 && cp configs/*.yaml /etc/travel/ \
 && useradd --system --uid 10001 --home-dir /opt/travel --shell /usr/sbin/nologin travel \
 && chown -R travel:travel /opt/travel/cache /reports
USER travel
# No default process: the Deployment (or `docker run travel-cpp travel-grounding ...`) names it.
CMD ["travel", "--help"]
