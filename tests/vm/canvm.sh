#!/usr/bin/env bash
# canvm.sh: run a command where a real kernel CAN stack and an up vcan0 exist.
#
#   tests/vm/canvm.sh [options] -- COMMAND [ARGS...]
#
# (a) If this kernel has SocketCAN (vcan0 exists or `ip link add dev vcan0 type vcan` works, which
#     needs root), COMMAND runs here directly with vcan0 up.
# (b) Otherwise a Debian distribution kernel boots under qemu-system-x86_64 with this machine's root
#     file system shared read-only over 9p; COMMAND runs inside (chroot), against the guest's vcan0.
#     Its stdout and stderr stream back live (separate virtio-serial ports), its exit code is returned.
# Neither possible: exit 125 with the reason on stderr. Never skips silently.
# See docs/e2e.md for how it works.
set -euo pipefail

usage() {
  cat <<'EOF'
Usage: tests/vm/canvm.sh [options] -- COMMAND [ARGS...]

Run COMMAND with a real SocketCAN stack and the interface vcan0 up: directly on this machine when
its kernel has CAN (and we are root), else inside a QEMU virtual machine booting Debian's kernel
with this machine's root file system mounted read-only.

Options:
  --vm            always use the virtual machine (even if this kernel has CAN)
  --host          never use the virtual machine (fail if this kernel has no CAN)
  --rw DIR        make host folder DIR writable inside the VM, at the same path (repeatable, max 4);
                  everything else is read-only there, except tmpfs /tmp, /run, /var/tmp
  --iface NAME    CAN interface to create (default vcan0)
  --mem MB        guest memory (default 512)
  --smp N         guest CPUs (default 2)
  --timeout SEC   kill the VM after SEC seconds (default 1800); exit 124
  --verbose       print the guest's boot console on stderr
  --prepare       only prepare (download kernel, build initramfs), then exit
  -h, --help      this text

Environment: RATTLE_VM_CACHE (default ~/.cache/rattle-vm) holds the kernel and initramfs, keyed by
kernel version. Inside the command, RATTLE_CAN_IFACE names the interface and RATTLE_CANVM is
"host" or "vm". Variables named RATTLE_*, TERM, LANG, LC_ALL, COLUMNS and PATH pass through.
Exit status: COMMAND's; 124 on timeout; 125 if no CAN stack could be provided (reason printed).
EOF
}

die() { echo "canvm: error: $*" >&2; exit 125; }
log() { [ "$verbose" -eq 1 ] && echo "canvm: $*" >&2 || true; }

mode=auto iface=vcan0 mem=512 smp=2 timeout_s=1800 verbose=0 prepare_only=0
rw_dirs=()
while [ $# -gt 0 ]; do
  case "$1" in
    --vm) mode=vm ;;
    --host) mode=host ;;
    --rw) shift; [ $# -gt 0 ] || die "--rw needs a folder"; rw_dirs+=("$(cd "$1" && pwd)") || die "--rw $1: no such folder" ;;
    --iface) shift; iface=${1:?--iface needs a name} ;;
    --mem) shift; mem=${1:?} ;;
    --smp) shift; smp=${1:?} ;;
    --timeout) shift; timeout_s=${1:?} ;;
    --verbose) verbose=1 ;;
    --prepare) prepare_only=1 ;;
    -h|--help) usage; exit 0 ;;
    --) shift; break ;;
    *) echo "canvm: unknown option '$1'" >&2; usage >&2; exit 125 ;;
  esac
  shift
