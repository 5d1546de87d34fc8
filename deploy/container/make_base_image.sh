#!/usr/bin/env bash
# make_base_image.sh IMAGE: a Debian 12 base image made here, from Debian's own archive, for
# hosts that can pull no registry image:
#   debootstrap --variant=minbase bookworm (the mirror in apt's sources) -> a tarball -> podman import.
# The tarball is kept in $TRAVEL_CACHE_DIR/container/ (default ~/.cache/travel-cpp/container/), so
# a second run only imports it (seconds); debootstrap takes about two minutes. Does nothing when
# IMAGE exists already. Needs root, debootstrap and podman (CONTAINERS_CONF as the caller sets it).
set -euo pipefail
image=${1:?usage: make_base_image.sh IMAGE (e.g. localhost/travel-base:bookworm)}
cache_dir="${TRAVEL_CACHE_DIR:-$HOME/.cache/travel-cpp}/container"
tarball="$cache_dir/debian-bookworm-minbase.tar"

if podman image exists "$image"; then echo "base image $image exists"; exit 0; fi

# The mirrors apt uses here (deb822 or one-line sources alike): apt-cache policy lists them.
mirror_of() {  # SUITE -> URI
  apt-cache policy 2>/dev/null | awk -v suite="$1" '$3 ~ "^" suite "/main" {print $2; exit}'
}
if [ ! -s "$tarball" ]; then
  command -v debootstrap >/dev/null || { echo "make_base_image: debootstrap is not installed (setup.sh installs it)" >&2; exit 1; }
  mirror=$(mirror_of bookworm); mirror=${mirror:-http://deb.debian.org/debian}
  security=$(mirror_of bookworm-security); security=${security:-http://deb.debian.org/debian-security}
  mkdir -p "$cache_dir"
  root=$(mktemp -d "$cache_dir/rootfs.XXXXXX")
  trap 'rm -rf "$root" "$tarball.part"' EXIT
  echo "make_base_image: debootstrap bookworm from $mirror (about two minutes)"
  debootstrap --variant=minbase bookworm "$root" "$mirror" > "$root.log" 2>&1 ||
    { tail -n 20 "$root.log" >&2; rm -f "$root.log"; echo "make_base_image: debootstrap failed" >&2; exit 1; }
  rm -f "$root.log"
  # The image's apt reads the same archive, its updates and the security archive, as the host.
  printf 'deb %s bookworm main\ndeb %s bookworm-updates main\ndeb %s bookworm-security main\n' \
    "$mirror" "$mirror" "$security" > "$root/etc/apt/sources.list"
  rm -rf "$root"/var/cache/apt/archives/*.deb "$root"/var/lib/apt/lists/*
  tar --numeric-owner -C "$root" -cf "$tarball.part" .
  mv "$tarball.part" "$tarball"
fi
podman import --change 'ENV PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin' \
  --change 'CMD ["/bin/bash"]' "$tarball" "$image" > /dev/null
echo "base image $image imported from $tarball"
