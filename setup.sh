#!/usr/bin/env bash
# Installs what TRAVEL-cpp needs on Debian 12, fetches the GloVe word vectors once and builds.
#   bash setup.sh            # packages (when root), vectors, build into ./build
#   SKIP_APT=1 bash setup.sh # skip the package step
set -euo pipefail
cd "$(dirname "$0")"

PACKAGES=(build-essential cmake pkg-config iproute2 python3-yaml
  libzmq3-dev cppzmq-dev libprotobuf-dev protobuf-compiler libeigen3-dev
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev
  libcurl4-openssl-dev libspdlog-dev libgtest-dev nlohmann-json3-dev libyaml-cpp-dev libcli11-dev
  libsqlite3-dev wordnet-base wordnet-dev libcpp-httplib-dev
  chromium  # headless, for the test that renders the HTML report
  podman runc netavark aardvark-dns iptables catatonit debootstrap podman-compose)  # deploy.containers

if [ "${SKIP_APT:-0}" != 1 ]; then
  missing=()
  for p in "${PACKAGES[@]}"; do dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "ok installed" || missing+=("$p"); done
  # Tools that may come from outside Debian (a Node.js install brings its own npm, which the
  # Debian npm package conflicts with): installed from Debian only when absent.
  command -v npm >/dev/null 2>&1 || missing+=(npm)
  command -v python3 >/dev/null 2>&1 || missing+=(python3)
  if [ ${#missing[@]} -gt 0 ]; then
    SUDO=""; [ "$(id -u)" = 0 ] || SUDO="sudo"
    echo "setup: installing ${missing[*]}"
    $SUDO apt-get update
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
  fi
fi

JOBS="${JOBS:-2}"
cmake -S . -B build -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-RelWithDebInfo}"
cmake --build build -j "$JOBS"

CACHE_DIR="${TRAVEL_CACHE_DIR:-$HOME/.cache/travel-cpp}"
bash tools/glove_convert/fetch_glove.sh build/bin/travel-glove-convert "$CACHE_DIR/glove-6B-100d.bin"
python3 tools/demo_world/make_demo_world.py data/demo
echo "setup: done. Try: build/bin/travel demo   (then open out/demo/report/index.html)"