done
[ $# -gt 0 ] || [ "$prepare_only" -eq 1 ] || { usage >&2; die "no command given"; }
# The guest mounts tmpfs over /tmp, /run and /var/tmp: a checkout (and its build tree) living
# there would be hidden, so share the repository root itself at its own path.
repo_root=$(cd "$(dirname "$0")/../.." && pwd)
case "$repo_root/" in
  /tmp/*|/run/*|/var/tmp/*)
    have=0; for d in "${rw_dirs[@]}"; do [ "$d" = "$repo_root" ] && have=1; done
    [ "$have" -eq 1 ] || rw_dirs=("$repo_root" "${rw_dirs[@]}") ;;
esac
[ "${#rw_dirs[@]}" -le 5 ] || die "at most 4 --rw folders (plus the repository under a tmpfs path)"
case "$iface" in *[!A-Za-z0-9_.-]*|"") die "bad interface name '$iface'" ;; esac

# ---------------------------------------------------------------- (a) this kernel has CAN
host_can_up() {
  [ "$(id -u)" -eq 0 ] || { log "not root: cannot manage $iface on the host"; return 1; }
  command -v ip >/dev/null || { log "no ip (iproute2)"; return 1; }
  if ! ip link show dev "$iface" >/dev/null 2>&1; then
    modprobe vcan 2>/dev/null || true
    ip link add dev "$iface" type vcan 2>/dev/null || { log "host kernel has no vcan"; return 1; }
  fi
  ip link set up dev "$iface" 2>/dev/null || return 1
}

if [ "$mode" != vm ] && [ "$prepare_only" -eq 0 ] && host_can_up; then
  log "host kernel has CAN: running directly on $iface"
  export RATTLE_CAN_IFACE="$iface" RATTLE_CANVM=host
  rc=0
  if command -v timeout >/dev/null; then timeout "$timeout_s" "$@" || rc=$?; else "$@" || rc=$?; fi
  exit "$rc"
fi
[ "$mode" != host ] || die "--host given but this kernel has no usable CAN (socket(PF_CAN) or 'ip link add type vcan' failed, or not root)"

# ---------------------------------------------------------------- (b) the virtual machine
for t in qemu-system-x86_64 busybox cpio gzip; do
  p=$(command -v "$t" || true)
  [ -n "$p" ] || [ -x "/bin/$t" ] || die "this kernel has no CAN and '$t' is missing for the VM fallback (run scripts/deps.sh; packages qemu-system-x86 busybox-static cpio)"
done
busybox_bin=$(command -v busybox || echo /bin/busybox)
file -L "$busybox_bin" 2>/dev/null | grep -q 'dynamically linked' &&
  die "$busybox_bin is dynamically linked; the initramfs needs busybox-static"

cache_root=${RATTLE_VM_CACHE:-${HOME:-/root}/.cache/rattle-vm}
mkdir -p "$cache_root" || die "cannot create cache folder $cache_root"

# Kernel version: what linux-image-amd64 depends on now (newest candidate), else the newest cached.
kver=""
if command -v apt-cache >/dev/null; then
  kver=$(apt-cache show linux-image-amd64 2>/dev/null |
    sed -n 's/^Depends:.*linux-image-\([0-9][^ ]*\)-amd64.*/\1/p' | sort -V | tail -n 1 || true)
fi
if [ -z "$kver" ] || { [ ! -f "$cache_root/$kver/vmlinuz" ] && ! apt-cache policy "linux-image-$kver-amd64" 2>/dev/null | grep -q Candidate; }; then
  cached=$(cd "$cache_root" && ls -d */vmlinuz 2>/dev/null | sed 's,/vmlinuz$,,' | sort -V | tail -n 1 || true)
  [ -n "$cached" ] && kver=$cached
fi
[ -n "$kver" ] || die "no kernel version: 'apt-cache show linux-image-amd64' gave none (run apt-get update) and nothing is cached in $cache_root"
kdir=$cache_root/$kver
modules="can-dev can can-raw vcan virtio_ring virtio virtio_pci_modern_dev virtio_pci_legacy_dev virtio_pci virtio_console 9pnet 9pnet_virtio netfs fscache 9p"

# The guest's /init (busybox sh). Generic: everything per run comes from the kernel command line.
read -r -d '' init_script <<'EOF' || true
#!/bin/sh
export PATH=/bin
mount -t proc proc /proc
mount -t sysfs sys /sys
mount -t devtmpfs dev /dev
say() { echo "canvm-guest: $*"; }
for m in $(cat /modules.order); do
  insmod "/modules/$m.ko" || say "insmod $m failed"
done
arg() { sed -n "s/.*$1=\([^ ]*\).*/\1/p" /proc/cmdline; }
ctl=$(arg rattle.ctl); iface=$(arg rattle.iface); nrw=$(arg rattle.nrw)
mkdir -p /host
mount -t 9p -o trans=virtio,version=9p2000.L,ro,msize=262144,cache=loose host /host || { say "mount host failed"; poweroff -f; }
for d in tmp run var/tmp; do mount -t tmpfs -o mode=1777 tmpfs "/host/$d"; done
mount -t proc proc /host/proc
mount -t sysfs sys /host/sys
mount -t devtmpfs dev /host/dev
mkdir -p /host/dev/pts /host/dev/shm
mount -t devpts devpts /host/dev/pts
mount -t tmpfs tmpfs /host/dev/shm
mkdir -p "/host$ctl"
mount -t 9p -o trans=virtio,version=9p2000.L,msize=262144 ctl "/host$ctl" || { say "mount ctl failed"; poweroff -f; }
i=0
while [ "$i" -lt "${nrw:-0}" ]; do
  p=$(cat "/host$ctl/rw$i")
  mkdir -p "/host$p" 2>/dev/null
  mount -t 9p -o trans=virtio,version=9p2000.L,msize=262144 "rw$i" "/host$p" || say "mount rw$i at $p failed"
  i=$((i + 1))
done
# stdout and stderr go back through two virtio-serial ports (lossless, live).
port() { for p in /sys/class/virtio-ports/*; do [ "$(cat "$p/name")" = "$1" ] && echo "/dev/${p##*/}"; done; }
pout=$(port out); perr=$(port err)
[ -c "$pout" ] && [ -c "$perr" ] || { say "virtio ports missing"; pout=/dev/console; perr=/dev/console; }
chroot /host /bin/sh -c "ip link set up dev lo && ip link add dev $iface type vcan && ip link set up dev $iface" ||
  say "could not bring up $iface"
say "running"
chroot /host /bin/bash "$ctl/run.sh" </dev/null >"$pout" 2>"$perr"
echo "$?" > "/host$ctl/rc"
sync
say "done"
poweroff -f
EOF
init_hash=$( { echo "$init_script"; echo "$modules"; } | sha256sum | cut -c1-12)
initrd=$kdir/initrd-$init_hash.gz

prepare() {
  mkdir -p "$kdir"
  local have=1 m
  for m in $modules; do [ -f "$kdir/modules/$m.ko" ] || have=0; done
  if [ ! -f "$kdir/vmlinuz" ] || [ "$have" -eq 0 ]; then
    command -v apt-get >/dev/null || die "no apt-get to download linux-image-$kver-amd64"
    local dl; dl=$(mktemp -d "$cache_root/dl.XXXXXX")
    chmod 755 "$dl"
    echo "canvm: downloading linux-image-$kver-amd64 (once, cached in $kdir)" >&2
    (cd "$dl" && apt-get download -q -o APT::Sandbox::User=root "linux-image-$kver-amd64" >&2) ||
      { rm -rf "$dl"; die "apt-get download linux-image-$kver-amd64 failed (network? apt-get update?)"; }
    dpkg -x "$dl"/linux-image-*.deb "$dl/x" || { rm -rf "$dl"; die "dpkg -x failed"; }
    local mdir="$dl/x/lib/modules/$kver-amd64/kernel"
    mkdir -p "$kdir/modules"
    for m in $modules; do
      local f f=$(find "$mdir" -name "$m.ko" -o -name "$(echo "$m" | tr - _).ko" | head -n 1)
      if [ -z "$f" ]; then
        f=$(find "$mdir" -name "$m.ko.xz" -o -name "$m.ko.zst" | head -n 1)
        [ -n "$f" ] || { rm -rf "$dl"; die "module $m.ko not found in linux-image-$kver-amd64"; }
        case "$f" in
          *.xz) xz -dc "$f" >"$kdir/modules/$m.ko" ;;
          *.zst) zstd -dcq "$f" >"$kdir/modules/$m.ko" ;;
        esac
      else
        cp "$f" "$kdir/modules/$m.ko"
      fi
    done
    cp "$dl/x/boot/vmlinuz-$kver-amd64" "$kdir/vmlinuz.tmp" && mv "$kdir/vmlinuz.tmp" "$kdir/vmlinuz"
    rm -rf "$dl"
  fi
  if [ ! -f "$initrd" ]; then
    local r; r=$(mktemp -d "$cache_root/initrd.XXXXXX")
    mkdir -p "$r/bin" "$r/proc" "$r/sys" "$r/dev" "$r/modules"
    cp "$busybox_bin" "$r/bin/busybox"
    for a in sh mount umount insmod mkdir cat sed echo chroot stty sync poweroff sleep ls; do
      ln -s busybox "$r/bin/$a"
    done
    for m in $modules; do cp "$kdir/modules/$m.ko" "$r/modules/" || die "module $m.ko missing in $kdir"; done
    echo "$modules" | tr ' ' '\n' >"$r/modules.order"
    printf '%s\n' "$init_script" >"$r/init"
    chmod 755 "$r/init"
    (cd "$r" && find . | cpio -o -H newc --quiet | gzip -1) >"$initrd.tmp" && mv "$initrd.tmp" "$initrd"
    rm -rf "$r"
  fi
}

