#!/usr/bin/env bash
# run-in-vm.sh — runs a host command on a real kernel CAN bus: Debian's own kernel booted
# under qemu's TCG with a busybox initramfs, vcan0 and vcan1 up, the host's '/' shared
# read-only over 9p so the guest runs the host's binaries at the same paths (vcan2 exists
# but is down).
#
#   run-in-vm.sh --state-dir DIR [--timeout SEC] [--cwd DIR] [--keep] [--export NAME=DEST]...
#                -- COMMAND [ARG...]
#
# The exit status is the guest command's (qemu's own says nothing about the guest); the
# command's output (stdout and stderr) is printed after the guest powers off, followed by
# one "run-in-vm:" timing line.  Inside the guest the command sees HEXPLORER_VM_OUT, a
# directory on a writable share that is the same path on the host.
#
# The guest's clock counts its own instructions, not the host's time (HEXPLORER_VM_CLOCK,
# below): a loaded host slows the run down but moves no deadline inside the guest.  An idle
# guest jumps to its next timer, also while a process waits for the host's files, so in the
# guest a `sleep` or a timeout orders nothing against a process still starting up: wait for
# the process to say it is ready (the apps' --ready-fd).
#
# DIR keeps the kernel extracted from /boot/vmlinuz-* and the initramfs, built once per
# kernel version and script revision (under a lock, so parallel ctest runs share them).
# Missing packages are a failure with the install command, never a silent skip: the
# project's test script installs them (scripts/install-deps.sh).  Where the kernel has
# the test bus itself (vcan0, vcan1 up; vcan2 down) the command runs natively instead
# (HEXPLORER_CAN_NATIVE, below).
set -euo pipefail

state_dir="" timeout_s=120 cwd=$PWD keep=0 exports=()
while [ $# -gt 0 ]; do
  case "$1" in
    --state-dir) state_dir=$2; shift 2 ;;
    --timeout) timeout_s=$2; shift 2 ;;
    --cwd) cwd=$2; shift 2 ;;
    --keep) keep=1; shift ;;
    --export) exports+=("$2"); shift 2 ;;  # NAME=DEST: copy $HEXPLORER_VM_OUT/NAME to DEST afterwards
    --) shift; break ;;
    *) echo "run-in-vm: unknown option '$1' (usage: run-in-vm.sh --state-dir DIR [--timeout SEC] [--cwd DIR] [--keep] -- COMMAND...)" >&2; exit 2 ;;
  esac
