#!/usr/bin/env bash
# Tries the project as a new user would, on a bare Debian 12: makes a minimal root with
# `debootstrap --variant=minbase bookworm`, copies a clean export of a commit (git archive, default HEAD:
# commit what you want checked) and ../shared beside it, and runs commands there as root, printing each
# one's exit status and time. Not part of CI: it takes a while (a debootstrap, the packages, the builds).
#
#   scripts/check-fresh-machine.sh [--mode full|core|both] [--rev REV] [--mirror URL] [--clean] [ROOT]
#
#   full  the README's two "Quick start" commands, extracted from the exported README.md and run as written
#         (install-deps + build + demo render; then scripts/run-tests.sh, the whole suite).
#   core  a machine with only libembree-dev, cmake, make and g++ (no OpenImageIO, TBB of our own, CLI11,
#         nlohmann-json, GoogleTest): configure with HFE_BUILD_IO/TOOLS/TESTS=OFF, build, install, then
#         build and run tests/consumer against the installed prefix (find_package) and against the source
#         tree (add_subdirectory).
#   both  core, then full (default).
#
# ROOT (default /var/tmp/hfembree-fresh) holds one root per mode, ROOT/full and ROOT/core, remade on every
# run and left in place afterwards for inspection (--clean removes them at the end); each command's full
# output is in ROOT/<mode>.logs/. The mirror is the machine's own Debian mirror, read from its apt sources
# (or --mirror). Needs root (debootstrap, chroot, mounts); installs debootstrap on this machine if missing.
set -euo pipefail

repo=$(cd "$(dirname "$0")/.." && pwd)
mode=both rev=HEAD mirror="" clean=0 root=/var/tmp/hfembree-fresh
while (($#)); do
  case "$1" in
    --mode) mode=$2; shift 2 ;;
    --rev) rev=$2; shift 2 ;;
    --mirror) mirror=$2; shift 2 ;;
    --clean) clean=1; shift ;;
    -h|--help) sed -n '2,20p' "$0"; exit 0 ;;
    -*) echo "unknown option $1" >&2; exit 2 ;;
    *) root=$1; shift ;;
  esac
done
case "$mode" in full|core|both) ;; *) echo "--mode must be full, core or both" >&2; exit 2 ;; esac
[ "$(id -u)" -eq 0 ] || { echo "run as root (debootstrap, chroot and mounts need it)" >&2; exit 2; }
shared=${HFE_SHARED_DIR:-$repo/../shared}
[ -d "$shared" ] || { echo "no public data at $shared (set HFE_SHARED_DIR)" >&2; exit 2; }
shared=$(cd "$shared" && pwd)
root=$(mkdir -p "$root" && cd "$root" && pwd)
case "$root/" in
  /|"$repo"/*|"$shared"/*) echo "ROOT must be outside the checkout and the data: $root" >&2; exit 2 ;;
esac
commit=$(git -C "$repo" rev-parse --verify "$rev^{commit}")

# The Debian mirror this machine uses: deb822 .sources stanzas or one-line sources.list entries for bookworm.
find_mirror() {
  local f
  for f in /etc/apt/sources.list.d/*.sources; do
    [ -f "$f" ] || continue
    awk 'BEGIN { RS = ""; FS = "\n" }
         { uris = ""; ok = 0
           for (i = 1; i <= NF; i++) {
             if ($i ~ /^URIs:/) { sub(/^URIs:[ \t]*/, "", $i); split($i, u, /[ \t]+/); uris = u[1] }
             if ($i ~ /^Suites:/ && $i ~ /[ \t]bookworm([ \t]|$)/) ok = 1
           }
           if (ok && uris != "") { print uris; exit } }' "$f"
  done
  if [ -f /etc/apt/sources.list ]; then
    sed -n -E 's/^deb[ \t]+(\[[^]]*\][ \t]+)?([^ \t]+)[ \t]+bookworm[ \t].*/\2/p' /etc/apt/sources.list
  fi
}
if [ -z "$mirror" ]; then
  mirror=$(find_mirror | head -n1)
  [ -n "$mirror" ] || { echo "no bookworm mirror in this machine's apt sources; pass --mirror URL" >&2; exit 2; }
fi
if ! command -v debootstrap >/dev/null; then
  echo "installing debootstrap on this machine"
  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq debootstrap >/dev/null
fi

