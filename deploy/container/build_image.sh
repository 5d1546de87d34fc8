#!/usr/bin/env bash
# build_image.sh BUILD_DIR IMAGE [BASE]: the project image from this host's build (Debian 12, the
# ABI of the image's libraries), with no registry: stages BUILD_DIR/bin's executables (debug
# sections stripped), configs/ and the GloVe vectors, then builds deploy/container/Dockerfile's
# prebuilt way on BASE (default localhost/travel-base:bookworm, made by make_base_image.sh),
# through localhost/travel-runtime:bookworm (its Debian libraries, kept between builds).
#   deploy/container/build_image.sh build localhost/travel-cpp:latest
set -euo pipefail
build_dir=${1:?usage: build_image.sh BUILD_DIR IMAGE [BASE]}
image=${2:?usage: build_image.sh BUILD_DIR IMAGE [BASE]}
base=${3:-localhost/travel-base:bookworm}
source_dir=$(cd "$(dirname "$0")/../.." && pwd)
cache_dir="${TRAVEL_CACHE_DIR:-$HOME/.cache/travel-cpp}"
glove="$cache_dir/glove-6B-100d.bin"
[ -f "$glove" ] || { echo "build_image: no word vectors at $glove (setup.sh fetches them)" >&2; exit 1; }
[ -x "$build_dir/bin/travel" ] || { echo "build_image: no executables in $build_dir/bin (build first)" >&2; exit 1; }

stage=$(mktemp -d)
trap 'rm -rf "$stage"' EXIT
mkdir -p "$stage/bin" "$stage/configs" "$stage/cache"
# The programs a deployment runs: travel and every travel-* executable, and the image codec
# module they load (test binaries are left out).
for file in "$build_dir"/bin/travel "$build_dir"/bin/travel-*; do
  [ -f "$file" ] || continue
  objcopy --strip-debug "$file" "$stage/bin/$(basename "$file")"
done
cp "$source_dir"/configs/*.yaml "$stage/configs/"
ln "$glove" "$stage/cache/" 2>/dev/null || cp "$glove" "$stage/cache/"
# The runtime stage keeps a name, so that its Debian packages stay cached (a build of its own,
# minutes, only when the base or the Dockerfile's runtime stage changed); the stage of the copied
# files this build leaves behind untagged is removed.
runtime=localhost/travel-runtime:bookworm
build=(podman build --quiet -f "$source_dir/deploy/container/Dockerfile" --build-arg BASE="$base" --build-arg BINARIES=prebuilt)
dangling_before=$(podman images -q --filter dangling=true | sort)
"${build[@]}" --target runtime -t "$runtime" "$stage" > /dev/null
"${build[@]}" -t "$image" "$stage" > /dev/null
comm -13 <(echo "$dangling_before") <(podman images -q --filter dangling=true | sort) | xargs -r podman rmi > /dev/null 2>&1 || true
echo "image $image built from $build_dir on $runtime ($base)"
