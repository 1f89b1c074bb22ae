#!/usr/bin/env bash
# Proves the minimal installation's package list (docs/install.md): in a fresh Debian 12
# root (debootstrap minbase, nothing else installed) it installs exactly the packages
# below, then configures this repository's HEAD with every optional part OFF, builds,
# installs and consumes it (tests/install/minimal_install.cmake), as shared and as static
# libraries.  Needs root; installs debootstrap if missing.  The minbase root is cached as a
# tar under $HEXFRESH (default /tmp/hexfresh, shared with ../shared/tools/fresh-debian.sh).
#   usage: scripts/check-minimal-install.sh        (exit 0: both configurations passed)
set -euo pipefail
packages=(build-essential cmake ninja-build pkg-config libeigen3-dev liburdfdom-dev libtinyxml2-dev)

proj=$(git -C "$(dirname "${BASH_SOURCE[0]}")" rev-parse --show-toplevel)
base=${HEXFRESH:-/tmp/hexfresh}
[ "$(id -u)" -eq 0 ] || { echo "check-minimal-install: needs root (debootstrap, chroot, mount)" >&2; exit 2; }
mkdir -p "$base"
if ! command -v debootstrap >/dev/null; then
  apt-get install -y -qq debootstrap >/dev/null 2>&1 || { apt-get update -qq && apt-get install -y -qq debootstrap >/dev/null; }
fi
if [ ! -f "$base/root.tar" ]; then
  echo "check-minimal-install: making the Debian 12 minbase root (once; cached in $base/root.tar)"
  rm -rf --one-file-system "$base/root"
  mirror=$(awk '/^URIs:/{print $2; exit}' /etc/apt/sources.list.d/debian.sources 2>/dev/null || true)
  debootstrap --variant=minbase bookworm "$base/root" $mirror >"$base/debootstrap.log" 2>&1 \
    || { echo "debootstrap failed: $base/debootstrap.log" >&2; exit 2; }
  tar -C "$base/root" -cf "$base/root.tar" . && rm -rf --one-file-system "$base/root"
fi

R=$(mktemp -d "$base/minimal.XXXXXX")
log="$base/check-minimal-install.log"
mounted=()
cleanup() {
  local m
  for ((i = ${#mounted[@]} - 1; i >= 0; i--)); do
    m=${mounted[i]}
    umount "$m" 2>/dev/null || umount -l "$m" 2>/dev/null || echo "check-minimal-install: could not unmount $m" >&2
  done
  # Remove the root only when nothing is mounted in it any more (never through a bind mount).
  if findmnt -rn -o TARGET | grep "^$R/" >/dev/null; then
    echo "check-minimal-install: $R still has mounts; left in place" >&2
  else
    rm -rf --one-file-system "$R"
  fi
}
trap cleanup EXIT
trap 'exit 130' INT TERM
tar -C "$R" -xf "$base/root.tar"
mkdir -p "$R/src/hexplorer"
git -C "$proj" archive HEAD | tar -C "$R/src/hexplorer" -xf -
cp /etc/resolv.conf "$R/etc/resolv.conf"
mount -t proc proc "$R/proc"; mounted+=("$R/proc")
mount --bind /dev "$R/dev"; mounted+=("$R/dev")

in_root() {
  chroot "$R" /usr/bin/env -i HOME=/root DEBIAN_FRONTEND=noninteractive \
    PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin bash -c "$1"
}

: >"$log"
echo "check-minimal-install: HEAD $(git -C "$proj" rev-parse --short HEAD) in $R; log $log"
t0=$(date +%s)
if ! in_root "apt-get update -qq && apt-get install -y -qq --no-install-recommends ${packages[*]}" >>"$log" 2>&1; then
  tail -20 "$log"; echo "check-minimal-install: FAILED installing ${packages[*]}"; exit 1
fi
t1=$(date +%s)
echo "  apt-get install ${packages[*]}: $((t1 - t0)) s ($(in_root 'dpkg-query -W | wc -l') packages in the root)"
rc=0
for shared in ON OFF; do
  kind=shared; [ $shared = OFF ] && kind=static
  start=$(date +%s)
  if in_root "cmake -DSOURCE_DIR=/src/hexplorer -DWORK_DIR=/tmp/minimal-$kind -DSHARED=$shared \
                -P /src/hexplorer/tests/install/minimal_install.cmake" >>"$log" 2>&1; then
    result=passed
  else
    result=FAILED; rc=1
  fi
  echo "  minimal $kind configure+build+install+consumer: $result in $(( $(date +%s) - start )) s"
done
grep -E "^-- (the installed package finds|consumer said)" "$log" | sed 's/^/    /'
[ $rc -eq 0 ] || tail -30 "$log"
echo "check-minimal-install: $([ $rc -eq 0 ] && echo passed || echo FAILED) in $(( $(date +%s) - t0 )) s"
exit $rc