mounted=()
unmount_all() {
  local i
  for ((i = ${#mounted[@]} - 1; i >= 0; i--)); do
    umount -R "${mounted[i]}" 2>/dev/null || umount -R -l "${mounted[i]}" 2>/dev/null || true
  done
  mounted=()
}
trap unmount_all EXIT
trap 'exit 130' INT TERM

elapsed() { printf '%dm%02ds' $(($1 / 60)) $(($1 % 60)); }

# make_root DIR: a fresh minbase bookworm in DIR, with the export and the data in DIR/work.
make_root() {
  local dir=$1
  if [ -e "$dir" ]; then
    [ -f "$dir/.hfembree-fresh-root" ] || { echo "$dir exists and is not a root this script made" >&2; exit 2; }
    if grep -q " $dir/" /proc/mounts; then echo "$dir still has mounts below it" >&2; exit 2; fi
    rm -rf --one-file-system "$dir"
  fi
  mkdir -p "$dir"
  touch "$dir/.hfembree-fresh-root"
  local t0=$SECONDS
  if ! debootstrap --variant=minbase bookworm "$dir" "$mirror" >"$dir.debootstrap.log" 2>&1; then
    echo "debootstrap failed, see $dir.debootstrap.log" >&2
    tail -n 20 "$dir.debootstrap.log" >&2
    exit 1
  fi
  echo "  debootstrap --variant=minbase bookworm $mirror: $(elapsed $((SECONDS - t0)))"
  cp -L /etc/resolv.conf "$dir/etc/resolv.conf"
  mkdir -p "$dir/work/hfembree"
  git -C "$repo" archive --format=tar "$commit" | tar -x -C "$dir/work/hfembree"
  cp -a "$shared" "$dir/work/shared"
  echo "  exported $commit (git archive) to /work/hfembree, $shared to /work/shared"
  mount -t proc proc "$dir/proc" && mounted+=("$dir/proc")
  mount --rbind /sys "$dir/sys" && mount --make-rslave "$dir/sys" && mounted+=("$dir/sys")
  mount --rbind /dev "$dir/dev" && mount --make-rslave "$dir/dev" && mounted+=("$dir/dev")
}

failures=0
# run_step DIR LOGDIR N COMMAND: COMMAND in the root as root, from /work/hfembree, with a login-like
# environment and nothing of this machine's; output to LOGDIR/N.log; prints the status and time.
run_step() {
  local dir=$1 logs=$2 n=$3 cmd=$4 t0=$SECONDS rc=0
  echo "  \$ $cmd"
  chroot "$dir" /usr/bin/env -i HOME=/root TERM=dumb PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
    /bin/bash -c "cd /work/hfembree && $cmd" >"$logs/$n.log" 2>&1 </dev/null || rc=$?
  # The test summaries, if any, then the last lines.
  grep -E '^[0-9]+% tests passed|tests failed out of|^\s+[0-9]+ - .*\((Failed|Timeout|SEGFAULT|Subprocess|Skipped|Not Run)' "$logs/$n.log" |
    sed 's/^/    | /' || true
  tail -n 3 "$logs/$n.log" | sed 's/^/    | /'
  echo "  -> exit $rc, $(elapsed $((SECONDS - t0)))   (log: $logs/$n.log)"
  ((rc == 0)) || failures=$((failures + 1))
}

# The README's "Quick start" commands: the first line of each ```sh block in that section.
readme_commands() {
  awk '/^## / { in_qs = ($0 ~ /^## Quick start/) }
       in_qs && /^[ \t]*```sh/ { block = 1; first = 1; next }
       block && /^[ \t]*```/ { block = 0; next }
       block && first && NF { sub(/^[ \t]+/, ""); print; first = 0 }' "$1"
}

run_full() {
  local dir=$root/full logs=$root/full.logs n=0
  echo "== full: the README's two commands on a bare Debian 12 ($dir)"
  make_root "$dir"
  rm -rf "$logs" && mkdir -p "$logs"
  mapfile -t cmds < <(readme_commands "$dir/work/hfembree/README.md")
  if ((${#cmds[@]} != 2)); then
    echo "  expected 2 commands in README.md's Quick start, found ${#cmds[@]}" >&2
    failures=$((failures + 1))
    return
  fi
  for c in "${cmds[@]}"; do
    n=$((n + 1))
    echo "  README command $n:"
    run_step "$dir" "$logs" "$n" "$c"
  done
  unmount_all
}

run_core() {
  local dir=$root/core logs=$root/core.logs
  echo "== core: only libembree-dev, cmake, make, g++ ($dir)"
  make_root "$dir"
  rm -rf "$logs" && mkdir -p "$logs"
  run_step "$dir" "$logs" 1 "apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends libembree-dev cmake make g++"
  # None of the other parts' dependencies may be there (Embree's own TBB is).
  run_step "$dir" "$logs" 2 "! dpkg-query -W -f='\${Package} \${Status}\n' libopenimageio-dev libgtest-dev libcli11-dev nlohmann-json3-dev 2>/dev/null | grep 'install ok installed'"
  # The three options of the README's core-only build, nothing else: any other part that a new option
  # turns on by default would show here as a missing dependency.
  run_step "$dir" "$logs" 3 "cmake -S . -B build-core -DCMAKE_BUILD_TYPE=Release -DHFE_BUILD_IO=OFF -DHFE_BUILD_TOOLS=OFF -DHFE_BUILD_TESTS=OFF"
  run_step "$dir" "$logs" 4 "cmake --build build-core -j\"\$(nproc)\" && cmake --install build-core --prefix /opt/hfembree"
  run_step "$dir" "$logs" 5 "cmake -S tests/consumer -B build-consumer -DCMAKE_PREFIX_PATH=/opt/hfembree && cmake --build build-consumer && build-consumer/consumer && build-consumer/consumer_vertices"
  run_step "$dir" "$logs" 6 "cmake -S tests/consumer -B build-consumer-subdir -DHFE_CONSUMER_VIA=subdirectory -DHFE_SOURCE_DIR=/work/hfembree && cmake --build build-consumer-subdir -j\"\$(nproc)\" && build-consumer-subdir/consumer && build-consumer-subdir/consumer_vertices"
  unmount_all
}

echo "hfembree fresh-machine check: $commit, mirror $mirror, roots in $root"
t_all=$SECONDS
case "$mode" in
  core) run_core ;;
  full) run_full ;;
  both) run_core; run_full ;;
esac
if ((clean)); then
  rm -rf --one-file-system "$root/full" "$root/core"
fi
echo "== $failures failed step(s), $(elapsed $((SECONDS - t_all))) in all"
((failures == 0))