done
if [ -z "$state_dir" ] || [ $# -eq 0 ]; then
  echo "run-in-vm: usage: run-in-vm.sh --state-dir DIR [--timeout SEC] [--cwd DIR] [--keep] -- COMMAND..." >&2
  exit 2
fi
case "$cwd" in /*) ;; *) cwd=$(cd "$cwd" && pwd) ;; esac

fail() { echo "FAIL: run-in-vm: $*" >&2; exit 1; }
install_hint="install them with: apt-get install qemu-system-x86 linux-image-amd64 busybox-static (or scripts/install-deps.sh)"

# Files the command left in $HEXPLORER_VM_OUT that the caller wants (--export NAME=DEST).
export_files() {
  local e
  for e in "${exports[@]}"; do
    if [ -f "$1/${e%%=*}" ]; then cp "$1/${e%%=*}" "${e#*=}"; else echo "run-in-vm: nothing to export as ${e%%=*}" >&2; fi
  done
}

for e in "${exports[@]}"; do rm -f "${e#*=}"; done  # never a stale copy from an earlier run

# ------------------------------------------------------------------ native SocketCAN
# Where this kernel has the test bus itself — vcan0 and vcan1 up, vcan2 down, as the guest
# below sets them up — the command runs here, without a VM.  HEXPLORER_CAN_NATIVE: auto
# (default), 1 (require it: fail when the interfaces are not there), 0 (always the VM).
native_ready() {
  local i flags
  for i in vcan0 vcan1 vcan2; do
    [ "$(cat /sys/class/net/$i/type 2>/dev/null)" = 280 ] || return 1
  done
  for i in vcan0 vcan1; do
    flags=$(cat /sys/class/net/$i/flags); [ $((flags & 1)) -eq 1 ] || return 1
  done
  flags=$(cat /sys/class/net/vcan2/flags); [ $((flags & 1)) -eq 0 ]
}
native=${HEXPLORER_CAN_NATIVE:-auto}
if [ "$native" = 1 ] && ! native_ready; then
  fail "HEXPLORER_CAN_NATIVE=1 but this kernel lacks the test bus (vcan0 and vcan1 up, vcan2 down: ip link add dev vcanN type vcan; ip link set vcan0 up; ip link set vcan1 up)"
fi
if [ "$native" != 0 ] && native_ready; then
  mkdir -p "$state_dir"
  out=$(mktemp -d "$(cd "$state_dir" && pwd)/run.XXXXXX")
  t0=$(date +%s%N)
  set +e
  (cd "$cwd" && HEXPLORER_VM_OUT=$out HEXPLORER_IN_VM=0 "$@")
  rc=$?
  set -e
  wall_ms=$(( ($(date +%s%N) - t0) / 1000000 ))
  echo "run-in-vm: ran natively on this kernel's vcan0/vcan1 (no VM): exit status $rc in $((wall_ms / 1000)).$(printf '%03d' $((wall_ms % 1000))) s"
  export_files "$out"
  if [ "$rc" -eq 0 ] && [ $keep -eq 0 ]; then rm -rf "$out"; else echo "run-in-vm: files kept in $out"; fi
  exit "$rc"
fi

# ------------------------------------------------------------------ prerequisites
qemu=$(command -v "${HEXPLORER_VM_QEMU:-qemu-system-x86_64}" || true)  # the override is for the fixture's own test
[ -n "$qemu" ] || fail "${HEXPLORER_VM_QEMU:-qemu-system-x86_64} not found; $install_hint"
busybox=/bin/busybox
[ -x "$busybox" ] || fail "$busybox not found; $install_hint"
if ldd "$busybox" >/dev/null 2>&1; then
  fail "$busybox is dynamically linked (package 'busybox', not 'busybox-static'); $install_hint"
fi
kver=""
for k in $(ls /boot/vmlinuz-* 2>/dev/null | sed 's|^/boot/vmlinuz-||' | sort -V -r); do
  if [ -f "/lib/modules/$k/modules.dep" ] && grep -q '/vcan\.ko' "/lib/modules/$k/modules.dep"; then kver=$k; break; fi
done
[ -n "$kver" ] || fail "no /boot/vmlinuz-* with vcan in /lib/modules/<version>/modules.dep; $install_hint"
moddir=/lib/modules/$kver

# ------------------------------------------------------------------ kernel + initramfs, once
mkdir -p "$state_dir"
state_dir=$(cd "$state_dir" && pwd)
self_sum=$(sha1sum "${BASH_SOURCE[0]}" | cut -c1-12)
img=$state_dir/img-$kver-$self_sum
modules=(virtio_pci 9pnet_virtio 9p can can-raw can-dev vcan)

build_images() {
  local tmp=$img.tmp root
  rm -rf "$tmp"; mkdir -p "$tmp"
  # The uncompressed ELF kernel boots in about half the time under TCG (no in-guest XZ
  # decompression; the kernel has PVH support so qemu can boot the ELF directly).
  local off
  off=$(LC_ALL=C grep -obUaP '\xFD7zXZ\x00' "/boot/vmlinuz-$kver" | head -1 | cut -d: -f1 || true)
  if [ -n "$off" ] && tail -c +$((off + 1)) "/boot/vmlinuz-$kver" >"$tmp/vmlinux.xz" &&
     xz -dc --single-stream "$tmp/vmlinux.xz" >"$tmp/vmlinux" 2>/dev/null && rm -f "$tmp/vmlinux.xz" &&
     [ "$(head -c 4 "$tmp/vmlinux" | od -An -c | tr -d ' ')" = "177ELF" ]; then
    :
  else
    echo "run-in-vm: note: could not extract an ELF kernel from /boot/vmlinuz-$kver; booting the bzImage (slower)" >&2
    cp "/boot/vmlinuz-$kver" "$tmp/vmlinux"
  fi
  root=$tmp/root
  mkdir -p "$root"/{bin,dev,proc,sys,host,out,lib/modules}
  cp "$busybox" "$root/bin/busybox"
  # modules.dep lists each module's full dependency set; modprobe loads it last-first.
  local order=() m line path deps d
  for m in "${modules[@]}"; do
    line=$(grep -E "/(${m}|${m//-/_})\.ko:" "$moddir/modules.dep" | head -1 || true)
    [ -n "$line" ] || fail "module $m not in $moddir/modules.dep"
    path=${line%%:*}; deps=${line#*:}
    local rev=()
    for d in $deps; do rev=("$d" "${rev[@]}"); done
    for d in "${rev[@]}" "$path"; do
      [[ " ${order[*]} " == *" $d "* ]] || order+=("$d")
    done
  done
  : >"$root/modules.order"
  for d in "${order[@]}"; do
    cp "$moddir/$d" "$root/lib/modules/"
    basename "$d" >>"$root/modules.order"
  done
  cat >"$root/init" <<'EOF'
#!/bin/busybox sh
/bin/busybox --install -s /bin
export PATH=/bin
mount -t proc proc /proc
mount -t sysfs sys /sys
mount -t devtmpfs dev /dev
for m in $(cat /modules.order); do
  insmod /lib/modules/$m || echo "init: insmod $m failed"
done
mount -t 9p -o trans=virtio,version=9p2000.L,msize=262144 out /out || { echo "init: cannot mount the out share"; reboot -f; }
outpath=$(cat /out/path)
say() { echo "$*"; echo "$*" >>/out/init.log; }
up() { cut -d' ' -f1 /proc/uptime; }
mount -t 9p -o trans=virtio,version=9p2000.L,msize=262144,ro,cache=loose hostroot /host || { say "init: cannot mount the host's /"; reboot -f; }
mount -t proc proc /host/proc
mount -t sysfs sys /host/sys
mount -t devtmpfs dev /host/dev
# /tmp is a tmpfs (FIFOs, sockets, writes); a command living under the host's /tmp keeps
# that tree, bound back in from the host's read-only root.
keep=$(cat /out/tmpkeep 2>/dev/null)
if [ -n "$keep" ]; then
  mkdir -p /keep && mount -o bind "/host/tmp/$keep" /keep || { say "init: cannot keep /tmp/$keep"; reboot -f; }
fi
mount -t tmpfs tmp /host/tmp
if [ -n "$keep" ]; then
  mkdir -p "/host/tmp/$keep" && mount -o bind /keep "/host/tmp/$keep" || { say "init: cannot bind /tmp/$keep back"; reboot -f; }
fi
mount -o bind /out "/host$outpath" || { say "init: cannot bind the out share at $outpath"; reboot -f; }
for i in 0 1; do
  ip link add dev vcan$i type vcan && ip link set vcan$i up || say "init: cannot bring up vcan$i"
done
ip link add dev vcan2 type vcan || say "init: cannot add vcan2"  # left down, for the tests
up >/out/uptime.start
chroot /host /bin/bash "$outpath/cmd.sh" >/out/output 2>&1
echo $? >/out/rc.tmp
up >/out/uptime.end
mv /out/rc.tmp /out/rc
umount "/host$outpath" 2>/dev/null
sync
reboot -f
EOF
  chmod +x "$root/init"
  (cd "$root" && find . | LC_ALL=C sort | cpio -o -H newc --quiet >"$tmp/initramfs.cpio")
  rm -rf "$root"
  rm -rf "$img"; mv "$tmp" "$img"
}

exec 9>"$state_dir/.lock"
flock 9
if [ ! -f "$img/initramfs.cpio" ]; then
  t0=$(date +%s.%N)
  build_images
  echo "run-in-vm: built the kernel and initramfs for $kver in $(awk -v a="$(date +%s.%N)" -v b="$t0" 'BEGIN{printf "%.1f", a-b}') s" >&2
  # older revisions of the images
  for old in "$state_dir"/img-*; do [ "$old" = "$img" ] || rm -rf "$old"; done
fi
flock -u 9

# ------------------------------------------------------------------ run
# runs kept after a failure are removed an hour later
find "$state_dir" -maxdepth 1 -name 'run.*' -mmin +60 -exec rm -rf {} + 2>/dev/null || true
out=$(mktemp -d "$state_dir/run.XXXXXX")
chmod 777 "$out"
echo "$out" >"$out/path"
# /tmp in the guest is a tmpfs; the top folder under the host's /tmp that holds the working
# directory, the command or the out share is bound back into it.
tmp_keep=
for p in "$cwd" "$1" "$out"; do
  case "$p" in /tmp/?*) [ -n "$tmp_keep" ] || { tmp_keep=${p#/tmp/}; tmp_keep=${tmp_keep%%/*}; } ;; esac
done
[ -z "$tmp_keep" ] || printf '%s\n' "$tmp_keep" >"$out/tmpkeep"
{
  echo "cd $(printf '%q' "$cwd") || exit 125"
  echo "export PATH=$(printf '%q' "/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin") HOME=/tmp LANG=C.UTF-8"
  echo "export HEXPLORER_VM_OUT=$(printf '%q' "$out") HEXPLORER_IN_VM=1"
  while IFS= read -r kv; do
    echo "export ${kv%%=*}=$(printf '%q' "${kv#*=}")"
  done < <(env | grep -E '^(GTEST_|HEXPLORER_)' | grep -v -E '^HEXPLORER_(VM_OUT|IN_VM)=' || true)
  printf 'exec'; printf ' %q' "$@"; echo
} >"$out/cmd.sh"

# The guest's clock is qemu's instruction counter (-icount shift=2,sleep=off): 4 ns a guest
# instruction, and an idle guest jumps at once to its next timer, so guest time depends on
# what the guest executes and never on how much of the host qemu gets.  4 ns: about what TCG
# runs on an idle core, so a busy-wait costs its own length in wall time
# (HEXPLORER_VM_ICOUNT_SHIFT=N: 2^N ns; docs/can-protocol.md has the figures).  On the host's
# clock (HEXPLORER_VM_CLOCK=host, to see TCG's real timing) a descheduled qemu freezes the
# guest while its clock runs on, and a preemption in the boot's TSC calibration can leave
# that clock running several times fast (docs/can-protocol.md, "The guest's clock").
case "${HEXPLORER_VM_ICOUNT_SHIFT:-2}" in
  [0-9]|10) ;;
  *) fail "HEXPLORER_VM_ICOUNT_SHIFT=${HEXPLORER_VM_ICOUNT_SHIFT} (want a whole number in [0, 10]: 2^N ns a guest instruction)" ;;
esac
case "${HEXPLORER_VM_CLOCK:-icount}" in
  icount) clock_args=(-icount "shift=${HEXPLORER_VM_ICOUNT_SHIFT:-2},sleep=off") ;;
  host) clock_args=() ;;
  *) fail "HEXPLORER_VM_CLOCK=${HEXPLORER_VM_CLOCK} (want icount or host)" ;;
esac

# Boot time under TCG: these skip self-tests and checks a throw-away guest does not need.
# Not acpi=off, although it boots ≈ 0.7 s faster: without ACPI there is no HPET or PM
# timer to calibrate the TSC against, the clocksource falls back to jiffies and timers
# get the 4 ms resolution of HZ=250 — no 100 Hz loop, no sub-tick timeouts.  The guest
# leaves with 'reboot -f', which -no-reboot turns into qemu's exit.
kernel_args="console=ttyS0 quiet loglevel=3 panic=-1 rdinit=/init mitigations=off"
kernel_args+=" tsc=reliable no_timer_check noreplace-smp cryptomgr.notests 8250.nr_uarts=1 i8042.noaux i8042.nokbd"
t0=$(date +%s%N)
set +e
timeout --kill-after=5 "$timeout_s" "$qemu" -accel tcg "${clock_args[@]}" -m 512 -smp 1 -nodefaults -no-user-config \
  -display none -monitor none -serial "file:$out/console.log" -no-reboot \
  -kernel "$img/vmlinux" -initrd "$img/initramfs.cpio" \
  -append "$kernel_args ${HEXPLORER_VM_APPEND:-}" \
  -virtfs "local,path=/,mount_tag=hostroot,security_model=none,readonly=on,multidevs=remap" \
  -virtfs "local,path=$out,mount_tag=out,security_model=none,multidevs=remap" >"$out/qemu.log" 2>&1
qemu_rc=$?
set -e
wall_ms=$(( ($(date +%s%N) - t0) / 1000000 ))

[ -f "$out/output" ] && cat "$out/output"
if [ ! -f "$out/rc" ]; then
  if [ $qemu_rc -eq 124 ] || [ $qemu_rc -eq 137 ]; then why="timed out after ${timeout_s} s"; else why="qemu exited with $qemu_rc"; fi
  echo "FAIL: run-in-vm: the guest never reported the command's exit status ($why); logs in $out" >&2
  echo "--- qemu:" >&2; tail -20 "$out/qemu.log" >&2
  echo "--- guest console:" >&2; tail -40 "$out/console.log" >&2
  [ -f "$out/init.log" ] && { echo "--- guest init:" >&2; cat "$out/init.log" >&2; }
  exit 1
fi
rc=$(cat "$out/rc")
export_files "$out"
[ -f "$out/init.log" ] && cat "$out/init.log" >&2
echo "run-in-vm: guest exit status $rc; kernel $kver; boot to command $(cat "$out/uptime.start") s," \
     "command $(awk -v a="$(cat "$out/uptime.end")" -v b="$(cat "$out/uptime.start")" 'BEGIN{printf "%.2f", a-b}') s (guest clock: ${HEXPLORER_VM_CLOCK:-icount});" \
     "qemu wall time $((wall_ms / 1000)).$(printf '%03d' $((wall_ms % 1000))) s"
if [ "$rc" -eq 0 ] && [ $keep -eq 0 ]; then rm -rf "$out"; else echo "run-in-vm: guest files kept in $out"; fi
exit "$rc"