# One preparation at a time per cache (parallel test runs share it).
exec 9>"$cache_root/.lock"
flock 9 2>/dev/null || true
prepare
flock -u 9 2>/dev/null || true
exec 9>&-
[ "$prepare_only" -eq 0 ] || { echo "canvm: ready: kernel $kver in $kdir"; exit 0; }

# Per-run control folder: the command script in, the exit code out (writable 9p share).
ctl=$(mktemp -d "${TMPDIR:-/tmp}/canvm.XXXXXX")
qpid=""
cleanup() {
  [ -n "$qpid" ] && kill "$qpid" 2>/dev/null || true
  [ -n "${RATTLE_VM_KEEP:-}" ] && echo "canvm: kept $ctl" >&2 || rm -rf "$ctl"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM
case "$ctl" in *[[:space:]]*) die "temporary folder '$ctl' has spaces" ;; esac

{
  echo 'set -u'
  for v in $(compgen -e); do
    case "$v" in
      RATTLE_*|TERM|LANG|LC_ALL|COLUMNS|LINES) printf 'export %s=%q\n' "$v" "${!v}" ;;
    esac
  done
  printf 'export PATH=%q\n' "/usr/local/sbin:/usr/sbin:/sbin:${PATH}"
  printf 'export HOME=/tmp RATTLE_CAN_IFACE=%q RATTLE_CANVM=vm\n' "$iface"
  printf 'cd %q || exit 126\n' "$PWD"
  printf 'exec'; printf ' %q' "$@"; printf '\n'
} >"$ctl/run.sh"

virtfs=(-virtfs "local,path=/,mount_tag=host,security_model=none,readonly=on,multidevs=remap"
        -virtfs "local,path=$ctl,mount_tag=ctl,security_model=none,multidevs=remap")
i=0
for d in "${rw_dirs[@]}"; do
  case "$d" in *[[:space:],]*) die "--rw folder '$d' has spaces or commas" ;; esac
  echo "$d" >"$ctl/rw$i"
  virtfs+=(-virtfs "local,path=$d,mount_tag=rw$i,security_model=none,multidevs=remap")
  i=$((i + 1))
done

accel=(-accel tcg -cpu max)
[ -w /dev/kvm ] && accel=(-accel kvm -cpu host)

log "booting kernel $kver (${accel[1]})"
rc=0
timeout --foreground -k 5 "$timeout_s" qemu-system-x86_64 "${accel[@]}" -m "$mem" -smp "$smp" \
  -display none -monitor none -no-reboot -nodefaults \
  -kernel "$kdir/vmlinuz" -initrd "$initrd" \
  -append "console=ttyS0 quiet panic=-1 tsc=reliable clocksource=tsc rattle.ctl=$ctl rattle.iface=$iface rattle.nrw=${#rw_dirs[@]}" \
  -serial "file:$ctl/console.log" -device virtio-serial-pci,id=vs \
  -chardev "file,id=cout,path=$ctl/out" -device virtserialport,bus=vs.0,chardev=cout,name=out \
  -chardev "file,id=cerr,path=$ctl/err" -device virtserialport,bus=vs.0,chardev=cerr,name=err \
  "${virtfs[@]}" </dev/null >"$ctl/qemu.log" 2>&1 &
qpid=$!
# Relay the guest's stdout and stderr live (qemu appends to plain files: no back-pressure loss).
tail -q -s 0.2 -c +1 --pid="$qpid" -F "$ctl/out" 2>/dev/null &
tail_out=$!
tail -q -s 0.2 -c +1 --pid="$qpid" -F "$ctl/err" >&2 2>/dev/null &
tail_err=$!
wait "$qpid" || rc=$?
qpid=""
wait "$tail_out" "$tail_err" 2>/dev/null || true
[ "$verbose" -eq 1 ] && sed 's/^/canvm-console: /' "$ctl/console.log" >&2
if [ "$rc" -eq 124 ]; then
  echo "canvm: error: VM timed out after ${timeout_s}s" >&2
  exit 124
fi
if [ ! -f "$ctl/rc" ]; then
  echo "canvm: error: the VM ended without running the command (qemu exit $rc). Console:" >&2
  cat "$ctl/console.log" "$ctl/qemu.log" >&2 2>/dev/null || true
  exit 125
fi
grep -q 'could not bring up\|failed' "$ctl/console.log" && {
  echo "canvm: warning: guest console reports:" >&2
  grep 'canvm-guest' "$ctl/console.log" | grep 'could not\|failed' >&2
}
exit "$(cat "$ctl/rc")"
